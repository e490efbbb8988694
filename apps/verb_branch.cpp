// `shipstab branch`: the steady-turn branch r(F_r) by pseudo-arclength continuation, at fixed
// surge speed (--u) or fixed thrust (--thrust); folds and the hysteresis loop width.
#include <fmt/format.h>

#include <memory>

#include "cli_common.h"
#include "shipstab/analysis/branch.h"

namespace shipstab::cli {
namespace {

struct BranchArgs {
  VesselOptions vessel{};
  OutputOptions output{};
  std::string u{}, thrust{}, fr_min{}, fr_max{}, r_max{"0.1"};
};

// Every flag, first error first (UsageError naming it), before any work.
analysis::BranchOptions validate(const BranchArgs& a) {
  if (a.u.empty() && a.thrust.empty())
    throw UsageError("branch: give --u U (fixed speed) or --thrust FU");
  analysis::BranchOptions o;
  if (!a.u.empty()) {
    o.mode = analysis::BranchMode::kFixedSpeed;
    o.u = parse_quantity(a.u, "--u", bounds::kSpeed);
  } else {
    o.mode = analysis::BranchMode::kFixedThrust;
    o.thrust = parse_quantity(a.thrust, "--thrust", bounds::kForce);
  }
  if (!a.fr_min.empty()) o.fr_min = parse_quantity(a.fr_min, "--fr-min", bounds::kMoment);
  if (!a.fr_max.empty()) o.fr_max = parse_quantity(a.fr_max, "--fr-max", bounds::kMoment);
  if (!a.fr_min.empty() || !a.fr_max.empty())
    if (!(o.fr_min < o.fr_max))
      throw UsageError(
          fmt::format("--fr-min {} must be less than --fr-max {}", num(o.fr_min), num(o.fr_max)));
  o.r_max = parse_quantity(a.r_max, "--r-max", bounds::kPositiveYawRate);
  if (std::string why; !o.is_valid(&why)) throw UsageError("branch: " + why);
  a.output.target().check(input_files(a.vessel));
  return o;
}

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

Json summary_json(const analysis::BranchResult& b, const analysis::BranchOptions& o) {
  Json folds = Json::array();
  for (const auto& f : b.folds)
    folds.push_back({{"F_r", f.equilibrium.force(2)},
                     {"r", f.equilibrium.nu(2)},
                     {"u", f.equilibrium.nu(0)},
                     {"v", f.equilibrium.nu(1)},
                     {"F_u", f.equilibrium.force(0)},
                     {"s", f.s},
                     {"located", f.located},
                     {"before", to_string(f.before)},
                     {"after", to_string(f.after)}});
  return Json{
      {"mode", to_string(o.mode)},
      {"status", to_string(b.status)},
      {"steps", b.steps},
      {"rejected_steps", b.rejected_steps},
      {"corrector_iterations", b.corrector_iterations},
      {"points", b.points.size()},
      {"max_residual", b.max_residual},
      {"folds", folds},
      {"loop_width", json_opt(b.loop_width)},
      {"message", b.message},
      {"u", o.mode == analysis::BranchMode::kFixedSpeed ? Json(o.u) : Json(nullptr)},
      {"thrust", o.mode == analysis::BranchMode::kFixedThrust ? Json(o.thrust) : Json(nullptr)}};
}

// A non-finite point or fold is a numerical failure, never printed.
void check_finite(const analysis::BranchResult& b, const Json& summary) {
  require_finite(summary, "branch");
  for (const auto& p : b.points)
    for (const double v : {p.s, p.equilibrium.nu(0), p.equilibrium.nu(1), p.equilibrium.nu(2),
                           p.equilibrium.force(0), p.equilibrium.force(2), p.equilibrium.max_real})
      require_finite(v, fmt::format("branch point at s = {}", num(p.s)));
}

void run(const BranchArgs& a) {
  const analysis::BranchOptions o = validate(a);
  const Vessel vessel(resolve_spec(a.vessel));
  const auto b = analysis::continue_branch(vessel, Current{}, o);
  if (!b.usable()) throw NumericalFailure("branch: " + b.brief_report());
  const Json summary = summary_json(b, o);
  check_finite(b, summary);
  if (!a.output.out.empty()) {
    write_output(a.output, csv(b));
    write_stdout(a.output.json ? json_text(summary) : summary_text(b, ""));
  } else if (a.output.json) {
    write_stdout(json_text(summary));
  } else {
    write_stdout(csv(b));
    write_stderr(summary_text(b, "# "));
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
