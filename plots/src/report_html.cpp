// index.html: one function per section of the ReportData, filled into the page template
// plots/templates/report.html (embedded at build time). Every text from outside (vessel name
// and source, file names, solver messages, the command line) goes through html_escape.
#include <fmt/format.h>

#include <cmath>

#include "report_sections.h"
#include "shipstab/plots/embedded/report_html.h"
#include "shipstab/plots/html.h"

namespace shipstab::plots::detail {

namespace an = shipstab::analysis;

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

std::string esc(std::string_view s) {
  return html_escape(s);
}

// Table cell text of a number: 6 significant digits (the JSON holds full precision).
std::string cell(double v) {
  if (std::isnan(v)) return "—";
  return fmt::format("{:.6g}", v);
}
std::string cell(const std::optional<double>& v) {
  return v ? cell(*v) : "—";
}
std::string rel_diff(double a, double b) {
  if (!std::isfinite(a) || !std::isfinite(b)) return "—";
  const double scale = std::max(std::abs(a), std::abs(b));
  return scale == 0 ? "0" : fmt::format("{:.2e}", std::abs(a - b) / scale);
}

std::string matrix_html(const Mat3& m, std::string_view unit) {
  std::string s = "<table class=\"matrix\">";
  for (int i = 0; i < 3; ++i) {
    s += "<tr>";
    for (int j = 0; j < 3; ++j) s += "<td>" + cell(m(i, j)) + "</td>";
    s += "</tr>";
  }
  s += "</table><span class=\"unit\">" + esc(unit) + "</span>";
  return s;
}

std::string vessel_html(const report::ReportData& d) {
  const VesselSpec& spec = d.spec;
  const Vessel& vessel = d.vessel;
  std::string rows;
  for (const auto& key : parameter_names(spec))
    rows += fmt::format("<tr><td><code>{}</code></td><td>{}</td></tr>", esc(key),
                        cell(get_parameter(spec, key)));
  const Vec3 dq = vessel.quadratic_damping(), dc = vessel.cubic_damping();
  return fmt::format(
      "<h2 id=\"vessel\">1. Vessel</h2><p><b>{}</b> — {}. Drag law: <code>{}</code>.</p>"
      "<div class=\"cols\"><div><h3>Parameters (vessel-file keys)</h3><table><tr><th>key</th>"
      "<th>value [SI]</th></tr>{}</table></div><div><h3>Derived matrices</h3>"
      "<p>M = M<sub>RB</sub> + M<sub>A</sub></p>{}<p>D<sub>l</sub> (linear damping)</p>{}"
      "<p>Quadratic damping [d11q, d22q, d33q]: {}, {}, {} <span class=\"unit\">[kg/m, kg/m, "
      "kg m²]</span></p><p>Cubic damping [d11c, d22c, d33c]: {}, {}, {}</p></div></div>",
      esc(spec.name), esc(spec.source), esc(to_string(spec.drag_law)), rows,
      matrix_html(vessel.mass_matrix(), "[kg, kg m, kg m²]"),
      matrix_html(vessel.linear_damping(), "[N s/m, N s, N m s]"), cell(dq(0)), cell(dq(1)),
      cell(dq(2)), cell(dc(0)), cell(dc(1)), cell(dc(2)));
}

std::string note_rows(const std::vector<report::NoteCheck>& checks) {
  std::string rows;
  for (const auto& c : checks)
    rows += fmt::format(
        "<tr><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td></tr>",
        esc(c.quantity), esc(c.equation), cell(c.note), cell(c.computed), esc(c.unit),
        rel_diff(c.note, c.computed), esc(c.how));
  return rows;
}

std::string eigenvalue_rows(const std::vector<report::EigenvalueRow>& rows) {
  std::string out;
  for (const auto& row : rows)
    for (std::size_t k = 0; k < row.numeric.size(); ++k) {
      const std::complex<double> l = row.numeric[k];
      const double c = row.closed_form && k < 2 ? (*row.closed_form)[k] : kNaN;
      out += fmt::format("<tr><td>{}</td><td>λ{}</td><td>{}</td><td>{}{}</td><td>{}</td></tr>",
                         cell(row.u0), k + 1, cell(c), cell(l.real()),
                         l.imag() != 0 ? fmt::format(" {:+.3g}i", l.imag()) : std::string(),
                         rel_diff(c, l.real()));
    }
  return out;
}

std::string turn_rows(const report::TurnSection& turns, double u_ref) {
  std::string rows;
  for (const auto& t : turns.speeds) {
    const an::BranchResult& br = t.branch;
    std::string folds;
    for (const auto& f : br.folds)
      folds +=
          fmt::format("r = {} rad/s at F_r = {} N m ({}, {} → {})<br>", cell(f.equilibrium.nu(2)),
                      cell(f.equilibrium.force(2)), f.located ? "located" : "NOT located",
                      esc(an::to_string(f.before)), esc(an::to_string(f.after)));
    rows += fmt::format(
        "<tr><td>{}</td><td>{}</td><td>{}</td><td>{} / {}</td><td>{}</td><td>{}</td><td>{} "
        "({} steps)</td></tr>",
        cell(t.u), t.u < u_ref ? "below" : "above", cell(t.straight_max_real), t.stable_points,
        t.curve.points.size(), folds.empty() ? "none (F_r(r) monotone)" : folds,
        cell(br.loop_width), esc(an::to_string(br.status)), br.steps);
  }
  return rows;
}

std::string pivot_rows(const report::TurnSection& turns) {
  std::string rows;
  for (const auto& t : turns.speeds)
    rows += fmt::format("<tr><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td></tr>",
                        cell(t.u), cell(t.curve.linear_pivot), cell(t.small_r),
                        cell(t.small_r_pivot), rel_diff(t.curve.linear_pivot, t.small_r_pivot));
  return rows;
}

std::string simulation_html(const report::SimulationSection& s) {
  if (!s.run) return "<p class=\"warn\">Simulation not run: no critical speed to start at.</p>";
  const SimulationResult& res = s.result;
  if (res.samples.empty()) return {};
  const Scenario& sc = s.scenario;
  const Sample& last = res.samples.back();
  return fmt::format(
      "<p>Scenario: <i>{}</i>. Start u = {} m/s{}, current {} m/s towards {} rad, {} s. "
      "Integrator: {} ({} steps, {} rejected), status <b>{}</b>. Final state at t = {} s: "
      "x = {} m, y = {} m, ψ = {} rad, u = {} m/s, v = {} m/s, r = {} rad/s. Data: <a "
      "href=\"simulation.csv\">simulation.csv</a>.</p>",
      esc(sc.name), cell(sc.input.nu0(0)),
      sc.start_at_critical_speed ? " (= numerical u_crit)" : "", cell(sc.input.current.speed),
      cell(sc.input.current.direction), cell(sc.options.duration),
      esc(to_string(sc.options.integrator)), res.steps, res.rejected_steps,
      esc(to_string(res.status)), cell(last.t), cell(last.p(0)), cell(last.p(1)), cell(last.p(2)),
      cell(last.nu(0)), cell(last.nu(1)), cell(last.nu(2)));
}

std::string tuning_html(const report::TuningSection& s) {
  const an::TuneResult& tr = s.result;
  std::string rows;
  for (const auto& p : tr.parameters)
    rows += fmt::format("<tr><td><code>{}</code></td><td>{}</td><td>{}</td><td>[{}, {}]</td></tr>",
                        esc(p.key), cell(p.initial), cell(p.value), cell(p.lower), cell(p.upper));
  const double closed_form =
      s.tuned_vessel_valid ? s.tuned_u_crit_closed_form.value_or(kNaN) : kNaN;
  return fmt::format(
      "<p>Free parameter a22 (bounded), target: critical speed {} m/s (the ship made unstable "
      "above {} m/s). Algorithm {}: status <b>{}</b> ({}), {} evaluations, objective {}. The "
      "tuned vessel's numerical u_crit: <b>{} m/s</b> (eq. 24: {} m/s).</p><table><tr><th>key"
      "</th><th>initial</th><th>tuned</th><th>bounds</th></tr>{}</table>",
      cell(s.target_u_crit), cell(s.target_u_crit), esc(tr.algorithm),
      esc(an::to_string(tr.status)), esc(tr.nlopt_result), tr.evaluations,
      fmt::format("{:.3e}", tr.objective), cell(s.tuned_u_crit), cell(closed_form), rows);
}

std::string figure_html(const Figure& f, const FigureOutput& fo, std::size_t number) {
  const bool drawn = fo.status == RenderStatus::kRendered;
  const std::string body =
      drawn ? fmt::format("<a href=\"{0}.svg\"><img src=\"{0}.png\" alt=\"{1}\"></a>", f.name,
                          esc(f.title))
            : fmt::format("<p class=\"warn\">Figure not drawn: {}.</p>", esc(fo.message));
  const std::string images =
      drawn ? fmt::format("<a href=\"{0}.png\">{0}.png</a> · <a href=\"{0}.svg\">{0}.svg</a> · ",
                          f.name)
            : std::string();
  return fmt::format(
      "<figure id=\"fig-{0}\">{1}<figcaption><b>Figure {2}. {3}</b> {4}<br>Files: {5}<a "
      "href=\"{0}.dat\">{0}.dat</a> · <a href=\"{0}.gp\">{0}.gp</a> (re-run: <code>gnuplot "
      "{0}.gp</code>)</figcaption></figure>",
      f.name, body, number, esc(f.title), esc(f.caption), images);
}

std::string warnings_html(const std::vector<std::string>& warnings) {
  std::string items;
  for (const auto& w : warnings) items += "<li>" + esc(w) + "</li>";
  return items.empty() ? items : "<div class=\"warn\"><b>Notes:</b><ul>" + items + "</ul></div>";
}

std::string plot_notice(const ReportOptions& options, const RenderSummary& render) {
  if (!options.plots)
    return "<p class=\"warn\">Plots disabled (--no-plots): figures are given as .dat "
           "data and .gp gnuplot scripts only.</p>";
  if (!render.gnuplot)
    return "<p class=\"warn\">gnuplot was not found on PATH, so no figure images were "
           "drawn. Tables and figure data (.dat, .gp) are written; install gnuplot "
           "(Debian: gnuplot-nox) and run <code>gnuplot NAME.gp</code> in this folder, or "
           "re-run <code>shipstab report</code>.</p>";
  return {};
}

}  // namespace

