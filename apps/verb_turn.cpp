// `shipstab turn`: steady turns without current.
//   --u U --r R       (a) the turn at surge speed U and yaw rate R: v, forces, stability, x_p.
//   --force Fu,Fv,Fr  (b) every equilibrium under a constant force, with stability.
//   --input NAME=VALUE (b) every equilibrium under fixed inputs (e.g. delta=0.1, n=10; with
//                     --force the force too), any model.
#include <fmt/format.h>

#include <memory>
#include <numbers>
#include <optional>

#include "cli_common.h"
#include "model_options.h"
#include "shipstab/analysis/steady_turn.h"

namespace shipstab::cli {
namespace {

struct TurnArgs {
  VesselOptions vessel{};
  OutputOptions output{};
  std::optional<double> u{}, r{};
  std::string force{};
  std::string current{};
  std::vector<std::string> inputs{};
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

// The model's own inputs (delta, n, …: every input before F_u, F_v, F_r) and the kink flag.
std::string model_extras_text(const Model& model, const analysis::Equilibrium& e,
                              std::string_view indent) {
  std::string out;
  const auto info = model.inputs();
  for (int i = 0; i + 3 < model.input_count(); ++i)
    out += fmt::format("{}{} = {} {}\n", indent, info[static_cast<std::size_t>(i)].name,
                       num(e.input(i)), info[static_cast<std::size_t>(i)].unit);
  if (e.kink) {
    analysis::Equilibrium other = e;
    other.eigenvalues = e.eigenvalues_other_side;
    out += fmt::format("{}kink = true\n{}eigenvalues_other_side = {} 1/s\n", indent, indent,
                       eigen_text(other));
  }
  return out;
}

std::string model_extras_json(const Model& model, const analysis::Equilibrium& e) {
  std::string out;
  const auto info = model.inputs();
  for (int i = 0; i + 3 < model.input_count(); ++i) {
    const auto name = info[static_cast<std::size_t>(i)].name;
    out += fmt::format(", {}: {}", json_str(name), json_num(e.input(i)));
    if (name == "delta")
      out += fmt::format(", \"delta_deg\": {}", json_num(e.input(i) * 180.0 / std::numbers::pi));
  }
  if (e.kink) {
    analysis::Equilibrium other = e;
    other.eigenvalues = e.eigenvalues_other_side;
    out += fmt::format(", \"kink\": true, \"eigenvalues_other_side\": {}", eigen_json(other));
  }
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

std::string equilibrium_json(const analysis::Equilibrium& e, const std::string& extras = "") {
  return fmt::format(
      "{{\"u\": {}, \"v\": {}, \"r\": {}, \"F_u\": {}, \"F_v\": {}, \"F_r\": {}, \"eigenvalues\": "
      "{}, \"max_real\": {}, \"stability\": {}, \"x_p\": {}, \"residual\": {}{}}}",
      json_num(e.nu(0)), json_num(e.nu(1)), json_num(e.nu(2)), json_num(e.force(0)),
      json_num(e.force(1)), json_num(e.force(2)), eigen_json(e), json_num(e.max_real),
      json_str(to_string(e.stability)), e.pivot_point ? json_num(*e.pivot_point) : "null",
      json_num(e.residual), extras);
}

void run(const TurnArgs& a) {
  const bool by_speed = a.u.has_value() || a.r.has_value();
  if (!by_speed && a.force.empty() && a.inputs.empty())
    throw UsageError("turn: give either --u and --r, or --force Fu,Fv,Fr, or --input NAME=VALUE");
  if (by_speed && !(a.u && a.r))
    throw UsageError(a.u ? "--r is required with --u" : "--u is required with --r");
  check_output_path(a.output.out);
  const Current current = a.current.empty() ? Current{} : parse_current(a.current, "--current");
  if (current.speed != 0.0)
    throw InvalidInput(fmt::format(
        "--current {}: steady turns need no current (the body-frame current rotates in a turn)",
        a.current));
  const std::unique_ptr<Model> model = resolve_model(a.vessel);
  std::string out;
  if (by_speed) {
    const auto t = analysis::steady_turn(*model, current, *a.u, *a.r);
    if (!t.usable()) throw NumericalFailure("turn --u/--r: " + t.brief_report());
    if (a.output.json) {
      out = fmt::format(
          "{{\"mode\": \"turn\", \"status\": {}, \"iterations\": {}, \"evaluations\": {}, "
          "\"equilibrium\": {}}}\n",
          json_str(to_string(t.status)), t.iterations, t.evaluations,
          equilibrium_json(t.equilibrium, model_extras_json(*model, t.equilibrium)));
    } else {
      out = fmt::format("# steady turn at u = {} m/s, r = {} rad/s: {}\n", num(*a.u), num(*a.r),
                        t.brief_report()) +
            equilibrium_text(t.equilibrium, "") + model_extras_text(*model, t.equilibrium, "");
    }
  } else {
    const Vec3 force = a.force.empty() ? Vec3::Zero() : parse_vec3(a.force, "--force");
    InputVec input = model->default_input();
    if (!a.force.empty()) input.tail<3>() = force;
    apply_inputs(*model, a.inputs, "--input", input);
    const std::string mode = a.force.empty() ? "--input" : "--force";
    const auto s = analysis::steady_states(*model, current, input);
    if (!s.usable()) throw NumericalFailure("turn " + mode + ": " + s.brief_report());
    if (a.output.json) {
      std::string list;
      for (const auto& e : s.equilibria)
        list += (list.empty() ? "" : ", ") + equilibrium_json(e, model_extras_json(*model, e));
      out = fmt::format(
          "{{\"mode\": \"equilibria\", \"status\": {}, \"starts\": {}, \"converged_starts\": {}, "
          "\"iterations\": {}, \"max_residual\": {}, \"equilibria\": [{}]}}\n",
          json_str(to_string(s.status)), s.starts, s.converged_starts, s.iterations,
          json_num(s.max_residual), list);
    } else {
      const Vec3 f = model->external_force(input);
      out = fmt::format("# equilibria under F = ({}, {}, {}){}: {}\n", num(f(0)), num(f(1)),
                        num(f(2)), a.inputs.empty() ? "" : " and the --input values",
                        s.brief_report());
      for (std::size_t i = 0; i < s.equilibria.size(); ++i)
        out += fmt::format("equilibrium {}:\n", i + 1) + equilibrium_text(s.equilibria[i], "  ") +
               model_extras_text(*model, s.equilibria[i], "  ");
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
      "point); --force and/or --input NAME=VALUE give every equilibrium under those fixed inputs");
  add_vessel_options(*verb, args->vessel);
  add_output_options(*verb, args->output);
  auto* u = verb->add_option("--u", args->u, "Surge speed u [m/s] (with --r)");
  auto* r = verb->add_option("--r", args->r, "Yaw rate r [rad/s] (with --u)");
  auto* f = verb->add_option("--force", args->force,
                             "Force Fu,Fv,Fr [N, N, N m]: list every equilibrium");
  f->excludes(u)->excludes(r);
  add_input_option(*verb, args->inputs,
                   "NAME=VALUE: a fixed input (e.g. delta=0.1 [rad], delta_deg=5, n=10 [1/s]); "
                   "lists every equilibrium under the inputs (with --force); repeatable");
  verb->get_option("--input")->excludes(u)->excludes(r);
  verb->add_option("--current", args->current,
                   "Current speed,direction [m/s, rad]; only 0 is accepted (steady turns need no "
                   "current)");
  verb->callback([args] { run(*args); });
}

}  // namespace shipstab::cli
