#include "toml_util.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <sstream>
#include <system_error>

namespace shipstab::toml_util {

namespace fs = std::filesystem;

std::size_t line_of(const toml::node& node) {
  const auto line = node.source().begin.line;
  return line == 0 ? 1 : static_cast<std::size_t>(line);
}

void Reporter::fail(std::size_t line, std::string_view key, std::string_view what) const {
  throw InvalidInput(InputLocation{origin_, line, std::string(key), {}}, what);
}
void Reporter::fail_plain(std::size_t line, std::string_view what) const {
  throw InvalidInput(InputLocation{origin_, line, {}, {}}, what);
}

std::string_view type_name(const toml::node& node) {
  switch (node.type()) {
    case toml::node_type::table:
      return "a table";
    case toml::node_type::array:
      return "an array";
    case toml::node_type::string:
      return "a string";
    case toml::node_type::integer:
      return "an integer";
    case toml::node_type::floating_point:
      return "a float";
    case toml::node_type::boolean:
      return "a boolean";
    case toml::node_type::date:
      return "a date";
    case toml::node_type::time:
      return "a time";
    case toml::node_type::date_time:
      return "a date-time";
    default:
      return "nothing";
  }
}

std::string describe(const toml::node& node) {
  if (const auto* s = node.as_string()) return fmt::format("the string \"{}\"", s->get());
  if (const auto* b = node.as_boolean()) return fmt::format("the boolean {}", b->get());
  return std::string(type_name(node));
}

/// A finite number from a TOML float or integer; fails naming the key otherwise.
double number_of(const Reporter& rep, const toml::node& node, std::string_view key) {
  double value = 0.0;
  if (const auto* f = node.as_floating_point()) {
    value = f->get();
  } else if (const auto* i = node.as_integer()) {
    value = static_cast<double>(i->get());
  } else {
    rep.fail(line_of(node), key, fmt::format("expected a number, got {}", describe(node)));
  }
  if (!std::isfinite(value))
    rep.fail(line_of(node), key, fmt::format("must be a finite number, got {}", value));
  return value;
}

std::string string_of(const Reporter& rep, const toml::node& node, std::string_view key) {
  const auto* s = node.as_string();
  if (!s) rep.fail(line_of(node), key, fmt::format("expected a string, got {}", describe(node)));
  return s->get();
}

bool bool_of(const Reporter& rep, const toml::node& node, std::string_view key) {
  const auto* b = node.as_boolean();
  if (!b)
    rep.fail(line_of(node), key,
             fmt::format("expected a boolean (true or false), got {}", describe(node)));
  return b->get();
}

/// Optimal-string-alignment distance (Levenshtein plus adjacent transpositions, "cyd" → "cdy").
std::size_t edit_distance(std::string_view a, std::string_view b) {
  const std::size_t w = b.size() + 1;
  std::vector<std::size_t> d((a.size() + 1) * w);
  auto at = [&](std::size_t i, std::size_t j) -> std::size_t& { return d[i * w + j]; };
  for (std::size_t i = 0; i <= a.size(); ++i) at(i, 0) = i;
  for (std::size_t j = 0; j <= b.size(); ++j) at(0, j) = j;
  for (std::size_t i = 1; i <= a.size(); ++i)
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t cost = a[i - 1] == b[j - 1] ? 0 : 1;
      at(i, j) = std::min({at(i - 1, j) + 1, at(i, j - 1) + 1, at(i - 1, j - 1) + cost});
      if (i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1])
        at(i, j) = std::min(at(i, j), at(i - 2, j - 2) + 1);
    }
  return at(a.size(), b.size());
}

/// "unknown key (did you mean 'x'?); valid: a, b, c".
std::string unknown_message(std::string_view key, const std::vector<std::string>& valid,
                            std::string_view extra) {
  std::string best;
  std::size_t best_d = std::numeric_limits<std::size_t>::max();
  for (const auto& v : valid) {
    const std::size_t d = edit_distance(key, v);
    if (d < best_d) {
      best_d = d;
      best = v;
    }
  }
  std::string list;
  for (const auto& v : valid) list += (list.empty() ? "" : ", ") + v;
  std::string msg = "unknown key";
  if (!best.empty() && best_d <= std::max<std::size_t>(2, key.size() / 3))
    msg += fmt::format(" (did you mean '{}'?)", best);
  if (!extra.empty()) msg += fmt::format("; {}", extra);
  msg += fmt::format("; valid: {}", list);
  return msg;
}

std::string join_path(std::string_view prefix, std::string_view key) {
  return prefix.empty() ? std::string(key) : fmt::format("{}.{}", prefix, key);
}

/// Reads `path` whole, refusing files over the size limit; "FILE: cannot read ..." otherwise.
std::string read_text_file(const fs::path& file) {
  std::error_code ec;
  const auto status = fs::status(file, ec);
  if (ec || !fs::exists(status))
    throw InvalidInput(fmt::format("{}: cannot read: no such file", file.string()));
  if (!fs::is_regular_file(status))
    throw InvalidInput(fmt::format("{}: cannot read: not a regular file", file.string()));
  const auto size = fs::file_size(file, ec);
  if (!ec && size > kMaxFileBytes)
    throw InvalidInput(
        fmt::format("{}:1: file is {} bytes, more than the 1 MiB limit (absurd size for a "
                    "vessel or scenario file)",
                    file.string(), size));
  std::ifstream in(file, std::ios::binary);
  if (!in) throw InvalidInput(fmt::format("{}: cannot read: permission denied", file.string()));
  std::ostringstream buffer;
  buffer << in.rdbuf();
  if (in.bad()) throw InvalidInput(fmt::format("{}: cannot read: I/O error", file.string()));
  return buffer.str();
}

/// Parses TOML text; syntax errors become "ORIGIN:LINE: TOML syntax error: ...".
toml::table parse_toml(const Reporter& rep, std::string_view text) {
  if (text.size() > kMaxFileBytes)
    rep.fail_plain(
        1, fmt::format("file is {} bytes, more than the 1 MiB limit (absurd size)", text.size()));
  try {
    return toml::parse(text, rep.origin());
  } catch (const toml::parse_error& e) {
    const auto line = static_cast<std::size_t>(e.source().begin.line);
    rep.fail_plain(line, fmt::format("TOML syntax error: {}", e.description()));
  }
}

// Shortest round-trip representation that stays a TOML float.
std::string toml_float(double value) {
  if (std::isnan(value)) return "nan";
  if (std::isinf(value)) return value > 0 ? "inf" : "-inf";
  std::string s = fmt::format("{}", value);
  if (s.find_first_of(".eE") == std::string::npos) s += ".0";
  return s;
}

}  // namespace shipstab::toml_util
