// `shipstab branch`: the steady-turn branch r(F_r) by pseudo-arclength continuation, at fixed
// surge speed (--u) or fixed thrust (--thrust); folds and the hysteresis loop width.
// `--input NAME` continues the equilibria (u, v, r) in any named input instead (e.g. delta: the
// spiral curve r(δ)), the other inputs held (`--input NAME=VALUE`, and with --u the straight
// trim at u); `--from/--to` bound that input (its SI unit, radians for delta).
#include <fmt/format.h>

#include <limits>
#include <memory>
#include <numbers>
#include <optional>

#include "cli_common.h"
#include "model_options.h"
#include "shipstab/analysis/branch.h"
#include "shipstab/analysis/trim.h"

namespace shipstab::cli {
namespace {

struct BranchArgs {
  VesselOptions vessel{};
  OutputOptions output{};
  std::optional<double> u{}, thrust{}, fr_min{}, fr_max{}, from{}, to{};
  double r_max{0.1};
  std::vector<std::string> inputs{};  // one NAME (continued) and NAME=VALUE (held)
};

// The general branch adds a last column named after the continued input.
std::string csv(const analysis::BranchResult& b) {
  std::string out = "s,u,v,r,F_u,F_r,max_real,stability";
  out += b.general ? "," + b.input + "\n" : "\n";
  for (const auto& p : b.points) {
    const auto& e = p.equilibrium;
    out +=
        fmt::format("{},{},{},{},{},{},{},{}", num(p.s), num(e.nu(0)), num(e.nu(1)), num(e.nu(2)),
                    num(e.force(0)), num(e.force(2)), num(e.max_real), to_string(e.stability));
    out += b.general ? "," + num(p.value) + "\n" : "\n";
  }
  return out;
}

constexpr double kDeg = 180.0 / std::numbers::pi;

std::string summary_text(const analysis::BranchResult& b, std::string_view prefix) {
  std::string out = fmt::format("{}{}\n", prefix, b.brief_report());
  for (std::size_t i = 0; i < b.folds.size(); ++i) {
    const auto& f = b.folds[i];
    out += fmt::format(
        "{}fold {}: {} = {}, r = {} rad/s, u = {} m/s, v = {} m/s, s = {}, "
        "located = {}, stability {} -> {}\n",
        prefix, i + 1, b.input, b.general ? num(f.value) : num(f.value) + " N m",
        num(f.equilibrium.nu(2)), num(f.equilibrium.nu(0)), num(f.equilibrium.nu(1)), num(f.s),
        f.located, to_string(f.before), to_string(f.after));
  }
  std::string width = "none";
  if (b.loop_width) {
    width = num(*b.loop_width) + (b.general ? "" : " N m");
    if (b.input == "delta") width += fmt::format(" ({} deg)", num(*b.loop_width * kDeg));
  }
  out += fmt::format("{}loop_width = {}\n", prefix, width);
  return out;
}

std::string summary_json(const analysis::BranchResult& b, const analysis::BranchOptions& o) {
  std::string folds;
  for (const auto& f : b.folds) {
    folds += fmt::format(
        "{}{{\"F_r\": {}, \"r\": {}, \"u\": {}, \"v\": {}, \"F_u\": {}, \"s\": {}, \"located\": "
        "{}, \"before\": {}, \"after\": {}{}}}",
        folds.empty() ? "" : ", ", json_num(f.equilibrium.force(2)), json_num(f.equilibrium.nu(2)),
        json_num(f.equilibrium.nu(0)), json_num(f.equilibrium.nu(1)),
        json_num(f.equilibrium.force(0)), json_num(f.s), f.located, json_str(to_string(f.before)),
        json_str(to_string(f.after)),
        b.general ? fmt::format(", {}: {}", json_str(b.input), json_num(f.value)) : "");
  }
  std::string general;
  if (b.general) {
    general = fmt::format(", \"input\": {}", json_str(b.input));
    if (b.input == "delta")
      general += fmt::format(", \"loop_width_deg\": {}",
                             b.loop_width ? json_num(*b.loop_width * kDeg) : "null");
  }
  return fmt::format(
      "{{\"mode\": {}, \"status\": {}, \"steps\": {}, \"rejected_steps\": {}, "
      "\"corrector_iterations\": {}, \"points\": {}, \"max_residual\": {}, \"folds\": [{}], "
      "\"loop_width\": {}, \"message\": {}, \"u\": {}, \"thrust\": {}{}}}\n",
      json_str(to_string(o.mode)), json_str(to_string(b.status)), b.steps, b.rejected_steps,
      b.corrector_iterations, b.points.size(), json_num(b.max_residual), folds,
      b.loop_width ? json_num(*b.loop_width) : "null", json_str(b.message),
      o.mode == analysis::BranchMode::kFixedSpeed ? json_num(o.u) : "null",
      o.mode == analysis::BranchMode::kFixedThrust ? json_num(o.thrust) : "null", general);
}

// Splits --input into the continued name (at most one) and the held NAME=VALUE assignments.
std::string continued_input(const std::vector<std::string>& inputs,
                            std::vector<std::string>& held) {
  std::string name;
  for (const auto& text : inputs) {
    if (text.find('=') != std::string::npos) {
      held.push_back(text);
    } else if (!name.empty() || text.empty()) {
      throw UsageError(fmt::format(
          "--input {}: give one input to continue (NAME) and held inputs as NAME=VALUE", text));
    } else {
      name = text;
    }
  }
  return name.empty() ? "F_r" : name;
}

// The held inputs of a general branch: the straight trim at --u (or F_u = --thrust, or the
// model's defaults), then the --input NAME=VALUE assignments.
InputVec held_inputs(const Model& model, const BranchArgs& a,
                     const std::vector<std::string>& assignments) {
  InputVec held = model.default_input();
  if (a.u) {
    const auto t = analysis::trim_straight(model, *a.u);
    if (!t.usable()) throw NumericalFailure("branch --u: straight trim: " + t.brief_report());
    held = t.input;
  } else if (a.thrust) {
    held(model.input_index("F_u", "branch --thrust")) = *a.thrust;
  }
  apply_inputs(model, assignments, "--input", held);
  return held;
}

void run(const BranchArgs& a) {
  std::vector<std::string> assignments;
  const std::string input = continued_input(a.inputs, assignments);
  const std::unique_ptr<Model> model = resolve_model(a.vessel);
  const bool vessel_fr = dynamic_cast<const Vessel*>(model.get()) && input == "F_r";
  if (vessel_fr && !assignments.empty())
    throw UsageError("--input NAME=VALUE: the branch in F_r of this vessel holds u or F_u only");
  if (vessel_fr && !a.u && !a.thrust)
    throw UsageError("branch: give --u U (fixed speed) or --thrust FU");
  analysis::BranchOptions o;
  o.input = input;
  (void)model->input_index(input, "--input");  // names the flag for an unknown input
  if (a.from || a.to) {
    o.from = a.from.value_or(-std::numeric_limits<double>::infinity());
    o.to = a.to.value_or(std::numeric_limits<double>::infinity());
    check_range(o.from, o.to, "--from", "--to");
  }
  if (a.u) {
    o.mode = analysis::BranchMode::kFixedSpeed;
    o.u = *a.u;
  } else if (a.thrust) {
    o.mode = analysis::BranchMode::kFixedThrust;
    o.thrust = *a.thrust;
  }
  o.fr_min = a.fr_min.value_or(-std::numeric_limits<double>::infinity());
  o.fr_max = a.fr_max.value_or(std::numeric_limits<double>::infinity());
  if (a.fr_min || a.fr_max) check_range(o.fr_min, o.fr_max, "--fr-min", "--fr-max");
  check_positive(a.r_max, "--r-max");
  o.r_max = a.r_max;
  check_output_path(a.output.out);
  if (!vessel_fr) o.held = held_inputs(*model, a, assignments);
  const auto b = analysis::continue_branch(*model, Current{}, o);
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
  add_input_option(*verb, args->inputs,
                   "NAME: continue in this input instead of F_r (e.g. delta: the spiral curve; "
                   "the CSV gains a column NAME); NAME=VALUE: hold an input at VALUE; repeatable");
  verb->add_option("--from", args->from, "Lower bound of the continued input (its SI unit)");
  verb->add_option("--to", args->to, "Upper bound of the continued input (its SI unit)");
  verb->callback([args] { run(*args); });
}

}  // namespace shipstab::cli
