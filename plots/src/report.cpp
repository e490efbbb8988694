#include "shipstab/plots/report.h"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <nlohmann/json.hpp>
#include <numbers>

#include "shipstab/analysis/branch.h"
#include "shipstab/analysis/pivot.h"
#include "shipstab/analysis/stability.h"
#include "shipstab/analysis/steady_turn.h"
#include "shipstab/analysis/sweep.h"
#include "shipstab/analysis/tune.h"
#include "shipstab/plots/builders.h"

namespace shipstab::plots {

namespace fs = std::filesystem;
using nlohmann::json;
namespace an = shipstab::analysis;

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// JSON number or null (nlohmann would write NaN as null silently; we decide it explicitly).
json jnum(double v) {
  return std::isfinite(v) ? json(v) : json(nullptr);
}
json jopt(const std::optional<double>& v) {
  return v ? jnum(*v) : json(nullptr);
}

std::string esc(std::string_view s) {
  std::string out;
  for (const char c : s) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      default:
        out += c;
    }
  }
  return out;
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

json matrix_json(const Mat3& m) {
  json a = json::array();
  for (int i = 0; i < 3; ++i) a.push_back({m(i, 0), m(i, 1), m(i, 2)});
  return a;
}

// Eigenvalues about straight motion over u0 in [u_lo, u_hi] (n speeds) by analysis::sweep.
EigenSweep eigen_sweep(const VesselSpec& spec, double u_lo, double u_hi, long n) {
  an::SweepOptions o;
  o.u_min = u_lo;
  o.u_max = u_hi;
  o.n_u = n;
  o.subsystem = an::Subsystem::kSwayYaw;
  EigenSweep s;
  const auto count = static_cast<std::size_t>(an::eigenvalue_count(o.subsystem));
  for (const an::SweepPoint& p : an::sweep(spec, o)) {  // descending real part per point
    s.u0.push_back(p.u0);
    s.eigenvalues.emplace_back(p.eigenvalues.begin(),
                               p.eigenvalues.begin() + static_cast<std::ptrdiff_t>(count));
    s.max_real.push_back(p.max_real);
  }
  return s;
}

// The steady-turn branch at fixed surge speed u by pseudo-arclength continuation, |r| <= r_max.
an::BranchResult turn_branch(const Vessel& v, double u, double r_max) {
  an::BranchOptions o;
  o.mode = an::BranchMode::kFixedSpeed;
  o.u = u;
  o.r_max = r_max;
  o.initial_step = 0.004;  // [-] scaled arclength: smooth curves for the figure
  o.max_step = 0.004;      // (defaults 0.02, 0.1)
  return an::continue_branch(v, Current{}, o);
}

TurnBranch to_turn_branch(const Vessel& v, double u, const an::BranchResult& br) {
  TurnBranch b;
  b.u = u;
  b.linear_pivot = an::pivot_point_linear(v, u);
  // The located folds are inserted into the curve at their arclength, so it passes through them.
  std::size_t k = 0;
  for (const auto& p : br.points) {
    for (; k < br.folds.size() && br.folds[k].s < p.s; ++k)
      b.points.push_back(br.folds[k].equilibrium);
    b.points.push_back(p.equilibrium);
  }
  for (; k < br.folds.size(); ++k) b.points.push_back(br.folds[k].equilibrium);
  for (const auto& f : br.folds) b.folds.push_back(f.equilibrium);
  return b;
}

// Pivot point of the steady turns at u for r in [−r_max, r_max] \ {0} (n per side), by
// analysis::pivot_along_turns.
PivotCurve pivot_curve(const Vessel& v, double u, double r_max, int n, std::string* problem) {
  PivotCurve c;
  c.u = u;
  c.linear_pivot = an::pivot_point_linear(v, u);
  for (const double side : {-1.0, 1.0}) {
    const auto fam = an::pivot_along_turns(v, Current{}, u, side * r_max, n);
    if (!fam.usable() && problem != nullptr)
      *problem = fmt::format("pivot point along steady turns, u = {} m/s: {}", u, fam.message);
    if (side < 0)
      c.points.insert(c.points.end(), fam.points.rbegin(), fam.points.rend());
    else
      c.points.insert(c.points.end(), fam.points.begin(), fam.points.end());
  }
  return c;
}

struct SimRun {
  Scenario scenario;
  SimulationResult result;
  std::string problem;
};

}  // namespace

Scenario note_example_scenario() {
  Scenario sc;
  sc.name = "note example: start at u_crit, current 0.1 m/s at pi/4, yaw-moment steps";
  sc.options.duration = 1800.0;
  sc.options.output_interval = 1.0;
  sc.options.integrator = Integrator::kAdaptive;
  sc.options.dt = 0.05;
  sc.options.abs_tol = 1e-8;
  sc.options.rel_tol = 1e-8;
  sc.start_at_critical_speed = true;
  sc.hold_surge_speed = true;
  sc.input.nu0 = Vec3(4.56, 0.0, 0.0);
  sc.input.current = Current{0.1, std::numbers::pi / 4};
  sc.input.force.steps = {
      {100.0, Vec3(0, 0, 2.0e6)}, {700.0, Vec3(0, 0, -2.0e6)}, {1300.0, Vec3(0, 0, 0.0)}};
  return sc;
}

