// `shipstab simulate`: time simulation of the maneuvering model, trajectory to CSV.
#include <fmt/format.h>

#include <cmath>
#include <filesystem>
#include <iostream>
#include <memory>

#include "cli_common.h"
#include "shipstab/analysis/stability.h"
#include "shipstab/scenario.h"
#include "shipstab/vessel_io.h"

namespace shipstab::cli {

namespace {

struct SimulateOptions {
  VesselOptions vessel;
  OutputOptions output;
  std::string scenario;
  std::string pose, velocity, force, current;
  std::string integrator;
  double duration{0.0}, dt{0.0}, output_interval{0.0}, abs_tol{0.0}, rel_tol{0.0};
  long max_steps{0};
  CLI::App* verb{nullptr};
  bool given(const char* flag) const { return verb->count(flag) > 0; }
};

std::string optional_num(const std::optional<double>& v) {
  return v ? num(*v) : std::string();
}

// The trajectory CSV: t,x,y,psi,u,v,r first (DESIGN.md), then derived columns. An empty field
// means "undefined" (χ, β at U = 0; β_r at U_r = 0; x_p, x_pr at r = 0), never a made-up number.
std::string trajectory_csv(const SimulationResult& result, const Current& current) {
  std::string out = "t,x,y,psi,u,v,r,U,chi,beta,u_r,v_r,beta_r,U_r,x_p,x_pr,F_u,F_v,F_r\n";
  out.reserve(out.size() + result.samples.size() * 200);
  for (const Sample& s : result.samples) {
    const Vec3 nu_r = s.nu - current_velocity(current, s.p(2));
    fmt::format_to(std::back_inserter(out),
                   "{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{}\n", num(s.t),
                   num(s.p(0)), num(s.p(1)), num(s.p(2)), num(s.nu(0)), num(s.nu(1)), num(s.nu(2)),
                   num(speed(s.nu)), optional_num(course_angle(s.p(2), s.nu)),
                   optional_num(drift_angle(s.nu)), num(nu_r(0)), num(nu_r(1)),
                   optional_num(relative_drift_angle(nu_r)), num(relative_speed(nu_r)),
                   optional_num(pivot_point(s.nu)), optional_num(relative_pivot_point(nu_r)),
                   num(s.force(0)), num(s.force(1)), num(s.force(2)));
  }
  return out;
}

std::string summary(const SimulationResult& result, const Scenario& scenario, const Vessel& vessel,
                    bool json) {
  const Sample& last = result.samples.back();
  double max_abs_r = 0.0;
  for (const auto& s : result.samples) max_abs_r = std::max(max_abs_r, std::abs(s.nu(2)));
  const double energy = kinetic_energy(vessel, scenario.input.current, last.p(2), last.nu);
  if (json) {
    return fmt::format(
        "{{\"status\": {}, \"integrator\": {}, \"samples\": {}, \"steps\": {}, "
        "\"rejected_steps\": {}, \"final_time\": {}, \"u0\": {}, \"final\": {{\"x\": {}, \"y\": "
        "{}, "
        "\"psi\": {}, \"u\": {}, \"v\": {}, \"r\": {}}}, \"max_abs_r\": {}, "
        "\"final_kinetic_energy\": {}}}\n",
        json_str(to_string(result.status)), json_str(to_string(scenario.options.integrator)),
        result.samples.size(), result.steps, result.rejected_steps, json_num(result.final_time),
        json_num(scenario.input.nu0(0)), json_num(last.p(0)), json_num(last.p(1)),
        json_num(last.p(2)), json_num(last.nu(0)), json_num(last.nu(1)), json_num(last.nu(2)),
        json_num(max_abs_r), json_num(energy));
  }
  return fmt::format(
      "simulate: {} ({} integrator), {} samples, {} steps ({} rejected)\n"
      "  initial u = {:.6g} m/s, final t = {} s\n"
      "  final pose x = {:.6g} m, y = {:.6g} m, psi = {:.6g} rad\n"
      "  final velocity u = {:.6g} m/s, v = {:.6g} m/s, r = {:.6g} rad/s\n"
      "  max |r| = {:.6g} rad/s, final kinetic energy = {:.6g} J\n",
      to_string(result.status), to_string(scenario.options.integrator), result.samples.size(),
      result.steps, result.rejected_steps, scenario.input.nu0(0), result.final_time, last.p(0),
      last.p(1), last.p(2), last.nu(0), last.nu(1), last.nu(2), max_abs_r, energy);
}

void run(const SimulateOptions& o) {
  check_output_path(o.output.out);
  Scenario scenario;
  VesselSpec spec;
  if (!o.scenario.empty()) {
    scenario = load_scenario(o.scenario);
    if (!scenario.vessel_file.empty() && o.vessel.file.empty()) {
      VesselOptions from_scenario = o.vessel;
      from_scenario.file = scenario.vessel_file;
      spec = resolve_spec(from_scenario);
    } else {
      spec = resolve_spec(o.vessel);
    }
  } else {
    spec = resolve_spec(o.vessel);
  }
  // Flags given explicitly override the scenario file.
  if (o.given("--initial-pose")) scenario.input.p0 = parse_vec3(o.pose, "--initial-pose");
  if (o.given("--initial-velocity")) {
    scenario.input.nu0 = parse_vec3(o.velocity, "--initial-velocity");
    scenario.start_at_critical_speed = false;
  }
  if (o.given("--force")) {
    scenario.input.force.initial = parse_vec3(o.force, "--force");
    scenario.input.force.steps.clear();
  }
  if (o.given("--current")) scenario.input.current = parse_current(o.current, "--current");
  // Each numeric flag is checked on its own, so the message names it.
  auto take = [&](const char* flag, double value, double& field) {
    if (!o.given(flag)) return;
    check_positive(value, flag);
    field = value;
  };
  take("--duration", o.duration, scenario.options.duration);
  take("--dt", o.dt, scenario.options.dt);
  take("--output-interval", o.output_interval, scenario.options.output_interval);
  take("--abs-tol", o.abs_tol, scenario.options.abs_tol);
  take("--rel-tol", o.rel_tol, scenario.options.rel_tol);
  if (o.given("--max-steps")) {
    if (o.max_steps <= 0)
      throw UsageError(fmt::format("--max-steps must be > 0, got {}", o.max_steps));
    scenario.options.max_steps = o.max_steps;
  }
  if (o.given("--output-interval") && scenario.options.output_interval > scenario.options.duration)
    throw UsageError(fmt::format("--output-interval {} must not exceed the duration {} s",
                                 num(scenario.options.output_interval),
                                 num(scenario.options.duration)));
  if (o.given("--integrator"))
    scenario.options.integrator = o.integrator == "rk4" ? Integrator::kRk4 : Integrator::kAdaptive;
  std::string why;
  if (!scenario.options.is_valid(&why)) {
    // The flags were checked one by one above; what remains comes from the scenario file.
    throw InvalidInput(fmt::format("{}: {}", o.scenario.empty() ? "simulate" : o.scenario, why));
  }

  const Vessel vessel(spec);
  std::optional<double> u_crit;
  if (scenario.start_at_critical_speed) {
    const auto result = analysis::critical_speed(vessel);
    if (!result.usable() || !result.u_crit)
      throw NumericalFailure(
          fmt::format("start_at_critical_speed: no critical speed ({})", result.brief_report()));
    u_crit = result.u_crit;
  }
  apply_scenario_flags(vessel, u_crit, scenario);

  const SimulationResult result = simulate(vessel, scenario.input, scenario.options);
  if (!result.ok())
    throw NumericalFailure(fmt::format("simulation failed: {}", result.brief_report()));
  const std::string csv = trajectory_csv(result, scenario.input.current);
  if (o.output.out.empty()) {
    std::cout << csv;
    if (o.output.json) std::cerr << summary(result, scenario, vessel, true);
  } else {
    write_file_atomically(o.output.out, csv);
    std::cout << summary(result, scenario, vessel, o.output.json);
  }
}

}  // namespace

void register_simulate(CLI::App& app) {
  auto opts = std::make_shared<SimulateOptions>();
  auto* verb = app.add_subcommand(
      "simulate",
      "Simulate the model in time; trajectory CSV t,x,y,psi,u,v,r,U,chi,beta,u_r,v_r,beta_r,U_r,"
      "x_p,x_pr,F_u,F_v,F_r (SI, rad; empty field = undefined)");
  opts->verb = verb;
  add_vessel_options(*verb, opts->vessel);
  add_output_options(*verb, opts->output);
  verb->add_option("--scenario", opts->scenario,
                   "Scenario file (TOML): initial state, current, force steps, duration");
  verb->add_option("--initial-pose", opts->pose, "x,y,psi [m, m, rad] (default 0,0,0)");
  verb->add_option("--initial-velocity", opts->velocity, "u,v,r [m/s, m/s, rad/s] (default 0,0,0)");
  verb->add_option("--force", opts->force, "Constant Fu,Fv,Fr [N, N, N m] (default 0,0,0)");
  verb->add_option("--current", opts->current, "speed,direction [m/s, rad] (default 0,0)");
  verb->add_option("--duration", opts->duration, "Duration [s] (default 100)");
  verb->add_option("--dt", opts->dt, "RK4 step / adaptive initial step [s] (default 0.05)");
  verb->add_option("--output-interval", opts->output_interval, "Sample spacing [s] (default 1)");
  verb->add_option("--abs-tol", opts->abs_tol, "Adaptive absolute tolerance (default 1e-8)");
  verb->add_option("--rel-tol", opts->rel_tol, "Adaptive relative tolerance (default 1e-8)");
  verb->add_option("--max-steps", opts->max_steps, "Step limit (default 1e7)");
  verb->add_option("--integrator", opts->integrator, "rk4 | adaptive (default adaptive)")
      ->check(CLI::IsMember({"rk4", "adaptive"}));
  verb->callback([opts] { run(*opts); });
}

}  // namespace shipstab::cli
