// Writes each Figure as NAME.dat + NAME.gp (a standalone gnuplot script that reads NAME.dat and
// writes NAME.png and NAME.svg; `gnuplot NAME.gp` in that folder re-creates both) and renders it
// by streaming the same script (outputs preset to temporary names) into gnuplot through a
// gnuplot-iostream pipe (<gnuplot-iostream.h>). A figure counts as rendered only when gnuplot's
// stderr holds no error line ("line N: ..." other than warnings, or "error"), it exited 0, and
// the PNG (signature) and SVG (</svg>) are valid. Every file is written to a temporary name in the
// same folder and renamed only when complete, so a failed figure never leaves a half-written file.
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "shipstab/plots/figure.h"

namespace shipstab::plots {

/// Version string written into scripts and the report ("0.1.0").
std::string_view shipstab_version();

/// The first executable `gnuplot` in the colon-separated `path_env` (e.g. getenv("PATH")), or
/// nullopt when there is none. Checked before any gnuplot run (a missing binary would otherwise
/// surface as SIGPIPE / exit 127).
std::optional<std::filesystem::path> find_gnuplot(const std::string& path_env);
/// The first executable `name` in the colon-separated `path_env`, or nullopt.
std::optional<std::filesystem::path> find_executable(std::string_view name,
                                                     const std::string& path_env);
/// find_gnuplot(getenv("PATH")) (empty PATH: not found).
std::optional<std::filesystem::path> find_gnuplot();

/// The text of NAME.dat: one block per series (panel by panel, series by series, then each
/// panel's map) separated by two blank lines, so `index k` of gnuplot selects block k. A
/// non-finite point becomes a blank line (a gap in the curve).
std::string data_text(const Figure& figure);
/// The text of NAME.gp. Variables png_out, svg_out and data may be preset with `gnuplot -e`.
std::string script_text(const Figure& figure);

struct RenderOptions {
  /// gnuplot executable; nullopt: search PATH (find_gnuplot()).
  std::optional<std::filesystem::path> gnuplot{};
  /// false: write only .dat and .gp (the report's --no-plots).
  bool run_gnuplot{true};
  /// gnuplot pipes run at the same time (one worker thread each), >= 1, default 2.
  int jobs{2};
  /// Longest one gnuplot run may take [s], > 0, default 60 (a figure takes well under 1 s).
  /// A run still going then is killed with its process group (coreutils `timeout`: TERM, KILL
  /// 2 s later) and its figure is kTimedOut; figures not yet started are not run (kTimedOut
  /// too), so a hanging gnuplot costs about one timeout in all, not one per figure.
  double timeout{60.0};
};

enum class RenderStatus {
  kRendered,        ///< PNG and SVG written
  kSkipped,         ///< run_gnuplot false: .dat and .gp only
  kGnuplotMissing,  ///< no gnuplot found: .dat and .gp only
  kFailed,          ///< gnuplot failed (message holds its last error line); no PNG/SVG left
  kTimedOut,        ///< gnuplot killed after RenderOptions::timeout, or not run after that
  kInvalid,         ///< Figure::is_valid failed; nothing written
};
std::string_view to_string(RenderStatus status);

struct FigureOutput {
  std::string name{};
  RenderStatus status{RenderStatus::kInvalid};
  std::string message{};
  std::filesystem::path dat{}, gp{}, png{}, svg{};  ///< empty when not written
  int exit_code{0};                                 ///< of gnuplot, when it ran (-1: not known)
};

struct RenderSummary {
  std::vector<FigureOutput> figures{};
  std::optional<std::filesystem::path> gnuplot{};  ///< the binary used
  int rendered{0};
  int failed{0};     ///< kFailed + kInvalid (kTimedOut not counted)
  int processes{0};  ///< gnuplot runs (one per figure)
  int timed_out{0};  ///< kTimedOut figures
  /// One line when a run timed out, e.g. "gnuplot killed after 60 s"; empty otherwise.
  std::string timeout_message{};
  double seconds{0.0};
  std::string message{};  ///< one line: what happened (e.g. "gnuplot not found on PATH")
  bool all_rendered() const { return rendered == static_cast<int>(figures.size()); }
};

/// Writes every figure into `dir` (which must exist) and renders it. Never throws for a failed
/// figure (it is in the summary); throws InvalidInput if `dir` is not writable.
RenderSummary render_figures(const std::vector<Figure>& figures, const std::filesystem::path& dir,
                             const RenderOptions& options = {});

}  // namespace shipstab::plots
