// The one-command stability report (`shipstab report`): runs every analysis on one vessel and
// writes DIR/index.html (self-contained page: parameters, the note's numbers beside the computed
// ones, steady-turn/fold and tuning tables, every figure), DIR/report.json (the same numbers),
// CSV tables and each figure as NAME.dat + NAME.gp (+ NAME.png, NAME.svg when gnuplot runs).
// Every file is written atomically (temporary name + rename).
#pragma once

#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "shipstab/plots/render.h"
#include "shipstab/vessel_io.h"

namespace shipstab::plots {

struct ReportOptions {
  /// Output folder; created if missing (its parent must exist). Default "report".
  std::filesystem::path out_dir{"report"};
  /// false: tables, data and scripts only, no gnuplot run (--no-plots).
  bool plots{true};
  /// gnuplot executable; nullopt: search PATH.
  std::optional<std::filesystem::path> gnuplot{};
  /// Scenario of the example simulation; nullopt: the note's example built in (same as
  /// data/scenarios/note_example.toml): start at u_crit with the surge speed held, current
  /// 0.1 m/s towards π/4, yaw-moment steps +2e6, −2e6, 0 N m at 100, 700, 1300 s, 1800 s long.
  /// The report's vessel is used in either case (the scenario's vessel file is ignored).
  std::optional<Scenario> scenario{};
  /// Target critical speed of the tuning example [m/s], > 0, default 3 (tune a22 so that the
  /// ship is unstable above 3 m/s).
  double tune_target_u_crit{3.0};
  /// Recorded in the page and report.json.
  std::string command_line{};
  /// Progress lines (e.g. printed on stderr); may be empty.
  std::function<void(const std::string&)> progress{};
};

/// The built-in note example scenario (see ReportOptions::scenario).
Scenario note_example_scenario();

struct ReportResult {
  std::filesystem::path index_html{};
  std::filesystem::path report_json{};
  RenderSummary render{};
  std::vector<std::string> warnings{};  ///< sections that could not be computed, and why
  double seconds{0.0};
};

/// Writes the report. Throws InvalidInput if the folder cannot be created or written, or the
/// spec is not a valid vessel. Analyses that fail are reported in the page (and in warnings),
/// never replaced by plausible numbers.
ReportResult write_report(const VesselSpec& spec, const ReportOptions& options = {});

}  // namespace shipstab::plots
