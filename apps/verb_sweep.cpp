// `shipstab sweep`: eigenvalues about straight motion over a u0 grid, optionally × one or two
// vessel parameters, streamed to CSV in grid order (threads, deterministic shards).
#include <fmt/format.h>

#include <cmath>
#include <limits>
#include <map>
#include <memory>

#include "cli_common.h"
#include "model_options.h"
#include "shipstab/analysis/sweep.h"

namespace shipstab::cli {

namespace {

struct SweepArgs {
  VesselOptions vessel{};
  OutputOptions output{};
  std::string u_min{}, u_max{}, n{};
  analysis::Subsystem subsystem{analysis::Subsystem::kSwayYaw};
  std::vector<std::string> params{}, from{}, to{}, n_param{};
  std::string threads{"0"};
  std::string shard{"1/1"};
  bool no_header{false};
  std::string chunk{"8192"};
};

// "K/N" with 1 <= K <= N (any N a long holds: the shard bounds are computed without overflow).
std::pair<long, long> parse_shard(const std::string& text) {
  const auto slash = text.find('/');
  const std::string_view t(text);
  if (slash == std::string::npos)
    throw UsageError(fmt::format("--shard '{}': expected K/N with 1 <= K <= N, e.g. 2/4", text));
  constexpr long kMax = std::numeric_limits<long>::max();
  const long n = parse_count(t.substr(slash + 1), "--shard N", 1, kMax);
  const long k = parse_count(t.substr(0, slash), "--shard K", 1, n);
  return {k, n};
}

// Every flag, first error first (UsageError naming it), before any work or output.
analysis::SweepOptions validate(const SweepArgs& a, const Model& model) {
  analysis::SweepOptions o;
  o.u_min = parse_quantity(a.u_min, "--u-min", bounds::kSpeed);
  o.u_max = parse_quantity(a.u_max, "--u-max", bounds::kSpeed);
  check_range(o.u_min, o.u_max, "--u-min", "--u-max");
  o.n_u = parse_count(a.n, "--n", 2, caps::kGridPoints);
  o.subsystem = a.subsystem;
  if (a.params.size() > 2) throw UsageError("--param: at most 2 parameters");
  if (a.from.size() != a.params.size() || a.to.size() != a.params.size() ||
      a.n_param.size() != a.params.size())
    throw UsageError(fmt::format(
        "--param: each --param needs its own --from, --to and --n-param (got {} --param, {} "
        "--from, {} --to, {} --n-param)",
        a.params.size(), a.from.size(), a.to.size(), a.n_param.size()));
  long total = o.n_u;  // <= caps::kSweepPoints, checked before each product
  for (std::size_t i = 0; i < a.params.size(); ++i) {
    analysis::ParameterAxis ax;
    try {
      ax.name = model.parameters().at(a.params[i], "--param").key;
    } catch (const InvalidInput& e) {
      throw UsageError(fmt::format("--param: {}", e.what()));
    }
    for (const auto& other : o.parameters)
      if (other.name == ax.name)
        throw UsageError(
            fmt::format("--param '{}': parameter {} given twice", a.params[i], ax.name));
    const Bounds b = vessel_key_bounds(ax.name).value_or(Bounds{-1e30, 1e30, ""});
    ax.from = parse_quantity(a.from[i], "--from", b);
    ax.to = parse_quantity(a.to[i], "--to", b);
    check_range(ax.from, ax.to, "--from", "--to");
    ax.n = parse_count(a.n_param[i], "--n-param", 2, caps::kGridPoints);
    if (ax.n > caps::kSweepPoints / total)
      throw UsageError(
          fmt::format("--n-param: the grid has more than {} points", caps::kSweepPoints));
    total *= ax.n;
    o.parameters.push_back(ax);
  }
  const auto [k, n_shards] = parse_shard(a.shard);
  o.shard_index = k - 1;
  o.shard_count = n_shards;
  o.threads = static_cast<unsigned>(parse_count(a.threads, "--threads", 0, 1024));
  o.chunk_points = parse_count(a.chunk, "--chunk", 1, 10'000'000);
  if (std::string why; !o.is_valid(&why)) throw UsageError("sweep: " + why);
  a.output.target().check(input_files(a.vessel));
  return o;
}

// A non-finite eigenvalue is a numerical failure (exit 1), not a row of the result.
void check_chunk(const analysis::SweepChunk& c, int n_eigen) {
  for (const auto& pt : c.points) {
    bool finite = std::isfinite(pt.max_real);
    for (int i = 0; i < n_eigen; ++i)
      finite = finite && std::isfinite(pt.eigenvalues[static_cast<std::size_t>(i)].real()) &&
               std::isfinite(pt.eigenvalues[static_cast<std::size_t>(i)].imag());
    if (!finite)
      throw NumericalFailure(fmt::format("sweep: non-finite eigenvalue at u0 = {} (grid index {})",
                                         num(pt.u0), pt.index));
  }
}

void run(const SweepArgs& a) {
  const std::unique_ptr<Model> model = resolve_model(a.vessel);  // any form; validated
  const analysis::SweepOptions o = validate(a, *model);
  std::vector<std::string> keys;
  for (const auto& ax : o.parameters) keys.push_back(ax.name);
  OutputStream out(a.output.target());
  out.open();
  if (!a.no_header) out.write(analysis::sweep_csv_header(keys, o.subsystem));
  const std::size_t np = keys.size();
  const auto sub = o.subsystem;
  const int n_eigen = analysis::eigenvalue_count(sub);
  const auto summary = analysis::run_sweep(
      *model, o,
      [&](const analysis::SweepChunk& c) {
        check_chunk(c, n_eigen);
        out.write(c.text);
      },
      [np, sub](analysis::SweepChunk& c) { analysis::append_sweep_csv(c, np, sub, c.text); });
  // A failed straight trim is a numerical failure: exit 1 and no output file (--out).
  if (summary.failed_points > 0) throw NumericalFailure("sweep: " + summary.message);
  out.commit();
  if (!a.output.out.empty()) write_stderr("shipstab sweep: " + summary.message + "\n");
}

}  // namespace

void register_sweep(CLI::App& app) {
  auto args = std::make_shared<SweepArgs>();
  auto* verb = app.add_subcommand(
      "sweep",
      "Eigenvalues about straight motion (u0, 0, 0), no current, over a u0 grid, optionally x "
      "one or two vessel parameters (a stability map). CSV columns: u0,<param keys>,max_real,"
      "stability,lambda1_re,lambda1_im,... (eigenvalues by descending real part, 1/s). Rows in "
      "grid order: parameters outer, u0 inner. Note: the parameter grid uses --n-param (--n is "
      "the speed grid).");
  add_vessel_options(*verb, args->vessel);
  add_output_options(*verb, args->output, false);
  verb->add_option("--u-min", args->u_min, "First surge speed u0 [m/s]")->required();
  verb->add_option("--u-max", args->u_max, "Last surge speed u0 [m/s], > --u-min")->required();
  verb->add_option("--n", args->n, "Number of speeds, >= 2")->required();
  const std::map<std::string, analysis::Subsystem> subsystems{
      {"sway-yaw", analysis::Subsystem::kSwayYaw},
      {"velocity", analysis::Subsystem::kVelocity},
      {"full", analysis::Subsystem::kFull}};
  verb->add_option("--subsystem", args->subsystem,
                   "sway-yaw (2x2, eq. 21; default), velocity (3x3) or full (6x6, the pose's "
                   "structural zeros listed, excluded from max_real)")
      ->transform(CLI::CheckedTransformer(subsystems, CLI::ignore_case));
  verb->add_option("--param", args->params,
                   "Model parameter to sweep (repeat for a second one): any key of the "
                   "vessel file's parameter table or an alias (a11, a22, a33, L, xg, ...)");
  verb->add_option("--from", args->from, "First value of each --param");
  verb->add_option("--to", args->to, "Last value of each --param, > --from");
  verb->add_option("--n-param", args->n_param, "Number of values of each --param, >= 2");
  verb->add_option("--threads", args->threads,
                   "Worker threads (default 0 = all cores); output is identical for any count");
  verb->add_option("--shard", args->shard,
                   "K/N: compute only the K-th of N contiguous blocks of the grid (1-based); "
                   "the shards' bodies concatenated (with --no-header after the first) equal "
                   "the single run");
  verb->add_flag("--no-header", args->no_header, "Omit the CSV header row");
  verb->add_option("--chunk", args->chunk, "Points per streamed chunk (default 8192)");
  verb->callback([args] { run(*args); });
}

}  // namespace shipstab::cli
