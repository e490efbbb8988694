// Shared pieces of the `shipstab` verbs: vessel selection, output, vector parsing, errors.
// Exit status contract (../shared/DESIGN.md): 0 success; 2 usage error (UsageError, CLI11 parse
// errors); 1 invalid input, infeasible request or a solver that did not converge (InvalidInput,
// NumericalFailure). Every failure prints exactly one line on stderr naming the flag or file.
#pragma once

#include <CLI/CLI.hpp>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "shipstab/kinematics.h"
#include "shipstab/vessel.h"

namespace shipstab::cli {

/// A bad flag or flag value: exit status 2. The message names the flag.
class UsageError : public std::runtime_error {
 public:
  explicit UsageError(std::string_view what) : std::runtime_error(one_line(what)) {}
};

/// --vessel FILE and --set KEY=VALUE (repeatable), common to every verb.
struct VesselOptions {
  std::string file{};
  std::vector<std::string> overrides{};
};
void add_vessel_options(CLI::App& verb, VesselOptions& options);
/// Loads the file (or the built-in idealized ship) and applies the overrides in order.
VesselSpec resolve_spec(const VesselOptions& options);

/// --out FILE (default: stdout) and optionally --json.
struct OutputOptions {
  std::string out{};
  bool json{false};
};
void add_output_options(CLI::App& verb, OutputOptions& options, bool with_json = true);
/// Writes to --out atomically (temporary file + rename), or to stdout when --out is empty.
void write_output(const OutputOptions& options, std::string_view content);
/// Fails early (UsageError naming --out) if the output folder does not exist or is not writable,
/// so no work is done for a result that cannot be saved.
void check_output_path(const std::string& out, std::string_view flag = "--out");

/// Parses "a,b,c" (SI units, radians) into a vector; throws UsageError naming the flag.
Vec3 parse_vec3(std::string_view text, std::string_view flag);
/// Parses "speed,direction" for --current; speed >= 0.
Current parse_current(std::string_view text, std::string_view flag);
/// Parses a finite number; throws UsageError naming the flag.
double parse_number(std::string_view text, std::string_view flag);
/// Checks lo < hi and n >= 2 for grid flags; throws UsageError naming them.
void check_range(double lo, double hi, std::string_view lo_flag, std::string_view hi_flag);
void check_count(long n, std::string_view flag, long min = 2, long max = 100'000'000);
void check_positive(double value, std::string_view flag);

/// Formats a double round-trip exactly, with "nan"/"inf" spelled out (CSV) — never silently.
std::string num(double value);
/// JSON number or null for a non-finite value (documented: JSON has no NaN).
std::string json_num(double value);
/// JSON string literal with escapes.
std::string json_str(std::string_view text);

// One function per verb registers its sub-command (apps/verb_<name>.cpp).
void register_simulate(CLI::App& app);
void register_linearize(CLI::App& app);
void register_sweep(CLI::App& app);
void register_critical_speed(CLI::App& app);
void register_turn(CLI::App& app);
void register_branch(CLI::App& app);
void register_pivot(CLI::App& app);
void register_tune(CLI::App& app);
void register_report(CLI::App& app);
void register_trim(CLI::App& app);

}  // namespace shipstab::cli