ReportResult write_report(const VesselSpec& spec, const ReportOptions& options) {
  const auto t0 = std::chrono::steady_clock::now();
  auto progress = [&](const std::string& s) {
    if (options.progress) options.progress(s);
  };
  ReportResult out;
  const fs::path dir = options.out_dir;
  {
    std::error_code ec;
    fs::create_directories(dir, ec);
    if (ec || !fs::is_directory(dir))
      throw InvalidInput(fmt::format("--out-dir '{}': cannot create folder: {}", dir.string(),
                                     ec ? ec.message() : "not a directory"));
  }
  const Vessel vessel(spec);
  json J;
  J["shipstab_version"] = std::string(shipstab_version());
  J["command_line"] = options.command_line;
  std::vector<Figure> figures;
  std::string html_sections;
  auto warn = [&](std::string w) {
    progress("warning: " + w);
    out.warnings.push_back(std::move(w));
  };

  // ---- vessel ---------------------------------------------------------------------------
  progress("vessel parameters");
  {
    json jv;
    jv["name"] = spec.name;
    jv["source"] = spec.source;
    jv["drag_law"] = std::string(to_string(spec.drag_law));
    jv["form"] = spec.is_idealized() ? "idealized" : "general";
    std::string rows;
    for (const auto& key : parameter_names(spec)) {
      const double value = get_parameter(spec, key);
      jv["parameters"][key] = jnum(value);
      rows += fmt::format("<tr><td><code>{}</code></td><td>{}</td></tr>", esc(key), cell(value));
    }
    jv["mass_matrix"] = matrix_json(vessel.mass_matrix());
    jv["rigid_body_mass"] = matrix_json(vessel.rigid_body_mass());
    jv["added_mass"] = matrix_json(vessel.added_mass());
    jv["linear_damping"] = matrix_json(vessel.linear_damping());
    const Vec3 dq = vessel.quadratic_damping(), dc = vessel.cubic_damping();
    jv["quadratic_damping"] = {dq(0), dq(1), dq(2)};
    jv["cubic_damping"] = {dc(0), dc(1), dc(2)};
    J["vessel"] = jv;
    html_sections += fmt::format(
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

  // ---- critical speed and eigenvalues --------------------------------------------------
  progress("critical speed and eigenvalues");
  const an::CriticalSpeedResult crit = an::critical_speed(vessel);
  const std::optional<double> u_crit_cf = an::critical_speed_closed_form(vessel);
  if (!crit.usable()) warn("critical speed: " + crit.brief_report());
  // Reference speed for the eigenvalue table and the turn speeds: the numerical u_crit, else
  // eq. (24), else the note's 4.56 m/s (stated in the warnings above).
  const double u_ref =
      crit.usable() && crit.u_crit ? crit.u_crit.value_or(kNaN) : u_crit_cf.value_or(4.56);
  {
    json jc;
    jc["status"] = std::string(an::to_string(crit.status));
    jc["kind"] = std::string(an::to_string(crit.kind));
    jc["numeric"] = jopt(crit.u_crit);
    jc["closed_form"] = jopt(u_crit_cf);
    jc["note_stated"] = 4.56;
    jc["iterations"] = crit.iterations;
    jc["evaluations"] = crit.evaluations;
    jc["residual"] = jnum(crit.residual);
    jc["message"] = crit.message;
    J["critical_speed"] = jc;
  }
  const std::vector<double> eig_speeds = {2.0, 4.0, u_ref, 6.0};
  std::string eig_rows;
  J["eigenvalues"] = json::array();
  for (const double u0 : eig_speeds) {
    const EigenSweep at = eigen_sweep(spec, u0, u0, 1);
    const auto& num = at.eigenvalues.front();
    const auto cf = an::sway_yaw_eigenvalues_closed_form(vessel, u0);
    json je;
    je["u0"] = u0;
    je["closed_form"] = cf ? json{(*cf)[0], (*cf)[1]} : json(nullptr);
    je["numeric"] = json::array();
    for (const auto& l : num) je["numeric"].push_back({{"re", l.real()}, {"im", l.imag()}});
    je["max_real"] = at.max_real.front();
    J["eigenvalues"].push_back(je);
    for (std::size_t k = 0; k < num.size(); ++k) {
      const double c = cf && k < 2 ? (*cf)[k] : kNaN;
      eig_rows +=
          fmt::format("<tr><td>{}</td><td>λ{}</td><td>{}</td><td>{}{}</td><td>{}</td></tr>",
                      cell(u0), k + 1, cell(c), cell(num[k].real()),
                      num[k].imag() != 0 ? fmt::format(" {:+.3g}i", num[k].imag()) : std::string(),
                      rel_diff(c, num[k].real()));
    }
  }

  // ---- note checks ---------------------------------------------------------------------
  std::string note_rows;
  J["note_checks"] = json::array();
  auto check = [&](std::string what, std::string eq, double note_value, double computed,
                   std::string unit, std::string how) {
    J["note_checks"].push_back({{"quantity", what},
                                {"equation", eq},
                                {"note", jnum(note_value)},
                                {"computed", jnum(computed)},
                                {"unit", unit},
                                {"how", how}});
    note_rows += fmt::format(
        "<tr><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td></tr>",
        esc(what), esc(eq), cell(note_value), cell(computed), esc(unit),
        rel_diff(note_value, computed), esc(how));
  };
  if (spec.is_idealized()) {
    // The note's §3 formulas, written out here independently of Vessel/derive():
    const auto& in = std::get<IdealizedShipInputs>(spec.inputs);
    const double L = in.length, B = in.breadth_ratio * L, D = in.draft_ratio * L;
    const double rho = in.density;
    const double m = L * B * D * rho, lr = in.inertia_radius_ratio * L;
    const double a22 = in.a22_ratio * m;
    const double d22q = 0.5 * L * D * in.cdy * rho;
    const double d33q = in.cdy * D * std::pow(L, 4) / 64.0 * rho;
    const bool default_ship = L == 100.0 && in.breadth_ratio == 0.1 && in.draft_ratio == 0.05;
    const std::string src = default_ship ? "note, L = 100 m" : "note's formula at this L";
    check("rigid-body mass m", "§3.1 m = L B D ρ", m, vessel.mass(), "kg", src);
    check("yaw inertia m l_r²", "§3.1", m * lr * lr, vessel.rigid_body_mass()(2, 2), "kg m²", src);
    check("a22", "§3.1 a22 = 0.3 m", a22, vessel.added_mass()(1, 1), "kg", src);
    check("a33", "§3.1 a33 = a22 l_r²", in.a33_ratio ? *in.a33_ratio * m * lr * lr : a22 * lr * lr,
          vessel.added_mass()(2, 2), "kg m²", src);
    check("d22q", "eq. (10)", d22q, vessel.quadratic_damping()(1), "kg/m", src);
    check("d33q", "eq. (11)", d33q, vessel.quadratic_damping()(2), "kg m²", src);
    check("d22 = d22q v0", "eq. (12)", d22q * in.v_ref, vessel.linear_damping()(1, 1), "N s/m",
          src);
    check("d33 = d33q r0", "eq. (12)", d33q * in.r_ref, vessel.linear_damping()(2, 2), "N m s",
          src);
  }
  check("critical speed u_crit (closed form)", "eq. (24)", 4.56, u_crit_cf.value_or(kNaN), "m/s",
        "note states 4.56 (2 decimals) for L = 100 m");
  check(
      "critical speed u_crit (numerical root)", "max Re λ(u) = 0", u_crit_cf.value_or(kNaN),
      crit.u_crit.value_or(kNaN), "m/s",
      fmt::format("TOMS 748, {} iterations, residual {:.2e} 1/s", crit.iterations, crit.residual));

  // ---- eigen sweep figures -------------------------------------------------------------
  progress("eigenvalue sweep");
  const double u_hi = std::max(8.0, 1.6 * u_ref);
  const EigenSweep sweep = eigen_sweep(spec, 0.05, u_hi, 160);
  std::vector<double> cf_curve;
  for (const double u0 : sweep.u0) {
    const auto cf = an::sway_yaw_eigenvalues_closed_form(vessel, u0);
    if (!cf) {
      cf_curve.clear();
      break;
    }
    cf_curve.push_back((*cf)[0]);
  }
  figures.push_back(eigenvalue_locus_figure(sweep, crit));
  figures.push_back(max_real_figure(sweep, cf_curve, crit));

  // ---- stability map -------------------------------------------------------------------
  if (spec.is_idealized()) {
    progress("stability map u0 x a22/m");
    const auto& in = std::get<IdealizedShipInputs>(spec.inputs);
    StabilityMap map;
    map.vessel_a22_ratio = in.a22_ratio;
    const long nu = 41, na = 41;
    const double u_lo = 0.25, a_lo = 0.02, a_hi = std::max(0.8, 1.5 * in.a22_ratio);
    an::SweepOptions so;
    so.u_min = u_lo;
    so.u_max = u_hi;
    so.n_u = nu;
    so.subsystem = an::Subsystem::kSwayYaw;
    so.parameters = {an::ParameterAxis{"added_mass.a22_ratio", a_lo, a_hi, na}};
    // Grid order of sweep.h: the a22/m axis outer, u0 inner = the map's row-major layout.
    const auto points = an::sweep(spec, so);
    for (long i = 0; i < nu; ++i) map.u0.push_back(an::grid_value(u_lo, u_hi, nu, i));
    for (long j = 0; j < na; ++j) map.a22_ratio.push_back(an::grid_value(a_lo, a_hi, na, j));
    for (const auto& pt : points) map.max_real.push_back(pt.max_real);
    const double m = vessel.mass(), m11 = vessel.mass_matrix()(0, 0);
    const double d22 = vessel.linear_damping()(1, 1), d33 = vessel.linear_damping()(2, 2);
    for (const double u0 : map.u0)
      // eq. (23) at equality: d22 d33 = m11 (a22 − a11) u0²  →  a22/m = a11/m + d22 d33/(m m11 u0²)
      // (d22, d33, m11 do not depend on a22 for the idealized ship).
      map.threshold_closed_form.push_back(in.a11_ratio + d22 * d33 / (m * m11 * u0 * u0));
    // The numerical threshold: analysis::critical_speed of the vessel at each a22/m row.
    json tn = json::array();
    for (const double ratio : map.a22_ratio) {
      VesselSpec sj = spec;
      set_parameter(sj, "added_mass.a22_ratio", ratio);
      const auto cj = an::critical_speed(Vessel(sj));
      const double uc = cj.usable() && cj.u_crit ? *cj.u_crit : kNaN;
      tn.push_back({{"a22_ratio", ratio},
                    {"u_crit", jnum(uc)},
                    {"status", std::string(an::to_string(cj.status))}});
      map.threshold_numeric_u0.push_back(uc >= u_lo && uc <= u_hi ? uc : kNaN);
    }
    J["stability_map"] = {{"u0", map.u0},
                          {"a22_ratio", map.a22_ratio},
                          {"threshold_closed_form", map.threshold_closed_form}};
    J["stability_map"]["threshold_numeric"] = tn;
    J["stability_map"]["sweep_points"] = points.size();
    for (auto& x : map.threshold_closed_form)
      if (x > a_hi) x = kNaN;
    figures.push_back(stability_map_figure(map));
  } else {
    warn("stability map over a22/m: only for the idealized ship (general vessel given)");
  }

  // ---- steady turns, folds, pivot ------------------------------------------------------
  progress("steady-turn branches and pivot point");
  const std::vector<double> turn_speeds = {0.5 * u_ref, 0.8 * u_ref, 1.15 * u_ref, 1.4 * u_ref};
  const double r_max_wide =
      0.6 * u_hi /
      (vessel.spec().is_idealized() ? std::get<IdealizedShipInputs>(spec.inputs).length : 100.0);
  // Pseudo-arclength continuation (analysis::continue_branch) per speed over |r| <= r_max_wide,
  // then zoomed on the hysteresis loop (3x the largest fold yaw rate) when there are folds.
  double r_max = r_max_wide;
  auto run_branches = [&](double rm) {
    std::vector<an::BranchResult> out_b;
    for (const double u : turn_speeds) out_b.push_back(turn_branch(vessel, u, rm));
    return out_b;
  };
  std::vector<an::BranchResult> branch_results = run_branches(r_max);
  {
    double r_fold = 0.0;
    for (const auto& br : branch_results)
      for (const auto& f : br.folds) r_fold = std::max(r_fold, std::abs(f.equilibrium.nu(2)));
    if (r_fold > 0 && 3 * r_fold < r_max) {
      r_max = 3 * r_fold;
      branch_results = run_branches(r_max);
    }
  }
  std::vector<TurnBranch> branches;
  std::vector<PivotCurve> pivots;
  std::string turn_rows, pivot_rows;
  J["steady_turns"] = json::array();
  J["pivot"] = json::array();
  for (std::size_t k = 0; k < turn_speeds.size(); ++k) {
    const double u = turn_speeds[k];
    const an::BranchResult& br = branch_results[k];
    if (!br.usable()) warn(fmt::format("branch at u = {} m/s: {}", u, br.brief_report()));
    const TurnBranch& b = branches.emplace_back(to_turn_branch(vessel, u, br));
    json jb;
    jb["u"] = u;
    jb["status"] = std::string(an::to_string(br.status));
    jb["steps"] = br.steps;
    jb["rejected_steps"] = br.rejected_steps;
    jb["corrector_iterations"] = br.corrector_iterations;
    jb["max_residual"] = jnum(br.max_residual);
    jb["message"] = br.message;
    jb["points"] = br.points.size();
    jb["r_range"] = {-r_max, r_max};
    int stable = 0;
    for (const auto& e : b.points) stable += e.stability_sway_yaw == an::Stability::kStable;
    jb["stable_points"] = stable;
    jb["folds"] = json::array();
    for (const auto& f : br.folds)
      jb["folds"].push_back({{"r", f.equilibrium.nu(2)},
                             {"v", f.equilibrium.nu(1)},
                             {"F_r", f.equilibrium.force(2)},
                             {"F_u", f.equilibrium.force(0)},
                             {"x_p", jopt(f.equilibrium.pivot_point)},
                             {"s", f.s},
                             {"tangent_fr", f.tangent_fr},
                             {"located", f.located},
                             {"iterations", f.iterations},
                             {"before", std::string(an::to_string(f.before))},
                             {"after", std::string(an::to_string(f.after))}});
    jb["loop_width"] = jopt(br.loop_width);
    // straight-line stability of this speed (r = 0 point)
    const double straight = an::max_real_eigenvalue(vessel, u, an::Subsystem::kSwayYaw);
    jb["straight_max_real"] = straight;
    std::string folds;
    for (const auto& f : br.folds)
      folds +=
          fmt::format("r = {} rad/s at F_r = {} N m ({}, {} → {})<br>", cell(f.equilibrium.nu(2)),
                      cell(f.equilibrium.force(2)), f.located ? "located" : "NOT located",
                      esc(an::to_string(f.before)), esc(an::to_string(f.after)));
    turn_rows += fmt::format(
        "<tr><td>{}</td><td>{}</td><td>{}</td><td>{} / {}</td><td>{}</td><td>{}</td><td>{} "
        "({} steps)</td></tr>",
        cell(u), u < u_ref ? "below" : "above", cell(straight), stable, b.points.size(),
        folds.empty() ? "none (F_r(r) monotone)" : folds, cell(br.loop_width),
        esc(an::to_string(br.status)), br.steps);
    J["steady_turns"].push_back(jb);
    // Pivot point: the curve x_p(r) for the figure, and the check at small r, where eq. (27)
    // is the r → 0 limit (analysis::pivot_along_turns with n = 1: r = 1e-6 rad/s).
    std::string problem;
    pivots.push_back(pivot_curve(vessel, u, r_max, 80, &problem));
    if (!problem.empty()) warn(problem);
    const double r_small = 1e-6;
    const auto small = an::pivot_along_turns(vessel, Current{}, u, r_small, 1);
    const double xp = small.usable() && !small.points.empty() ? small.points[0].x_p : kNaN;
    J["pivot"].push_back({{"u", u},
                          {"eq27", b.linear_pivot},
                          {"r", r_small},
                          {"steady_turn", jnum(xp)},
                          {"status", std::string(an::to_string(small.status))}});
    pivot_rows +=
        fmt::format("<tr><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td></tr>", cell(u),
                    cell(b.linear_pivot), cell(r_small), cell(xp), rel_diff(b.linear_pivot, xp));
    check(fmt::format("pivot point x_p at u = {:.3g} m/s, small r", u), "eq. (27)", b.linear_pivot,
          xp, "m", "steady turn at r = 1e-6 rad/s (eq. 27 is the r → 0 limit)");
  }
  figures.push_back(turn_branches_figure(branches, u_ref));
  figures.push_back(pivot_figure(pivots));
  {
    std::string csv = "u,r,v,F_u,F_r,x_p,max_real_sway_yaw,stable_sway_yaw\n";
    for (const auto& b : branches)
      for (const auto& e : b.points)
        csv += fmt::format("{},{},{},{},{},{},{},{}\n", b.u, e.nu(2), e.nu(1), e.force(0),
                           e.force(2), e.pivot_point ? fmt::format("{}", *e.pivot_point) : "nan",
                           e.max_real_sway_yaw,
                           e.stability_sway_yaw == an::Stability::kStable ? 1 : 0);
    write_file_atomically(dir / "steady_turns.csv", csv);
  }

  // ---- simulation ----------------------------------------------------------------------
  progress("example simulation");
  std::string sim_html;
  {
    Scenario sc = options.scenario ? *options.scenario : note_example_scenario();
    bool ok = true;
    if (sc.start_at_critical_speed) {
      if (crit.usable() && crit.u_crit.has_value())
        sc.input.nu0(0) = crit.u_crit.value_or(kNaN);
      else {
        warn("simulation: start_at_critical_speed but no critical speed");
        ok = false;
      }
    }
    if (ok && sc.hold_surge_speed) {
      const double thrust = damping_force(vessel, Vec3(sc.input.nu0(0), 0, 0))(0);
      sc.input.force.initial(0) += thrust;
      for (auto& s : sc.input.force.steps) s.force(0) += thrust;
    }
    json js;
    js["scenario"] = sc.name;
    if (ok) {
      const SimulationResult res = simulate(vessel, sc.input, sc.options);
      js["status"] = std::string(to_string(res.status));
      js["steps"] = res.steps;
      js["rejected_steps"] = res.rejected_steps;
      js["final_time"] = res.final_time;
      js["message"] = res.message;
      if (!res.ok()) warn("simulation: " + res.brief_report());
      if (!res.samples.empty()) {
        const Sample& last = res.samples.back();
        js["initial_u"] = sc.input.nu0(0);
        js["final"] = {{"t", last.t},     {"x", last.p(0)},  {"y", last.p(1)}, {"psi", last.p(2)},
                       {"u", last.nu(0)}, {"v", last.nu(1)}, {"r", last.nu(2)}};
        std::string csv = "t,x,y,psi,u,v,r,F_u,F_v,F_r\n";
        for (const auto& s : res.samples)
          csv += fmt::format("{},{},{},{},{},{},{},{},{},{}\n", s.t, s.p(0), s.p(1), s.p(2),
                             s.nu(0), s.nu(1), s.nu(2), s.force(0), s.force(1), s.force(2));
        write_file_atomically(dir / "simulation.csv", csv);
        const double L =
            spec.is_idealized() ? std::get<IdealizedShipInputs>(spec.inputs).length : 100.0;
        figures.push_back(trajectory_figure(res, sc.input.force));
        figures.push_back(time_series_figure(res, sc.input.current, sc.input.force, 3 * L));
        sim_html = fmt::format(
            "<p>Scenario: <i>{}</i>. Start u = {} m/s{}, current {} m/s towards {} rad, {} s. "
            "Integrator: {} ({} steps, {} rejected), status <b>{}</b>. Final state at t = {} s: "
            "x = {} m, y = {} m, ψ = {} rad, u = {} m/s, v = {} m/s, r = {} rad/s. Data: <a "
            "href=\"simulation.csv\">simulation.csv</a>.</p>",
            esc(sc.name), cell(sc.input.nu0(0)),
            sc.start_at_critical_speed ? " (= numerical u_crit)" : "", cell(sc.input.current.speed),
            cell(sc.input.current.direction), cell(sc.options.duration),
            esc(to_string(sc.options.integrator)), res.steps, res.rejected_steps,
            esc(to_string(res.status)), cell(last.t), cell(last.p(0)), cell(last.p(1)),
            cell(last.p(2)), cell(last.nu(0)), cell(last.nu(1)), cell(last.nu(2)));
      }
    } else {
      js["status"] = "not run";
      sim_html = "<p class=\"warn\">Simulation not run: no critical speed to start at.</p>";
    }
    J["simulation"] = js;
  }

  // ---- tuning --------------------------------------------------------------------------
  progress(fmt::format("tuning a22 for u_crit = {} m/s (NLopt)", options.tune_target_u_crit));
  std::string tune_html;
  {
    json jt;
    jt["target_u_crit"] = options.tune_target_u_crit;
    an::TuneTargets targets;
    targets.critical_speed = an::CriticalSpeedTarget{options.tune_target_u_crit, 1.0};
    an::TuneOptions topt;
    topt.max_evaluations = 400;
    const an::TuneResult tr = an::tune(spec, {an::FreeParameter{"a22"}}, targets, topt);
    jt["status"] = std::string(an::to_string(tr.status));
    jt["nlopt_result"] = tr.nlopt_result;
    jt["algorithm"] = tr.algorithm;
    jt["evaluations"] = tr.evaluations;
    jt["objective"] = jnum(tr.objective);
    jt["message"] = tr.message;
    std::string prow;
    for (const auto& p : tr.parameters) {
      jt["parameters"].push_back({{"key", p.key},
                                  {"initial", p.initial},
                                  {"value", p.value},
                                  {"lower", p.lower},
                                  {"upper", p.upper},
                                  {"at_bound", p.at_bound}});
      prow +=
          fmt::format("<tr><td><code>{}</code></td><td>{}</td><td>{}</td><td>[{}, {}]</td></tr>",
                      esc(p.key), cell(p.initial), cell(p.value), cell(p.lower), cell(p.upper));
    }
    std::optional<double> tuned_u;
    if (tr.status != an::TuneStatus::kInvalid) {
      try {
        const Vessel tv(tr.spec);
        const auto tc = an::critical_speed(tv);
        if (tc.usable()) tuned_u = tc.u_crit;
        jt["tuned_u_crit"] = jopt(tuned_u);
        jt["tuned_u_crit_closed_form"] = jopt(an::critical_speed_closed_form(tv));
        figures.push_back(tune_history_figure(tr));
        figures.push_back(tune_threshold_figure(sweep, eigen_sweep(tr.spec, 0.05, u_hi, 160),
                                                options.tune_target_u_crit, tuned_u));
      } catch (const InvalidInput& e) {
        warn(std::string("tuned vessel invalid: ") + e.what());
      }
    }
    if (!tr.usable()) warn("tuning: " + tr.brief_report());
    J["tuning"] = jt;
    tune_html = fmt::format(
        "<p>Free parameter a22 (bounded), target: critical speed {} m/s (the ship made unstable "
        "above {} m/s). Algorithm {}: status <b>{}</b> ({}), {} evaluations, objective {}. The "
        "tuned vessel's numerical u_crit: <b>{} m/s</b> (eq. 24: {} m/s).</p><table><tr><th>key"
        "</th><th>initial</th><th>tuned</th><th>bounds</th></tr>{}</table>",
        cell(options.tune_target_u_crit), cell(options.tune_target_u_crit), esc(tr.algorithm),
        esc(an::to_string(tr.status)), esc(tr.nlopt_result), tr.evaluations,
        fmt::format("{:.3e}", tr.objective), cell(tuned_u),
        cell(jt.contains("tuned_u_crit_closed_form") && !jt["tuned_u_crit_closed_form"].is_null()
                 ? jt["tuned_u_crit_closed_form"].get<double>()
                 : kNaN),
        prow);
  }

  // ---- render --------------------------------------------------------------------------
  progress(options.plots ? fmt::format("rendering {} figures with gnuplot", figures.size())
                         : "writing figure data and scripts (--no-plots)");
  RenderOptions ro;
  ro.gnuplot = options.gnuplot;
  ro.run_gnuplot = options.plots;
  out.render = render_figures(figures, dir, ro);
  progress(out.render.message);
  if (options.plots && !out.render.gnuplot) warn(out.render.message);
  for (const auto& f : out.render.figures)
    if (f.status == RenderStatus::kFailed || f.status == RenderStatus::kInvalid)
      warn(fmt::format("figure {}: {}", f.name, f.message));
  J["gnuplot"] = {{"found", out.render.gnuplot.has_value()},
                  {"path", out.render.gnuplot ? out.render.gnuplot->string() : ""},
                  {"plots_requested", options.plots},
                  {"message", out.render.message},
                  {"rendered", out.render.rendered},
                  {"processes", out.render.processes},
                  {"seconds", out.render.seconds}};
  J["figures"] = json::array();
  std::string fig_html;
  for (std::size_t i = 0; i < figures.size(); ++i) {
    const auto& fo = out.render.figures[i];
    const Figure& f = figures[i];
    J["figures"].push_back({{"name", f.name},
                            {"title", f.title},
                            {"status", std::string(to_string(fo.status))},
                            {"message", fo.message},
                            {"png", fo.png.empty() ? "" : fo.png.filename().string()},
                            {"svg", fo.svg.empty() ? "" : fo.svg.filename().string()},
                            {"dat", fo.dat.empty() ? "" : fo.dat.filename().string()},
                            {"gp", fo.gp.empty() ? "" : fo.gp.filename().string()}});
    std::string body;
    if (fo.status == RenderStatus::kRendered)
      body = fmt::format("<a href=\"{0}.svg\"><img src=\"{0}.png\" alt=\"{1}\"></a>", f.name,
                         esc(f.title));
    else
      body = fmt::format("<p class=\"warn\">Figure not drawn: {}.</p>", esc(fo.message));
    fig_html += fmt::format(
        "<figure id=\"fig-{0}\">{1}<figcaption><b>Figure {2}. {3}</b> {4}<br>Files: {5}<a "
        "href=\"{0}.dat\">{0}.dat</a> · <a href=\"{0}.gp\">{0}.gp</a> (re-run: <code>gnuplot "
        "{0}.gp</code>)</figcaption></figure>",
        f.name, body, i + 1, esc(f.title), esc(f.caption),
        fo.status == RenderStatus::kRendered
            ? fmt::format("<a href=\"{0}.png\">{0}.png</a> · <a href=\"{0}.svg\">{0}.svg</a> · ",
                          f.name)
            : std::string());
  }

  // ---- page ----------------------------------------------------------------------------
  std::string warn_html;
  for (const auto& w : out.warnings) warn_html += "<li>" + esc(w) + "</li>";
  if (!warn_html.empty())
    warn_html = "<div class=\"warn\"><b>Notes:</b><ul>" + warn_html + "</ul></div>";
  std::string plot_notice;
  if (!options.plots)
    plot_notice =
        "<p class=\"warn\">Plots disabled (--no-plots): figures are given as .dat "
        "data and .gp gnuplot scripts only.</p>";
  else if (!out.render.gnuplot)
    plot_notice =
        "<p class=\"warn\">gnuplot was not found on PATH, so no figure images were "
        "drawn. Tables and figure data (.dat, .gp) are written; install gnuplot "
        "(Debian: gnuplot-nox) and run <code>gnuplot NAME.gp</code> in this folder, or "
        "re-run <code>shipstab report</code>.</p>";
  const std::string page = fmt::format(
      R"(<!DOCTYPE html>
<html lang="en"><head><meta charset="utf-8"><title>shipstab stability report — {name}</title>
<style>
body{{font-family:sans-serif;max-width:1200px;margin:1em auto;padding:0 1em;color:#222;line-height:1.4}}
h1{{border-bottom:2px solid #246;}} h2{{color:#246;border-bottom:1px solid #ccd;margin-top:1.6em}}
table{{border-collapse:collapse;margin:.5em 0}} td,th{{border:1px solid #bbc;padding:2px 8px;text-align:right}}
th{{background:#eef}} td:first-child{{text-align:left}} table.matrix td{{font-family:monospace}}
.unit{{color:#666;font-size:90%}} .warn{{background:#fff4e0;border:1px solid #e0a040;padding:.4em .8em}}
.cols{{display:flex;gap:2em;flex-wrap:wrap}} figure{{margin:1.5em 0}} figure img{{max-width:100%;border:1px solid #ddd}}
figcaption{{font-size:92%;color:#333}} code{{background:#f4f4f8;padding:0 3px}} footer{{color:#666;font-size:90%;margin-top:2em}}
</style></head>
<body data-images="pending">
<h1>Directional stability report: {name}</h1>
<p>Linearization and stability analysis of the 3-DOF (surge, sway, yaw) maneuvering model of
M. Marley, <i>Technical note: Maneuvering model of an idealized ship</i> (2020). SI units and
radians throughout; ν = (u, v, r) body-fixed, ν<sub>r</sub> = ν − ν<sub>c</sub> relative to the water.</p>
<p><b>Critical speed:</b> eq. (24) {ucf} m/s, numerical {unum} m/s (note: 4.56 m/s). The ship is
directionally stable below and unstable above it.</p>
{plot_notice}{warn_html}
<p>Contents: <a href="#vessel">1. Vessel</a> · <a href="#note">2. The note's numbers</a> ·
<a href="#eig">3. Eigenvalues</a> · <a href="#turns">4. Steady turns and folds</a> ·
<a href="#pivot">5. Pivot point</a> · <a href="#sim">6. Example simulation</a> ·
<a href="#tune">7. Tuning</a> · <a href="#figs">8. Figures</a> · <a href="report.json">report.json</a></p>
{vessel}
<h2 id="note">2. The note's numbers beside the computed values</h2>
<table><tr><th>quantity</th><th>equation</th><th>note</th><th>computed</th><th>unit</th><th>rel. diff.</th><th>how</th></tr>{note_rows}</table>
<h2 id="eig">3. Sway–yaw eigenvalues at chosen speeds</h2>
<p>Closed form eq. (22) against the numerical eigenvalues of the analytic Jacobian (2×2 (v, r) block).</p>
<table><tr><th>u0 [m/s]</th><th></th><th>eq. (22) [1/s]</th><th>numerical [1/s]</th><th>rel. diff.</th></tr>{eig_rows}</table>
<p>Critical-speed solver: {crit_report}</p>
<h2 id="turns">4. Steady turns and folds</h2>
<p>Steady turns at fixed surge speed (F_v = 0) by pseudo-arclength continuation from straight
motion, yaw rate r ∈ [−{rmax}, {rmax}] rad/s; folds located where dF_r/ds = 0. Stability of
the sway–yaw system with the surge speed held. Data: <a href="steady_turns.csv">steady_turns.csv</a>.</p>
<table><tr><th>u [m/s]</th><th>vs u_crit</th><th>straight-line max Re λ [1/s]</th><th>stable points</th><th>folds (r, F_r)</th><th>loop width |ΔF_r| [N m]</th><th>continuation</th></tr>{turn_rows}</table>
<h2 id="pivot">5. Pivot point</h2>
<table><tr><th>u [m/s]</th><th>eq. (27) m11 u/d22 [m]</th><th>r [rad/s]</th><th>steady turn −v/r [m]</th><th>rel. diff.</th></tr>{pivot_rows}</table>
<h2 id="sim">6. Example simulation</h2>{sim_html}
<h2 id="tune">7. Tuning example</h2>{tune_html}
<h2 id="figs">8. Figures</h2><p>{render_msg}</p>{fig_html}
<footer>Generated by shipstab {version}. Command: <code>{cmd}</code>. Wall time of the report: {secs} s.</footer>
<script>
(function(){{
  function check(){{
    var imgs=Array.prototype.slice.call(document.images), bad=[];
    imgs.forEach(function(i){{ if(!(i.complete && i.naturalWidth>0)) bad.push(i.getAttribute('src')); }});
    var state = imgs.length===0 ? 'no-images' : (bad.length===0 ? 'all-loaded' : 'missing:'+bad.join(','));
    document.body.setAttribute('data-images', state);
    document.body.setAttribute('data-image-count', String(imgs.length));
  }}
  window.addEventListener('load', check);
}})();
</script>
</body></html>
)",
      fmt::arg("name", esc(spec.name)), fmt::arg("ucf", cell(u_crit_cf)),
      fmt::arg("unum", cell(crit.u_crit)), fmt::arg("plot_notice", plot_notice),
      fmt::arg("warn_html", warn_html), fmt::arg("vessel", html_sections),
      fmt::arg("note_rows", note_rows), fmt::arg("eig_rows", eig_rows),
      fmt::arg("crit_report", esc(crit.brief_report())), fmt::arg("rmax", cell(r_max)),
      fmt::arg("turn_rows", turn_rows), fmt::arg("pivot_rows", pivot_rows),
      fmt::arg("sim_html", sim_html), fmt::arg("tune_html", tune_html),
      fmt::arg("render_msg", esc(out.render.message)), fmt::arg("fig_html", fig_html),
      fmt::arg("version", esc(shipstab_version())), fmt::arg("cmd", esc(options.command_line)),
      fmt::arg("secs",
               fmt::format(
                   "{:.2f}",
                   std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count())));
  out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  J["warnings"] = out.warnings;
  J["seconds"] = out.seconds;
  out.report_json = dir / "report.json";
  out.index_html = dir / "index.html";
  write_file_atomically(out.report_json, J.dump(2) + "\n");
  write_file_atomically(out.index_html, page);
  return out;
}

}  // namespace shipstab::plots
