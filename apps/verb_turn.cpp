// `shipstab turn`: steady turns without current.
//   --u U --r R       (a) the turn at surge speed U and yaw rate R: v, forces, stability, x_p.
//   --force Fu,Fv,Fr  (b) every equilibrium under a constant force, with stability.
#include <fmt/format.h>

#include <memory>

#include "cli_common.h"
#include "shipstab/analysis/steady_turn.h"

namespace shipstab::cli {
namespace {

struct TurnArgs {
  VesselOptions vessel{};
  OutputOptions output{};
  std::string u{}, r{};
  std::string force{};
  std::string current{};
};

struct TurnRequest {
  bool by_speed{false};
  double u{0.0}, r{0.0};
  Vec3 force{Vec3::Zero()};
};

// Every flag, first error first (UsageError naming it), before any work.
TurnRequest validate(const TurnArgs& a) {
  TurnRequest q;
  q.by_speed = !a.u.empty() || !a.r.empty();
  if (!q.by_speed && a.force.empty())
    throw UsageError("turn: give either --u and --r, or --force Fu,Fv,Fr");
  if (q.by_speed && (a.u.empty() || a.r.empty()))
    throw UsageError(!a.u.empty() ? "--r is required with --u" : "--u is required with --r");
  if (q.by_speed) {
    q.u = parse_quantity(a.u, "--u", bounds::kSpeed);
    q.r = parse_quantity(a.r, "--r", bounds::kYawRate);
  } else {
    q.force = parse_vec3(a.force, "--force", kForceBounds);
  }
  const Current current = a.current.empty() ? Current{} : parse_current(a.current, "--current");
  if (current.speed != 0.0)
    throw InvalidInput(fmt::format(
        "--current {}: steady turns need no current (the body-frame current rotates in a turn)",
        a.current));
  a.output.target().check(input_files(a.vessel));
  return q;
}

std::string eigen_text(const analysis::Equilibrium& e) {
  std::string out;
  for (const auto& l : e.eigenvalues) {
    if (!out.empty()) out += ", ";
    out += l.imag() == 0.0 ? num(l.real()) : fmt::format("{}{:+}i", num(l.real()), l.imag());
  }
  return out;
}

Json eigen_json(const analysis::Equilibrium& e) {
  Json out = Json::array();
  for (const auto& l : e.eigenvalues) out.push_back({{"re", l.real()}, {"im", l.imag()}});
  return out;
}

std::string equilibrium_text(const analysis::Equilibrium& e, std::string_view indent) {
  return fmt::format(
      "{0}u = {1} m/s\n{0}v = {2} m/s\n{0}r = {3} rad/s\n{0}F_u = {4} N\n{0}F_v = {5} N\n"
      "{0}F_r = {6} N m\n{0}eigenvalues = {7} 1/s\n{0}max_real = {8} 1/s\n{0}stability = {9}\n"
      "{0}x_p = {10}\n{0}residual = {11}\n",
      indent, num(e.nu(0)), num(e.nu(1)), num(e.nu(2)), num(e.force(0)), num(e.force(1)),
      num(e.force(2)), eigen_text(e), num(e.max_real), to_string(e.stability),
      e.pivot_point ? num(*e.pivot_point) + " m" : std::string("undefined (r = 0)"),
      num(e.residual));
}

Json equilibrium_json(const analysis::Equilibrium& e) {
  return Json{{"u", e.nu(0)},
              {"v", e.nu(1)},
              {"r", e.nu(2)},
              {"F_u", e.force(0)},
              {"F_v", e.force(1)},
              {"F_r", e.force(2)},
              {"eigenvalues", eigen_json(e)},
              {"max_real", e.max_real},
              {"stability", to_string(e.stability)},
              {"x_p", json_opt(e.pivot_point)},
              {"residual", e.residual}};
}

std::string turn_at_speed(const Vessel& vessel, const TurnRequest& q, bool json) {
  const auto t = analysis::steady_turn(vessel, Current{}, q.u, q.r);
  if (!t.usable()) throw NumericalFailure("turn --u/--r: " + t.brief_report());
  const Json j{{"mode", "turn"},
               {"status", to_string(t.status)},
               {"iterations", t.iterations},
               {"evaluations", t.evaluations},
               {"equilibrium", equilibrium_json(t.equilibrium)}};
  require_finite(j, "turn");
  if (json) return json_text(j);
  return fmt::format("# steady turn at u = {} m/s, r = {} rad/s: {}\n", num(q.u), num(q.r),
                     t.brief_report()) +
         equilibrium_text(t.equilibrium, "");
}

std::string equilibria_under_force(const Vessel& vessel, const TurnRequest& q, bool json) {
  const auto s = analysis::steady_states(vessel, Current{}, q.force);
  if (!s.usable()) throw NumericalFailure("turn --force: " + s.brief_report());
  Json list = Json::array();
  for (const auto& e : s.equilibria) list.push_back(equilibrium_json(e));
  const Json j{{"mode", "equilibria"},       {"status", to_string(s.status)},
               {"starts", s.starts},         {"converged_starts", s.converged_starts},
               {"iterations", s.iterations}, {"max_residual", s.max_residual},
               {"equilibria", list}};
  require_finite(j, "turn");
  if (json) return json_text(j);
  std::string out = fmt::format("# equilibria under F = ({}, {}, {}): {}\n", num(q.force(0)),
                                num(q.force(1)), num(q.force(2)), s.brief_report());
  for (std::size_t i = 0; i < s.equilibria.size(); ++i)
    out += fmt::format("equilibrium {}:\n", i + 1) + equilibrium_text(s.equilibria[i], "  ");
  return out;
}

void run(const TurnArgs& a) {
  const TurnRequest q = validate(a);
  const Vessel vessel(resolve_spec(a.vessel));
  write_output(a.output, q.by_speed ? turn_at_speed(vessel, q, a.output.json)
                                    : equilibria_under_force(vessel, q, a.output.json));
}

}  // namespace
void register_turn(CLI::App& app) {
  auto args = std::make_shared<TurnArgs>();
  auto* verb = app.add_subcommand(
      "turn",
      "Steady turns without current: --u/--r gives the turn (v, F_u, F_r, eigenvalues, pivot "
      "point); --force gives every equilibrium under that force");
  add_vessel_options(*verb, args->vessel);
  add_output_options(*verb, args->output);
  auto* u = verb->add_option("--u", args->u, "Surge speed u [m/s] (with --r)");
  auto* r = verb->add_option("--r", args->r, "Yaw rate r [rad/s] (with --u)");
  auto* f = verb->add_option("--force", args->force,
                             "Force Fu,Fv,Fr [N, N, N m]: list every equilibrium");
  f->excludes(u)->excludes(r);
  verb->add_option("--current", args->current,
                   "Current speed,direction [m/s, rad]; only 0 is accepted (steady turns need no "
                   "current)");
  verb->callback([args] { run(*args); });
}

}  // namespace shipstab::cli
