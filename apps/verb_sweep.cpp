// `shipstab sweep`: eigenvalues about straight motion over a u0 grid, optionally × one or two
// vessel parameters, streamed to CSV in grid order (threads, deterministic shards).
#include <fmt/format.h>
#include <unistd.h>

#include <charconv>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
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
  std::string u_min{}, u_max{};
  long n{0};
  analysis::Subsystem subsystem{analysis::Subsystem::kSwayYaw};
  std::vector<std::string> params{}, from{}, to{};
  std::vector<long> n_param{};
  unsigned threads{0};
  std::string shard{"1/1"};
  bool no_header{false};
  long chunk{8192};
};

// "K/N" with 1 <= K <= N.
std::pair<long, long> parse_shard(const std::string& text) {
  const auto slash = text.find('/');
  long k = 0, n = 0;
  auto parse = [](std::string_view s, long& v) {
    const auto [p, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
    return ec == std::errc() && p == s.data() + s.size() && !s.empty();
  };
  if (slash == std::string::npos || !parse(std::string_view(text).substr(0, slash), k) ||
      !parse(std::string_view(text).substr(slash + 1), n) || n < 1 || k < 1 || k > n)
    throw UsageError(fmt::format("--shard '{}': expected K/N with 1 <= K <= N, e.g. 2/4", text));
  return {k, n};
}

// Streams to a temporary file next to --out, renamed into place on success (atomic).
class StreamOut {
 public:
  explicit StreamOut(const std::string& path) : path_(path) {
    if (path_.empty()) return;
    tmp_ = fmt::format("{}.tmp.{}", path_, ::getpid());
    file_.open(tmp_, std::ios::binary | std::ios::trunc);
    if (!file_) throw InvalidInput(fmt::format("cannot write --out '{}'", path_));
  }
  ~StreamOut() {
    if (!tmp_.empty() && !done_) {
      file_.close();
      std::remove(tmp_.c_str());
    }
  }
  StreamOut(const StreamOut&) = delete;
  StreamOut& operator=(const StreamOut&) = delete;
  void write(std::string_view s) {
    if (path_.empty())
      std::cout.write(s.data(), static_cast<std::streamsize>(s.size()));
    else
      file_.write(s.data(), static_cast<std::streamsize>(s.size()));
  }
  void commit() {
    if (path_.empty()) {
      std::cout.flush();
      if (!std::cout) throw InvalidInput("cannot write the sweep to stdout");
      return;
    }
    file_.close();
    if (!file_) throw InvalidInput(fmt::format("cannot write --out '{}'", path_));
    std::error_code ec;
    std::filesystem::rename(tmp_, path_, ec);
    if (ec) throw InvalidInput(fmt::format("cannot write --out '{}': {}", path_, ec.message()));
    done_ = true;
  }

 private:
  std::string path_, tmp_;
  std::ofstream file_;
  bool done_{false};
};

void run(const SweepArgs& a) {
  analysis::SweepOptions o;
  o.u_min = parse_number(a.u_min, "--u-min");
  o.u_max = parse_number(a.u_max, "--u-max");
  check_range(o.u_min, o.u_max, "--u-min", "--u-max");
  check_count(a.n, "--n");
  o.n_u = a.n;
  o.subsystem = a.subsystem;
  if (a.params.size() > 2) throw UsageError("--param: at most 2 parameters");
  if (a.from.size() != a.params.size() || a.to.size() != a.params.size() ||
      a.n_param.size() != a.params.size())
    throw UsageError(fmt::format(
        "--param: each --param needs its own --from, --to and --n-param (got {} --param, {} "
        "--from, {} --to, {} --n-param)",
        a.params.size(), a.from.size(), a.to.size(), a.n_param.size()));
  const std::unique_ptr<Model> model = resolve_model(a.vessel);  // any form; validated
  for (std::size_t i = 0; i < a.params.size(); ++i) {
    analysis::ParameterAxis ax;
    try {
      ax.name = model->parameters().at(a.params[i]).key;
    } catch (const InvalidInput& e) {
      throw UsageError(fmt::format("--param: {}", e.what()));
    }
    ax.from = parse_number(a.from[i], "--from");
    ax.to = parse_number(a.to[i], "--to");
    check_range(ax.from, ax.to, "--from", "--to");
    check_count(a.n_param[i], "--n-param");
    ax.n = a.n_param[i];
    o.parameters.push_back(ax);
  }
  const auto [k, n_shards] = parse_shard(a.shard);
  o.shard_index = k - 1;
  o.shard_count = n_shards;
  if (a.threads > 1024)
    throw UsageError(fmt::format("--threads must be <= 1024, got {}", a.threads));
  o.threads = a.threads;
  check_count(a.chunk, "--chunk", 1, 10'000'000);
  o.chunk_points = a.chunk;
  check_output_path(a.output.out);

  std::vector<std::string> keys;
  for (const auto& ax : o.parameters) keys.push_back(ax.name);
  StreamOut out(a.output.out);
  if (!a.no_header) out.write(analysis::sweep_csv_header(keys, o.subsystem));
  const std::size_t np = keys.size();
  const auto sub = o.subsystem;
  const auto summary = analysis::run_sweep(
      *model, o, [&](const analysis::SweepChunk& c) { out.write(c.text); },
      [np, sub](analysis::SweepChunk& c) { analysis::append_sweep_csv(c, np, sub, c.text); });
  // A failed straight trim is a numerical failure: exit 1 and no output file (--out).
  if (summary.failed_points > 0) throw NumericalFailure("sweep: " + summary.message);
  out.commit();
  if (!a.output.out.empty()) std::cerr << "shipstab sweep: " << summary.message << '\n';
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
