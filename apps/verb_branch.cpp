// `shipstab branch`: the steady-turn branch r(F_r) by pseudo-arclength continuation, at fixed
// surge speed (--u) or fixed thrust (--thrust); folds and the hysteresis loop width.
#include <fmt/format.h>

#include <limits>
#include <memory>
#include <optional>

#include "cli_common.h"
#include "shipstab/analysis/branch.h"

namespace shipstab::cli {
namespace {

struct BranchArgs {
  VesselOptions vessel{};
  OutputOptions output{};
  std::optional<double> u{}, thrust{}, fr_min{}, fr_max{};
  double r_max{0.1};
};

std::string csv(const analysis::BranchResult& b) {
  std::string out = "s,u,v,r,F_u,F_r,max_real,stability\n";
  for (const auto& p : b.points) {
    const auto& e = p.equilibrium;
    out +=
        fmt::format("{},{},{},{},{},{},{},{}\n", num(p.s), num(e.nu(0)), num(e.nu(1)), num(e.nu(2)),
                    num(e.force(0)), num(e.force(2)), num(e.max_real), to_string(e.stability));
  }
  return out;
}

std::string summary_text(const analysis::BranchResult& b, std::string_view prefix) {
  std::string out = fmt::format("{}{}\n", prefix, b.brief_report());
  for (std::size_t i = 0; i < b.folds.size(); ++i) {
    const auto& f = b.folds[i];
    out += fmt::format(
        "{}fold {}: F_r = {} N m, r = {} rad/s, u = {} m/s, v = {} m/s, s = {}, "
        "located = {}, stability {} -> {}\n",
        prefix, i + 1, num(f.equilibrium.force(2)), num(f.equilibrium.nu(2)),
        num(f.equilibrium.nu(0)), num(f.equilibrium.nu(1)), num(f.s), f.located,
        to_string(f.before), to_string(f.after));
  }
  out += fmt::format("{}loop_width = {}\n", prefix,
                     b.loop_width ? num(*b.loop_width) + " N m" : std::string("none"));
  return out;
}

std::string summary_json(const analysis::BranchResult& b, const analysis::BranchOptions& o) {
  std::string folds;
  for (const auto& f : b.folds) {
    folds += fmt::format(
        "{}{{\"F_r\": {}, \"r\": {}, \"u\": {}, \"v\": {}, \"F_u\": {}, \"s\": {}, \"located\": "
        "{}, \"before\": {}, \"after\": {}}}",
        folds.empty() ? "" : ", ", json_num(f.equilibrium.force(2)), json_num(f.equilibrium.nu(2)),
        json_num(f.equilibrium.nu(0)), json_num(f.equilibrium.nu(1)),
        json_num(f.equilibrium.force(0)), json_num(f.s), f.located, json_str(to_string(f.before)),
        json_str(to_string(f.after)));
  }
  return fmt::format(
      "{{\"mode\": {}, \"status\": {}, \"steps\": {}, \"rejected_steps\": {}, "
      "\"corrector_iterations\": {}, \"points\": {}, \"max_residual\": {}, \"folds\": [{}], "
      "\"loop_width\": {}, \"message\": {}, \"u\": {}, \"thrust\": {}}}\n",
      json_str(to_string(o.mode)), json_str(to_string(b.status)), b.steps, b.rejected_steps,
      b.corrector_iterations, b.points.size(), json_num(b.max_residual), folds,
      b.loop_width ? json_num(*b.loop_width) : "null", json_str(b.message),
      o.mode == analysis::BranchMode::kFixedSpeed ? json_num(o.u) : "null",
      o.mode == analysis::BranchMode::kFixedThrust ? json_num(o.thrust) : "null");
}

void run(const BranchArgs& a) {
  if (!a.u && !a.thrust) throw UsageError("branch: give --u U (fixed speed) or --thrust FU");
  analysis::BranchOptions o;
  if (a.u) {
    o.mode = analysis::BranchMode::kFixedSpeed;
    o.u = *a.u;
  } else {
    o.mode = analysis::BranchMode::kFixedThrust;
    o.thrust = *a.thrust;
  }
  o.fr_min = a.fr_min.value_or(-std::numeric_limits<double>::infinity());
  o.fr_max = a.fr_max.value_or(std::numeric_limits<double>::infinity());
  if (a.fr_min || a.fr_max) check_range(o.fr_min, o.fr_max, "--fr-min", "--fr-max");
  check_positive(a.r_max, "--r-max");
  o.r_max = a.r_max;
  check_output_path(a.output.out);
  const Vessel vessel(resolve_spec(a.vessel));
  const auto b = analysis::continue_branch(vessel, Current{}, o);
  if (!b.usable()) throw NumericalFailure("branch: " + b.brief_report());
  if (!a.output.out.empty()) {
    write_output(a.output, csv(b));
    const std::string s = a.output.json ? summary_json(b, o) : summary_text(b, "");
    fmt::print("{}", s);
  } else if (a.output.json) {
    fmt::print("{}", summary_json(b, o));
  } else {
    fmt::print("{}", csv(b));
    fmt::print(stderr, "{}", summary_text(b, "# "));
  }
}

}  // namespace

void register_branch(CLI::App& app) {
  auto args = std::make_shared<BranchArgs>();
  auto* verb = app.add_subcommand(
      "branch",
      "Steady-turn branch r(F_r) by pseudo-arclength continuation (no current). With --out the "
      "CSV goes to FILE and the summary (folds, loop width; --json for JSON) to stdout; without "
      "--out the CSV goes to stdout and the summary to stderr (or only the JSON summary with "
      "--json). CSV columns: s (scaled arclength), u [m/s], v [m/s], r [rad/s], F_u [N], F_r "
      "[N m], max_real [1/s], stability");
  add_vessel_options(*verb, args->vessel);
  add_output_options(*verb, args->output);
  auto* u = verb->add_option("--u", args->u, "Fixed surge speed u [m/s] (thrust adjusted)");
  auto* t = verb->add_option("--thrust", args->thrust, "Fixed thrust F_u [N] (speed free)");
  t->excludes(u);
  verb->add_option("--fr-min", args->fr_min, "Lower bound of F_r [N m] (default: unbounded)");
  verb->add_option("--fr-max", args->fr_max, "Upper bound of F_r [N m] (default: unbounded)");
  verb->add_option("--r-max", args->r_max, "Stop where |r| exceeds this [rad/s], default 0.1");
  verb->callback([args] { run(*args); });
}

}  // namespace shipstab::cli
