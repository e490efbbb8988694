// Parameter table of a model: every scalar parameter by the dotted key used in vessel files and
// `--set` (e.g. "length", "added_mass.a22_ratio", "coefficients.Y.v"), with unit, domain,
// default tuning bounds and short aliases (a22, L, xg). It drives `--set`, the TOML reader and
// writer, sweep axes, tuning and uncertainty.
#pragma once

#include <limits>
#include <string>
#include <string_view>
#include <vector>

namespace shipstab {

struct ParameterInfo {
  std::string key;   ///< dotted key, e.g. "added_mass.a22_ratio"
  std::string unit;  ///< SI unit, "-" for ratios
  double lower{-std::numeric_limits<double>::infinity()};  ///< domain: value ≥ lower
  double upper{std::numeric_limits<double>::infinity()};   ///< domain: value ≤ upper
  bool lower_open{false};  ///< the domain excludes `lower` itself (e.g. a length > 0)
  /// Default tuning bounds (tune --free KEY without --bounds), in the key's unit. When both are
  /// NaN they are derived from the value: [0, 2 value] (value > 0), [2 value, 0] (value < 0).
  double tune_lower{std::numeric_limits<double>::quiet_NaN()};
  double tune_upper{std::numeric_limits<double>::quiet_NaN()};
  std::string description{};
  std::vector<std::string> aliases{};  ///< short names accepted wherever a key is
};

class ParameterTable {
 public:
  ParameterTable() = default;
  explicit ParameterTable(std::vector<ParameterInfo> entries) : entries_(std::move(entries)) {}

  const std::vector<ParameterInfo>& entries() const { return entries_; }
  /// The entry of a key or alias, or nullptr.
  const ParameterInfo* find(std::string_view key_or_alias) const;
  /// The entry; throws InvalidInput("unknown parameter 'X' (valid: …)") naming `context`.
  const ParameterInfo& at(std::string_view key_or_alias, std::string_view context = {}) const;
  std::vector<std::string> keys() const;
  /// "k1, k2, …" (aliases in parentheses after their key).
  std::string describe_keys() const;
  /// Throws InvalidInput("parameter 'KEY' must be …, got V") unless value is in the domain.
  void check_domain(const ParameterInfo& info, double value) const;
  /// The default tuning bounds of a key at its current value.
  std::pair<double, double> tune_bounds(const ParameterInfo& info, double value) const;

 private:
  std::vector<ParameterInfo> entries_;
};

}  // namespace shipstab