std::string report_html(const ReportPage& page) {
  const report::ReportData& d = page.data;
  std::string figures;
  for (std::size_t i = 0; i < page.figures.size(); ++i)
    figures += figure_html(page.figures[i], page.render.figures[i], i + 1);
  return fill_template(embedded::kReportHtml,
                       {{"name", esc(d.spec.name)},
                        {"ucf", cell(d.critical.closed_form)},
                        {"unum", cell(d.critical.numeric.u_crit)},
                        {"note_u_crit", cell(report::kNoteStatedCriticalSpeed)},
                        {"plot_notice", plot_notice(page.options, page.render)},
                        {"warn_html", warnings_html(page.warnings)},
                        {"vessel", vessel_html(d)},
                        {"note_rows", note_rows(d.note_checks)},
                        {"eig_rows", eigenvalue_rows(d.eigenvalues)},
                        {"crit_report", esc(d.critical.numeric.brief_report())},
                        {"rmax", cell(d.turns.r_max)},
                        {"turn_rows", turn_rows(d.turns, d.critical.u_ref)},
                        {"pivot_rows", pivot_rows(d.turns)},
                        {"sim_html", simulation_html(d.simulation)},
                        {"tune_html", tuning_html(d.tuning)},
                        {"render_msg", esc(page.render.message)},
                        {"fig_html", figures},
                        {"version", esc(shipstab_version())},
                        {"cmd", esc(page.options.command_line)},
                        {"secs", fmt::format("{:.2f}", page.seconds)}});
}

}  // namespace shipstab::plots::detail
