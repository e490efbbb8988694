// Bad command lines for every verb of the CLI (the binary SHIPSTAB_CLI): each case must exit with
// the documented status (2 usage error, 1 invalid input), print exactly ONE line on stderr that
// names the flag or file at fault, not crash (exit status < 128, no signal), create no output
// file, and leave an existing output file byte-for-byte untouched. Verbs whose `--help` still
// says "(not yet available)" are skipped (their cases are kept for when they land).
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace {

namespace fs = std::filesystem;

struct BadCase {
  const char* name;    // gtest name
  const char* verb;    // sub-command ("" for none)
  const char* args;    // the rest of the command line (shell-quoted)
  int exit_code;       // 2 usage, 1 invalid input
  const char* needle;  // must appear in the one stderr line (flag, file:line:key)
  bool add_out{true};  // also run with --out FRESH and --out EXISTING
};

// clang-format off
const BadCase kCases[] = {
  // no verb / unknown verb / unknown flag
  {"NoVerb", "", "", 2, "subcommand", false},
  {"UnknownVerb", "frobnicate", "", 2, "frobnicate", false},
  {"UnknownFlag", "simulate", "--bogus 1", 2, "--bogus"},
  // simulate: vectors, numbers, steps, durations, vessel overrides and files
  {"SimulateVelocityLength", "simulate", "--initial-velocity 1,2", 2, "--initial-velocity"},
  {"SimulatePoseLength", "simulate", "--initial-pose 1,2,3,4", 2, "--initial-pose"},
  {"SimulateForceNan", "simulate", "--force nan,0,0", 2, "--force"},
  {"SimulateForceWord", "simulate", "--force 1,x,0", 2, "--force"},
  {"SimulateCurrentLength", "simulate", "--current 1", 2, "--current"},
  {"SimulateCurrentNegative", "simulate", "--current -1,0", 2, "--current"},
  {"SimulateDurationWord", "simulate", "--duration abc", 2, "--duration"},
  {"SimulateDurationNegative", "simulate", "--duration -1", 2, "--duration"},
  {"SimulateDtZero", "simulate", "--dt 0", 2, "--dt"},
  {"SimulateOutputIntervalZero", "simulate", "--output-interval 0", 2, "--output-interval"},
  {"SimulateIntegratorUnknown", "simulate", "--integrator euler", 2, "--integrator"},
  {"SimulateSetUnknownKey", "simulate", "--set nope=1", 1, "nope"},
  {"SimulateSetNoValue", "simulate", "--set length", 1, "--set"},
  {"SimulateSetNotNumber", "simulate", "--set length=abc", 1, "length"},
  {"SimulateSetNan", "simulate", "--set length=nan", 1, "length"},
  {"SimulateSetNegativeLength", "simulate", "--set length=-5", 1, "length"},
  {"SimulateVesselMissing", "simulate", "--vessel /nonexistent/ship.toml", 1, "/nonexistent/ship.toml"},
  {"SimulateVesselBad", "simulate", "--vessel " SHIPSTAB_SOURCE_DIR "/tests/data/bad/length_nan.toml", 1, "length_nan.toml:2:"},
  {"SimulateScenarioBad", "simulate", "--scenario " SHIPSTAB_SOURCE_DIR "/tests/data/bad/scenario_dt_zero.toml", 1, "scenario_dt_zero.toml:3:"},
  {"SimulateOutMissingFolder", "simulate", "--duration 1 --out /nonexistent/x.csv", 2, "--out", false},
  {"SimulateOutProc", "simulate", "--duration 1 --out /proc/x.csv", 2, "--out", false},
  {"SimulateOutDirectory", "simulate", "--duration 1 --out /tmp", 2, "--out", false},
  // linearize
  {"LinearizeSpeedVector", "linearize", "--u 1,2", 2, "--u"},
  {"LinearizeForceLength", "linearize", "--u 3 --force 1,2", 2, "--force"},
  {"LinearizeSetUnknown", "linearize", "--u 3 --set nope=1", 1, "nope"},
  {"LinearizeOutMissingFolder", "linearize", "--u 3 --out /nonexistent/x.csv", 2, "--out", false},
  // sweep
  {"SweepReversedRange", "sweep", "--u-min 5 --u-max 1 --n 10", 2, "--u-min"},
  {"SweepTooFewPoints", "sweep", "--u-min 1 --u-max 5 --n 1", 2, "--n"},
  {"SweepBadShard", "sweep", "--u-min 1 --u-max 5 --n 10 --shard 3/2", 2, "--shard"},
  {"SweepUnknownParam", "sweep", "--u-min 1 --u-max 5 --n 10 --param nope --from 0 --to 1 --n-param 3", 2, "nope"},
  {"SweepWordNumber", "sweep", "--u-min 1 --u-max abc --n 10", 2, "--u-max"},
  {"SweepOutProc", "sweep", "--u-min 1 --u-max 5 --n 10 --out /proc/x.csv", 2, "--out", false},
  // critical-speed
  {"CriticalSpeedReversedRange", "critical-speed", "--u-min 5 --u-max 1", 2, "--u-min"},
  {"CriticalSpeedSetNan", "critical-speed", "--set added_mass.a22_ratio=nan", 1, "a22_ratio"},
  {"CriticalSpeedOutMissingFolder", "critical-speed", "--out /nonexistent/x.csv", 2, "--out", false},
  // turn
  {"TurnWordNumber", "turn", "--u abc", 2, "--u"},
  {"TurnSetUnknown", "turn", "--u 5 --r 0.01 --set nope=1", 1, "nope"},
  {"TurnBothForms", "turn", "--u 5 --r 0.01 --force 1,0,0", 2, "--force"},
  {"TurnOutProc", "turn", "--u 5 --r 0.01 --out /proc/x.csv", 2, "--out", false},
  // branch
  {"BranchSetUnknown", "branch", "--u 6 --set nope=1", 1, "nope"},
  {"BranchOutMissingFolder", "branch", "--u 6 --out /nonexistent/x.csv", 2, "--out", false},
  // pivot
  {"PivotSetUnknown", "pivot", "--u 6 --set nope=1", 1, "nope"},
  {"PivotOutProc", "pivot", "--u 6 --out /proc/x.csv", 2, "--out", false},
  // tune
  {"TuneSetUnknown", "tune", "--target-critical-speed 3 --free a22 --set nope=1", 1, "nope"},
  {"TuneUnknownFree", "tune", "--target-critical-speed 3 --free a99", 2, "a99"},
  {"TuneOutMissingFolder", "tune", "--target-critical-speed 3 --free a22 --out /nonexistent/x.toml", 2, "--out", false},
  // report
  {"ReportSetUnknown", "report", "--no-plots --out-dir /tmp/shipstab_bad_cli_report --set nope=1", 1, "nope", false},
  {"ReportOutDirUnwritable", "report", "--no-plots --out-dir /proc/shipstab", 1, "--out-dir", false},
};
// clang-format on

struct Run {
  int status{-1};
  bool signalled{false};
  std::string err;
};

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

Run run_cli(const std::string& args, const fs::path& dir) {
  const fs::path err = dir / "stderr.txt";
  const std::string cmd = std::string(SHIPSTAB_CLI) + " " + args + " >" +
                          (dir / "stdout.txt").string() + " 2>" + err.string();
  const int raw = std::system(cmd.c_str());
  Run r;
  if (raw != -1 && WIFEXITED(raw)) r.status = WEXITSTATUS(raw);
  r.signalled = raw == -1 || WIFSIGNALED(raw);
  r.err = slurp(err);
  return r;
}

bool verb_is_placeholder(const std::string& verb) {
  if (verb.empty() || verb == "frobnicate") return false;
  const fs::path dir = fs::temp_directory_path() / "shipstab_bad_cli_help";
  fs::create_directories(dir);
  run_cli(verb + " --help", dir);
  return slurp(dir / "stdout.txt").find("(not yet available)") != std::string::npos;
}

class BadCli : public ::testing::TestWithParam<BadCase> {};

void check(const BadCase& c, const Run& r, const std::string& what) {
  EXPECT_FALSE(r.signalled) << what;
  EXPECT_LT(r.status, 128) << what << " (crash?)";
  EXPECT_EQ(r.status, c.exit_code) << what << "\nstderr: " << r.err;
  // Exactly one line: one trailing newline and no other.
  ASSERT_FALSE(r.err.empty()) << what;
  EXPECT_EQ(r.err.back(), '\n') << what << "\nstderr: " << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << what << "\nstderr: " << r.err;
  EXPECT_NE(r.err.find(c.needle), std::string::npos)
      << what << ": stderr does not name '" << c.needle << "': " << r.err;
}

TEST_P(BadCli, FailsCleanly) {
  const BadCase& c = GetParam();
  if (verb_is_placeholder(c.verb)) GTEST_SKIP() << "verb '" << c.verb << "' not yet available";
  const fs::path dir = fs::temp_directory_path() / (std::string("shipstab_bad_cli_") + c.name);
  fs::remove_all(dir);
  fs::create_directories(dir);
  const std::string base = std::string(c.verb) + " " + c.args;
  if (!c.add_out) {
    check(c, run_cli(base, dir), base);
    return;
  }
  const fs::path fresh = dir / "fresh.csv";
  check(c, run_cli(base + " --out " + fresh.string(), dir), base + " --out FRESH");
  EXPECT_FALSE(fs::exists(fresh)) << base << ": output file created on failure";
  const fs::path existing = dir / "existing.csv";
  const std::string precious = "precious,content\n1,2\n";
  std::ofstream(existing, std::ios::binary) << precious;
  check(c, run_cli(base + " --out " + existing.string(), dir), base + " --out EXISTING");
  EXPECT_EQ(slurp(existing), precious) << base << ": existing output file modified on failure";
  // No temporary files of the atomic writer left behind.
  int files = 0;
  for (const auto& e : fs::directory_iterator(dir))
    if (e.path().filename() != "stdout.txt" && e.path().filename() != "stderr.txt") ++files;
  EXPECT_EQ(files, 1) << base << ": stray files in the output folder";
  fs::remove_all(dir);
}

INSTANTIATE_TEST_SUITE_P(Table, BadCli, ::testing::ValuesIn(kCases),
                         [](const auto& param_info) { return std::string(param_info.param.name); });

}  // namespace
