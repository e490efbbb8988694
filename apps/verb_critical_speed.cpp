// `shipstab critical-speed`: eq. (24) and the numerical root of max Re λ(u) = 0 (TOMS 748).
#include <fmt/format.h>

#include <map>
#include <memory>

#include "cli_common.h"
#include "model_options.h"
#include "shipstab/analysis/stability.h"

namespace shipstab::cli {

namespace {

struct CriticalSpeedArgs {
  VesselOptions vessel{};
  OutputOptions output{};
  std::string u_min{"0.01"}, u_max{"20"};
  analysis::Subsystem subsystem{analysis::Subsystem::kSwayYaw};
  int n_bracket{64};
};

void run(const CriticalSpeedArgs& a) {
  check_output_path(a.output.out);
  analysis::CriticalSpeedOptions o;
  o.u_min = parse_number(a.u_min, "--u-min");
  o.u_max = parse_number(a.u_max, "--u-max");
  check_positive(o.u_min, "--u-min");
  check_range(o.u_min, o.u_max, "--u-min", "--u-max");
  check_count(a.n_bracket, "--n-bracket", 1, 1'000'000);
  o.n_bracket = a.n_bracket;
  o.subsystem = a.subsystem;
  const std::unique_ptr<Model> model = resolve_model(a.vessel);  // any form
  const auto* vessel = dynamic_cast<const Vessel*>(model.get());
  const analysis::CriticalSpeedResult r = analysis::critical_speed(*model, o);
  if (r.status == analysis::SolverStatus::kNotConverged ||
      r.status == analysis::SolverStatus::kInvalid)
    throw NumericalFailure("critical speed did not converge: " + r.message);

  std::string closed_reason;
  if (!r.closed_form) {
    closed_reason =
        o.subsystem != analysis::Subsystem::kSwayYaw ? "eq. (24) is for the sway-yaw subsystem"
        : !vessel ? fmt::format("eq. (24) is for the matrix vessel, not a {} model", model->form())
                  : (analysis::sway_yaw_matrix_closed_form(*vessel, 1.0)
                         ? "a22 <= a11: stable at every speed"
                         : "vessel has couplings or isotropic sway drag");
  }
  std::vector<analysis::CriticalSpeedSensitivity> sens;
  if (r.usable()) sens = analysis::critical_speed_sensitivities(*model, o);

  std::string out;
  if (a.output.json) {
    out += "{\n";
    out += fmt::format("  \"status\": {},\n  \"kind\": {},\n", json_str(to_string(r.status)),
                       json_str(to_string(r.kind)));
    out += fmt::format("  \"u_crit\": {},\n", r.u_crit ? json_num(*r.u_crit) : "null");
    out +=
        fmt::format("  \"closed_form\": {},\n", r.closed_form ? json_num(*r.closed_form) : "null");
    out += fmt::format("  \"closed_form_note\": {},\n", json_str(closed_reason));
    out += fmt::format("  \"iterations\": {},\n  \"evaluations\": {},\n  \"residual\": {},\n",
                       r.iterations, r.evaluations, json_num(r.residual));
    out +=
        fmt::format("  \"u_min\": {},\n  \"u_max\": {},\n", json_num(o.u_min), json_num(o.u_max));
    out += "  \"sensitivities\": [";
    for (std::size_t i = 0; i < sens.size(); ++i) {
      const auto& s = sens[i];
      out += fmt::format(
          "{}\n    {{\"key\": {}, \"value\": {}, \"analytic\": {}, \"numeric\": {}, \"step\": {}}}",
          i ? "," : "", json_str(s.key), json_num(s.value),
          s.analytic ? json_num(*s.analytic) : "null", s.numeric ? json_num(*s.numeric) : "null",
          json_num(s.step));
    }
    out += sens.empty() ? "],\n" : "\n  ],\n";
    out += fmt::format("  \"message\": {}\n}}\n", json_str(r.message));
  } else {
    if (r.closed_form)
      out += fmt::format("closed form, eq. (24): {} m/s\n", num(*r.closed_form));
    else
      out += fmt::format("closed form, eq. (24): n/a ({})\n", closed_reason);
    if (r.u_crit) {
      out += fmt::format("numerical u_crit:      {} m/s\n", num(*r.u_crit));
      out += fmt::format("crossing kind:         {}\n", to_string(r.kind));
    } else if (r.kind == analysis::CrossingKind::kStableAtEverySpeed ||
               r.kind == analysis::CrossingKind::kUnstableAtEverySpeed) {
      out += fmt::format(
          "numerical u_crit:      none: {} at every speed (speed-scaled model)\n",
          r.kind == analysis::CrossingKind::kStableAtEverySpeed ? "stable" : "unstable");
    } else if (r.kind == analysis::CrossingKind::kNone) {
      out += fmt::format("numerical u_crit:      none: stable throughout the range [{}, {}] m/s\n",
                         num(o.u_min), num(o.u_max));
    } else {
      out +=
          fmt::format("numerical u_crit:      none: unstable throughout the range [{}, {}] m/s\n",
                      num(o.u_min), num(o.u_max));
    }
    out += fmt::format("iterations:            {} ({} eigenvalue evaluations)\n", r.iterations,
                       r.evaluations);
    out += fmt::format("residual max Re(lambda): {} 1/s\n", num(r.residual));
    for (const auto& s : sens) {
      out += fmt::format("d u_crit / d {}: analytic {}, central difference {}\n", s.key,
                         s.analytic ? num(*s.analytic) : "n/a",
                         s.numeric ? num(*s.numeric) : "n/a (" + s.message + ")");
    }
    out += r.message + "\n";
  }
  write_output(a.output, out);
}

}  // namespace

void register_critical_speed(CLI::App& app) {
  auto args = std::make_shared<CriticalSpeedArgs>();
  auto* verb = app.add_subcommand(
      "critical-speed",
      "Critical speed: eq. (24) where it applies and the first sign change of max Re(lambda) "
      "in [u-min, u-max] (bracketing + TOMS 748), its kind (pitchfork/hopf), and "
      "d u_crit / d a11, a22, a33. 'Stable throughout the range' is a successful answer; a "
      "solver that does not converge exits 1");
  add_vessel_options(*verb, args->vessel);
  add_output_options(*verb, args->output);
  verb->add_option("--u-min", args->u_min, "Lower end of the search [m/s], > 0 (default 0.01)");
  verb->add_option("--u-max", args->u_max, "Upper end of the search [m/s] (default 20)");
  verb->add_option("--n-bracket", args->n_bracket,
                   "Grid intervals scanned for the first sign change (default 64)");
  const std::map<std::string, analysis::Subsystem> subsystems{
      {"sway-yaw", analysis::Subsystem::kSwayYaw},
      {"velocity", analysis::Subsystem::kVelocity},
      {"full", analysis::Subsystem::kFull}};
  verb->add_option("--subsystem", args->subsystem,
                   "Linearization: sway-yaw (2x2, eq. 21), velocity (3x3) or full (6x6); "
                   "default sway-yaw")
      ->transform(CLI::CheckedTransformer(subsystems, CLI::ignore_case));
  verb->callback([args] { run(*args); });
}

}  // namespace shipstab::cli
