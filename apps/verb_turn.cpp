// `shipstab turn`: steady turns without current.
//   --u U --r R       (a) the turn at surge speed U and yaw rate R: v, forces, stability, x_p.
//   --force Fu,Fv,Fr  (b) every equilibrium under a constant force, with stability.
#include <fmt/format.h>

#include <memory>
#include <optional>

#include "cli_common.h"
#include "shipstab/analysis/steady_turn.h"

namespace shipstab::cli {
namespace {

struct TurnArgs {
  VesselOptions vessel{};
  OutputOptions output{};
  std::optional<double> u{}, r{};
  std::string force{};
  std::string current{};
};

std::string eigen_text(const analysis::Equilibrium& e) {
  std::string out;
  for (const auto& l : e.eigenvalues) {
    if (!out.empty()) out += ", ";
    out += l.imag() == 0.0 ? num(l.real()) : fmt::format("{}{:+}i", num(l.real()), l.imag());
  }
  return out;
}

std::string eigen_json(const analysis::Equilibrium& e) {
  std::string out = "[";
  for (const auto& l : e.eigenvalues) {
    if (out.size() > 1) out += ", ";
    out += fmt::format("{{\"re\": {}, \"im\": {}}}", json_num(l.real()), json_num(l.imag()));
  }
  return out + "]";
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

std::string equilibrium_json(const analysis::Equilibrium& e) {
  return fmt::format(
      "{{\"u\": {}, \"v\": {}, \"r\": {}, \"F_u\": {}, \"F_v\": {}, \"F_r\": {}, \"eigenvalues\": "
      "{}, \"max_real\": {}, \"stability\": {}, \"x_p\": {}, \"residual\": {}}}",
      json_num(e.nu(0)), json_num(e.nu(1)), json_num(e.nu(2)), json_num(e.force(0)),
      json_num(e.force(1)), json_num(e.force(2)), eigen_json(e), json_num(e.max_real),
      json_str(to_string(e.stability)), e.pivot_point ? json_num(*e.pivot_point) : "null",
      json_num(e.residual));
}

void run(const TurnArgs& a) {
  const bool by_speed = a.u.has_value() || a.r.has_value();
  if (!by_speed && a.force.empty())
    throw UsageError("turn: give either --u and --r, or --force Fu,Fv,Fr");
  if (by_speed && !(a.u && a.r))
    throw UsageError(a.u ? "--r is required with --u" : "--u is required with --r");
  check_output_path(a.output.out);
  const Current current = a.current.empty() ? Current{} : parse_current(a.current, "--current");
  if (current.speed != 0.0)
    throw InvalidInput(fmt::format(
        "--current {}: steady turns need no current (the body-frame current rotates in a turn)",
        a.current));
  const Vessel vessel(resolve_spec(a.vessel));
  std::string out;
  if (by_speed) {
    const auto t = analysis::steady_turn(vessel, current, *a.u, *a.r);
    if (!t.usable()) throw NumericalFailure("turn --u/--r: " + t.brief_report());
    if (a.output.json) {
      out = fmt::format(
          "{{\"mode\": \"turn\", \"status\": {}, \"iterations\": {}, \"evaluations\": {}, "
          "\"equilibrium\": {}}}\n",
          json_str(to_string(t.status)), t.iterations, t.evaluations,
          equilibrium_json(t.equilibrium));
    } else {
      out = fmt::format("# steady turn at u = {} m/s, r = {} rad/s: {}\n", num(*a.u), num(*a.r),
                        t.brief_report()) +
            equilibrium_text(t.equilibrium, "");
    }
  } else {
    const Vec3 force = parse_vec3(a.force, "--force");
    const auto s = analysis::steady_states(vessel, current, force);
    if (!s.usable()) throw NumericalFailure("turn --force: " + s.brief_report());
    if (a.output.json) {
      std::string list;
      for (const auto& e : s.equilibria) list += (list.empty() ? "" : ", ") + equilibrium_json(e);
      out = fmt::format(
          "{{\"mode\": \"equilibria\", \"status\": {}, \"starts\": {}, \"converged_starts\": {}, "
          "\"iterations\": {}, \"max_residual\": {}, \"equilibria\": [{}]}}\n",
          json_str(to_string(s.status)), s.starts, s.converged_starts, s.iterations,
          json_num(s.max_residual), list);
    } else {
      out = fmt::format("# equilibria under F = ({}, {}, {}): {}\n", num(force(0)), num(force(1)),
                        num(force(2)), s.brief_report());
      for (std::size_t i = 0; i < s.equilibria.size(); ++i)
        out += fmt::format("equilibrium {}:\n", i + 1) + equilibrium_text(s.equilibria[i], "  ");
    }
  }
  write_output(a.output, out);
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
