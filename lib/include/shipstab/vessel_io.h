// Vessel and scenario files (TOML, read and written with toml++).
#pragma once

#include <filesystem>
#include <string>

#include "shipstab/simulation.h"
#include "shipstab/vessel.h"

namespace shipstab {

/// Parses a vessel file. Throws InvalidInput with a one-line message "FILE:LINE: key 'KEY': …"
/// for syntax errors, wrong types, unknown or missing keys, non-finite numbers, and (through
/// Vessel) non-physical values. `origin` names the file in messages.
VesselSpec parse_vessel(std::string_view toml_text, const std::string& origin);
VesselSpec load_vessel(const std::filesystem::path& file);

/// TOML text of a spec; parse_vessel(vessel_to_toml(s)) == s (numbers written round-trip exact).
std::string vessel_to_toml(const VesselSpec& spec);
/// Writes atomically (temporary file in the same folder, then rename).
void save_vessel(const VesselSpec& spec, const std::filesystem::path& file);

/// A simulation scenario: optional vessel file (relative to the scenario), initial state,
/// current, force schedule, duration and integrator options.
struct Scenario {
  std::string name{};
  std::string vessel_file{};  ///< empty: the built-in idealized ship
  SimulationInput input{};
  SimulationOptions options{};
  /// Start the surge speed at the vessel's critical speed (eq. 24) instead of nu0.u
  bool start_at_critical_speed{false};
  /// Hold the initial surge speed with F_u = the surge damping at u0 (added to every step)
  bool hold_surge_speed{false};
};
Scenario parse_scenario(std::string_view toml_text, const std::string& origin);
Scenario load_scenario(const std::filesystem::path& file);

/// A double-quoted string with \" \\ \n \t \r and \uXXXX escapes: valid in both TOML and JSON.
std::string quoted_string(std::string_view text);

/// Writes `content` to `file` atomically: a temporary file in the same folder, then rename.
/// Throws InvalidInput("cannot write FILE: reason") if the folder is not writable.
void write_file_atomically(const std::filesystem::path& file, std::string_view content);

}  // namespace shipstab
