#include "shipstab/plots/report.h"

#include <fmt/format.h>

#include <chrono>
#include <set>

#include "report_sections.h"
#include "shipstab/plots/staging.h"

namespace shipstab::plots {

namespace fs = std::filesystem;

namespace {

// The render outcome as warnings: gnuplot missing, each failed figure, and one line for a
// gnuplot that timed out (however many figures that cost).
std::vector<std::string> render_warnings(const RenderSummary& render, bool plots) {
  std::vector<std::string> out;
  if (plots && !render.gnuplot) out.push_back(render.message);
  int timed_out = 0;
  for (const auto& f : render.figures) {
    if (f.status == RenderStatus::kTimedOut)
      ++timed_out;
    else if (f.status == RenderStatus::kFailed || f.status == RenderStatus::kInvalid)
      out.push_back(fmt::format("figure {}: {}", f.name, f.message));
  }
  if (timed_out > 0)
    out.push_back(fmt::format("gnuplot timed out: {} of {} figures not drawn ({})", timed_out,
                              render.figures.size(), render.timeout_message));
  return out;
}

// Files of a previous report that the new one replaces as a whole: the names it writes, and the
// PNG/SVG of a figure it writes as data only (--no-plots after a run with plots).
bool replaceable(const std::set<std::string>& written, const std::string& name) {
  if (written.count(name) > 0) return true;
  const fs::path p(name);
  const std::string ext = p.extension().string();
  return (ext == ".png" || ext == ".svg") && written.count(p.stem().string() + ".gp") > 0;
}

}  // namespace

ReportResult write_report(const report::ReportData& data, const ReportOptions& options) {
  const auto t0 = std::chrono::steady_clock::now();
  auto progress = [&](const std::string& s) {
    if (options.progress) options.progress(s);
  };
  StagingFolder staging(options.out_dir);
  const fs::path& dir = staging.path();
  ReportResult out;
  out.warnings = data.warnings;
  const report::SimulationSection& sim = data.simulation;
  if (sim.run && !sim.result.samples.empty())
    write_file_atomically(dir / "simulation.csv", detail::simulation_csv(sim.result));
  write_file_atomically(dir / "steady_turns.csv", detail::steady_turns_csv(data.turns));

  const std::vector<Figure> figures = detail::report_figures(data);
  progress(options.plots ? fmt::format("rendering {} figures with gnuplot", figures.size())
                         : "writing figure data and scripts (--no-plots)");
  RenderOptions ro;
  ro.gnuplot = options.gnuplot;
  ro.run_gnuplot = options.plots;
  ro.timeout = options.gnuplot_timeout;
  out.render = render_figures(figures, dir, ro);
  progress(out.render.message);
  for (auto& w : render_warnings(out.render, options.plots)) {
    progress("warning: " + w);
    out.warnings.push_back(std::move(w));
  }

  out.seconds =
      data.seconds + std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const detail::ReportPage page{data, options, figures, out.render, out.warnings, out.seconds};
  write_file_atomically(dir / "report.json", detail::report_json(page).dump(2) + "\n");
  write_file_atomically(dir / "index.html", detail::report_html(page));

  std::set<std::string> written;
  for (const auto& e : fs::directory_iterator(dir)) written.insert(e.path().filename().string());
  staging.publish([&](const std::string& name) { return replaceable(written, name); });
  out.report_json = options.out_dir / "report.json";
  out.index_html = options.out_dir / "index.html";
  return out;
}

}  // namespace shipstab::plots
