// Reading TOML files with one-line "FILE:LINE: key 'KEY': what" errors (lib-private; shared by
// the loaders of every model form).
#pragma once

#include <toml++/toml.h>

#include <cstddef>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "shipstab/types.h"

namespace shipstab::toml_util {

inline constexpr std::size_t kMaxFileBytes = std::size_t{1} << 20;  // 1 MiB

std::size_t line_of(const toml::node& node);

/// Builds the errors of one file: "ORIGIN:LINE: key 'KEY': WHAT".
class Reporter {
 public:
  explicit Reporter(std::string origin) : origin_(std::move(origin)) {}
  [[noreturn]] void fail(std::size_t line, std::string_view key, std::string_view what) const;
  [[noreturn]] void fail_plain(std::size_t line, std::string_view what) const;
  const std::string& origin() const { return origin_; }

 private:
  std::string origin_;
};

std::string_view type_name(const toml::node& node);
std::string describe(const toml::node& node);
/// A finite number from a TOML float or integer; fails naming the key otherwise.
double number_of(const Reporter& rep, const toml::node& node, std::string_view key);
std::string string_of(const Reporter& rep, const toml::node& node, std::string_view key);
bool bool_of(const Reporter& rep, const toml::node& node, std::string_view key);
/// Optimal-string-alignment distance (Levenshtein plus adjacent transpositions, "cyd" → "cdy").
std::size_t edit_distance(std::string_view a, std::string_view b);
/// "unknown key (did you mean 'x'?); valid: a, b, c".
std::string unknown_message(std::string_view key, const std::vector<std::string>& valid,
                            std::string_view extra = {});
std::string join_path(std::string_view prefix, std::string_view key);
/// Reads `path` whole, refusing files over the size limit; "FILE: cannot read ..." otherwise.
std::string read_text_file(const std::filesystem::path& file);
/// Parses TOML text; syntax errors become "ORIGIN:LINE: TOML syntax error: ...".
toml::table parse_toml(const Reporter& rep, std::string_view text);
/// Shortest round-trip representation that stays a TOML float.
std::string toml_float(double value);

}  // namespace shipstab::toml_util
