#include "cli_common.h"

#include <fmt/format.h>
#include <stdlib.h>
#include <unistd.h>

#include <charconv>
#include <cmath>
#include <filesystem>
#include <iostream>

#include "shipstab/vessel_io.h"

namespace shipstab::cli {

void add_vessel_options(CLI::App& verb, VesselOptions& options) {
  verb.add_option(
      "--vessel", options.file,
      "Vessel file (TOML); default: the idealized ship of the technical note, L = 100 m");
  verb.add_option("--set", options.overrides,
                  "Override one vessel key, KEY=VALUE (repeatable), e.g. length=200 or "
                  "added_mass.a22_ratio=0.35")
      ->take_last()
      ->allow_extra_args(false)
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
}

VesselSpec resolve_spec(const VesselOptions& options) {
  VesselSpec spec = options.file.empty() ? samples::idealized_ship() : load_vessel(options.file);
  for (const auto& assignment : options.overrides) apply_override(spec, assignment);
  return spec;
}

void add_output_options(CLI::App& verb, OutputOptions& options, bool with_json) {
  verb.add_option("--out", options.out, "Write the result to FILE (atomically) instead of stdout");
  if (with_json) verb.add_flag("--json", options.json, "Print the summary as JSON");
}

void check_output_path(const std::string& out, std::string_view flag) {
  if (out.empty()) return;
  namespace fs = std::filesystem;
  const fs::path path(out);
  std::error_code ec;
  if (fs::is_directory(path, ec))
    throw UsageError(fmt::format("{} '{}': is a directory", flag, out));
  const fs::path dir = path.has_parent_path() ? path.parent_path() : fs::path(".");
  if (!fs::is_directory(dir, ec))
    throw UsageError(fmt::format("{} '{}': folder '{}' does not exist", flag, out, dir.string()));
  // access(W_OK) says yes to root everywhere (even /proc): create and remove a probe file.
  std::string probe = (dir / ".shipstab-write-test.XXXXXX").string();
  const int fd = ::mkstemp(probe.data());
  if (fd < 0)
    throw UsageError(fmt::format("{} '{}': folder '{}' is not writable", flag, out, dir.string()));
  ::close(fd);
  ::unlink(probe.c_str());
}

void write_output(const OutputOptions& options, std::string_view content) {
  if (options.out.empty()) {
    std::cout << content << std::flush;
    return;
  }
  write_file_atomically(options.out, content);
}

double parse_number(std::string_view text, std::string_view flag) {
  double value = 0.0;
  const char* first = text.data();
  const char* last = first + text.size();
  while (first < last && *first == ' ') ++first;
  if (first < last && *first == '+') ++first;
  auto [ptr, ec] = std::from_chars(first, last, value);
  while (ptr < last && *ptr == ' ') ++ptr;
  if (ec != std::errc() || ptr != last || first == last)
    throw UsageError(fmt::format("{}: '{}' is not a number", flag, text));
  if (!std::isfinite(value)) throw UsageError(fmt::format("{}: '{}' is not finite", flag, text));
  return value;
}

namespace {
std::vector<double> parse_list(std::string_view text, std::string_view flag, std::size_t n,
                               std::string_view names) {
  std::vector<double> values;
  std::size_t start = 0;
  while (true) {
    const auto comma = text.find(',', start);
    values.push_back(parse_number(text.substr(start, comma - start), flag));
    if (comma == std::string_view::npos) break;
    start = comma + 1;
  }
  if (values.size() != n)
    throw UsageError(fmt::format("{} '{}': expected {} comma-separated values ({}), got {}", flag,
                                 text, n, names, values.size()));
  return values;
}
}  // namespace

Vec3 parse_vec3(std::string_view text, std::string_view flag) {
  const auto v = parse_list(text, flag, 3, "3 numbers, SI units, radians");
  return {v[0], v[1], v[2]};
}

Current parse_current(std::string_view text, std::string_view flag) {
  const auto v = parse_list(text, flag, 2, "speed [m/s], direction [rad]");
  if (v[0] < 0.0)
    throw UsageError(fmt::format("{} '{}': current speed must be >= 0, got {}", flag, text, v[0]));
  return Current{v[0], v[1]};
}

void check_range(double lo, double hi, std::string_view lo_flag, std::string_view hi_flag) {
  if (!std::isfinite(lo) || !std::isfinite(hi))
    throw UsageError(fmt::format("{} and {} must be finite", lo_flag, hi_flag));
  if (!(lo < hi))
    throw UsageError(
        fmt::format("{} {} must be less than {} {}", lo_flag, num(lo), hi_flag, num(hi)));
}

void check_count(long n, std::string_view flag, long min, long max) {
  if (n < min || n > max)
    throw UsageError(fmt::format("{} must be between {} and {}, got {}", flag, min, max, n));
}

void check_positive(double value, std::string_view flag) {
  if (!std::isfinite(value) || value <= 0.0)
    throw UsageError(fmt::format("{} must be > 0, got {}", flag, num(value)));
}

std::string num(double value) {
  if (std::isnan(value)) return "nan";
  if (std::isinf(value)) return value > 0 ? "inf" : "-inf";
  return fmt::format("{}", value);  // shortest round-trip representation
}

std::string json_num(double value) {
  return std::isfinite(value) ? fmt::format("{}", value) : "null";
}

std::string json_str(std::string_view text) {
  return quoted_string(text);
}

}  // namespace shipstab::cli
