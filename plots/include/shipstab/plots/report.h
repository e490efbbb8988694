// The one-command stability report (`shipstab report`), written from the analyses of
// shipstab/report/report_data.h: DIR/index.html (self-contained page: parameters, the note's
// numbers beside the computed ones, steady-turn/fold and tuning tables, every figure),
// DIR/report.json (the same numbers), CSV tables and each figure as NAME.dat + NAME.gp
// (+ NAME.png, NAME.svg when gnuplot runs). The page skeleton is plots/templates/report.html.
//
// The report is built in a staging folder beside DIR (staging.h) and published only when it is
// complete: a failure leaves an existing DIR untouched, success replaces the old report.
#pragma once

#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "shipstab/plots/render.h"
#include "shipstab/report/report_data.h"

namespace shipstab::plots {

struct ReportOptions {
  /// Output folder; created if missing. Default "report".
  std::filesystem::path out_dir{"report"};
  /// false: tables, data and scripts only, no gnuplot run (--no-plots).
  bool plots{true};
  /// gnuplot executable; nullopt: search PATH.
  std::optional<std::filesystem::path> gnuplot{};
  /// Longest a gnuplot run may take [s], > 0 (RenderOptions::timeout).
  double gnuplot_timeout{RenderOptions{}.timeout};
  /// Recorded in the page and report.json.
  std::string command_line{};
  /// Progress lines (e.g. printed on stderr); may be empty.
  std::function<void(const std::string&)> progress{};
};

struct ReportResult {
  std::filesystem::path index_html{};
  std::filesystem::path report_json{};
  RenderSummary render{};
  /// The analyses' warnings (ReportData::warnings), then the figures' (gnuplot missing, a
  /// figure that failed, gnuplot timed out).
  std::vector<std::string> warnings{};
  double seconds{0.0};  ///< analyses and writing
};

/// Writes the report of `data`. Throws InvalidInput if the folder cannot be created or written
/// (then an existing report folder is left as it was).
ReportResult write_report(const report::ReportData& data, const ReportOptions& options = {});

}  // namespace shipstab::plots
