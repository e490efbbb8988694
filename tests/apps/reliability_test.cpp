// Reliability corpus (issue 15): bad inputs and faults against the CLI. Every case asserts the
// exit code, exactly one stderr line naming the flag or file, and that no file outside the target
// changed (a snapshot of the test folder: type, mode, size, content and link target of every
// entry). Device targets are PRIVATE nodes made with mknod in the test folder, never the
// machine's /dev/null or /dev/full (tests run as root: a broken writer would replace them).
#include <fcntl.h>
#include <fmt/format.h>
#include <signal.h>
#include <spawn.h>
#include <sys/stat.h>
#include <sys/sysmacros.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <map>
#include <nlohmann/json.hpp>
#include <thread>

#include "apps/cli_runner.h"
#include "shipstab/vessel_io.h"

extern char** environ;

namespace {

namespace fs = std::filesystem;
using shipstab::test::CliRun;
using shipstab::test::slurp;

// One folder entry as the snapshot sees it.
struct Entry {
  std::string type;  // "file", "link", "dir", "chr", "fifo", "other"
  unsigned mode{0};
  unsigned long rdev{0};
  std::string content;  // file content or link target
  bool operator==(const Entry&) const = default;
};
using Snapshot = std::map<std::string, Entry>;

Snapshot snapshot(const fs::path& dir) {
  Snapshot s;
  for (const auto& e : fs::recursive_directory_iterator(dir)) {
    const std::string name = e.path().lexically_relative(dir).string();  // links not followed
    if (name == "stdout.txt" || name == "stderr.txt") continue;
    struct stat st {};
    ::lstat(e.path().c_str(), &st);
    Entry en;
    en.mode = st.st_mode & 07777;
    if (S_ISLNK(st.st_mode)) {
      en.type = "link";
      en.content = fs::read_symlink(e.path()).string();
    } else if (S_ISREG(st.st_mode)) {
      en.type = "file";
      en.content = slurp(e.path());
    } else if (S_ISDIR(st.st_mode)) {
      en.type = "dir";
    } else if (S_ISCHR(st.st_mode)) {
      en.type = "chr";
      en.rdev = st.st_rdev;
    } else if (S_ISFIFO(st.st_mode)) {
      en.type = "fifo";
    } else {
      en.type = "other";
    }
    s[name] = en;
  }
  return s;
}

std::string diff(const Snapshot& before, const Snapshot& after) {
  std::string out;
  for (const auto& [k, v] : before) {
    const auto it = after.find(k);
    if (it == after.end())
      out += "removed " + k + "\n";
    else if (!(it->second == v))
      out += "changed " + k + "\n";
  }
  for (const auto& [k, v] : after)
    if (!before.count(k)) out += "created " + k + "\n";
  return out;
}

const std::string kVesselToml = slurp(SHIPSTAB_SOURCE_DIR "/data/vessels/idealized_ship.toml");

class Reliability : public shipstab::test::CliTest {
 protected:
  void SetUp() override {
    CliTest::SetUp();
    write("v.toml", kVesselToml);
    write("s.toml", "vessel = \"v.toml\"\nduration = 5.0\n");
    write("precious.csv", "precious,content\n1,2\n");
    std::string absurd = kVesselToml;
    const auto at = absurd.find("density");
    if (at != std::string::npos) absurd.insert(at, "# ");
    absurd.insert(0, "density = 1e-300\n");
    write("absurd.toml", absurd);
    fs::create_directory(dir_ / "sub");
    fs::create_symlink("v.toml", dir_ / "link_v.toml");
  }
  void write(const std::string& name, const std::string& text) const {
    std::ofstream(dir_ / name, std::ios::binary) << text;
  }
  fs::path p(const std::string& name) const { return dir_ / name; }
  // A shell command line run in dir_ (the caller does its own redirection).
  int shell(const std::string& cmd) const {
    const std::string full = "cd '" + dir_.string() + "' && " + cmd;
    const int status = std::system(full.c_str());
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  }
  static void expect_one_line(const std::string& err, const std::string& needle) {
    ASSERT_FALSE(err.empty());
    EXPECT_EQ(lines(err), 1) << err;
    EXPECT_EQ(err.back(), '\n') << err;
    EXPECT_NE(err.find(needle), std::string::npos)
        << "stderr does not name '" << needle << "': " << err;
  }
  static std::string cli() { return "'" SHIPSTAB_CLI "'"; }
};

// ---- A table of bad command lines --------------------------------------------------------

struct BadCase {
  const char* name;
  const char* args;  // run in the test folder (v.toml, s.toml, absurd.toml, link_v.toml exist)
  int code;
  const char* needle;
};

// clang-format off
const BadCase kBad[] = {
  // one number syntax: hex, underflow, nan/inf, absurd sizes are usage errors (2) on every verb
  {"LinearizeHex", "linearize --u 0x10", 2, "--u"},
  {"LinearizeUnderflow", "linearize --u 1e-400", 2, "--u"},
  {"LinearizeNan", "linearize --u nan", 2, "--u"},
  {"LinearizeInf", "linearize --u inf", 2, "--u"},
  {"LinearizeHugeSpeed", "linearize --u 1e200", 2, "--u"},
  {"LinearizeHugeYawRate", "linearize --u 3 --r 1e50", 2, "--r"},
  {"LinearizeToleranceHex", "linearize --u 3 --tolerance 0x1", 2, "--tolerance"},
  {"TurnNan", "turn --u nan --r 0.01", 2, "--u"},
  {"TurnHex", "turn --u 0x10 --r 0.01", 2, "--u"},
  {"TurnUnderflow", "turn --u 5 --r 1e-400", 2, "--r"},
  {"TurnForceHuge", "turn --force 1e300,0,0", 2, "--force"},
  {"BranchNan", "branch --u nan", 2, "--u"},
  {"BranchHexRmax", "branch --u 6 --r-max 0x1", 2, "--r-max"},
  {"BranchThrustHuge", "branch --thrust 1e300", 2, "--thrust"},
  {"BranchFrReversed", "branch --u 6 --fr-min 5 --fr-max 1", 2, "--fr-min"},
  {"PivotNan", "pivot --u nan", 2, "--u"},
  {"PivotCountHex", "pivot --u 6 --n 0x10", 2, "--n"},
  {"PivotCountFraction", "pivot --u 6 --n 1.5", 2, "--n"},
  {"SweepCountHex", "sweep --u-min 1 --u-max 5 --n 0x10", 2, "--n"},
  {"SweepCountHuge", "sweep --u-min 1 --u-max 5 --n 1e20", 2, "--n"},
  {"SweepThreadsHex", "sweep --u-min 1 --u-max 5 --n 10 --threads 0x2", 2, "--threads"},
  {"SweepChunkNegative", "sweep --u-min 1 --u-max 5 --n 10 --chunk -1", 2, "--chunk"},
  {"SweepShardZeroN", "sweep --u-min 1 --u-max 5 --n 10 --shard 1/0", 2, "--shard"},
  {"SweepShardZeroK", "sweep --u-min 1 --u-max 5 --n 10 --shard 0/3", 2, "--shard"},
  {"SweepShardHex", "sweep --u-min 1 --u-max 5 --n 10 --shard 1/0x4", 2, "--shard"},
  {"CriticalSpeedBracketHex", "critical-speed --n-bracket 0x10", 2, "--n-bracket"},
  {"CriticalSpeedUnderflow", "critical-speed --u-max 1e-400", 2, "--u-max"},
  {"SimulateDurationHex", "simulate --duration 0x10", 2, "--duration"},
  {"SimulateDurationUnderflow", "simulate --duration 1e-400", 2, "--duration"},
  {"SimulateMaxStepsHuge", "simulate --max-steps 1e300", 2, "--max-steps"},
  {"SimulateMaxStepsHex", "simulate --max-steps 0x10", 2, "--max-steps"},
  {"SimulateDtNan", "simulate --dt nan", 2, "--dt"},
  {"SimulateVelocityHuge", "simulate --initial-velocity 1e200,0,0", 2, "--initial-velocity"},
  {"SimulateForceHex", "simulate --force 0x1,0,0", 2, "--force"},
  {"TuneMaxevalHex", "tune --target-critical-speed 3 --free a22 --maxeval 0x10 --out t.toml", 2, "--maxeval"},
  {"TuneTargetNan", "tune --target-critical-speed nan --free a22 --out t.toml", 2, "--target-critical-speed"},
  {"TuneWeightHex", "tune --target-critical-speed 3 --free a22 --weight critical_speed=0x1 --out t.toml", 2, "--weight"},
  // an empty file name never silently means the default
  {"EmptyVessel", "simulate --vessel ''", 2, "--vessel"},
  {"EmptyScenario", "simulate --scenario ''", 2, "--scenario"},
  {"EmptyOut", "critical-speed --out ''", 2, "--out"},
  {"EmptyHistory", "tune --target-critical-speed 3 --free a22 --out t.toml --history ''", 2, "--history"},
  // absurd vessel values: invalid input (1), naming the --set assignment or the file and key
  {"SetDensityTiny", "critical-speed --set density=1e-300", 1, "density"},
  {"SetRefRateHuge", "critical-speed --set damping.r_ref=1e300", 1, "r_ref"},
  {"SetLengthHuge", "critical-speed --set length=1e9", 1, "length"},
  {"SetBreadthTiny", "simulate --set breadth_ratio=1e-9", 1, "breadth_ratio"},
  {"VesselFileAbsurdDensity", "critical-speed --vessel absurd.toml", 1, "absurd.toml"},
  // caps on every count, checked before any output (the sweep header is not printed)
  {"SimulateTooManySamples", "simulate --duration 1e9 --output-interval 1e-3", 2, "--output-interval"},
  {"SweepGridTooLarge", "sweep --u-min 1 --u-max 5 --n 100000000 --param a22 --from 0.1 --to 0.5 --n-param 100", 2, "--n-param"},
  {"SweepSameParamTwice", "sweep --u-min 1 --u-max 5 --n 10 --param a22 --from 0.1 --to 0.5 --n-param 3 --param a22 --from 0.1 --to 0.2 --n-param 2", 2, "twice"},
  {"SweepSameParamAlias", "sweep --u-min 1 --u-max 5 --n 10 --param a22 --from 0.1 --to 0.5 --n-param 3 --param added_mass.a22_ratio --from 0.1 --to 0.2 --n-param 2", 2, "twice"},
  {"SweepParamAbsurd", "sweep --u-min 1 --u-max 5 --n 10 --param density --from 1e-300 --to 1 --n-param 3", 2, "--from"},
  // an output that is an input is refused before anything is read or written
  {"OutIsVessel", "critical-speed --vessel v.toml --out v.toml", 2, "--out"},
  {"OutIsVesselViaLink", "critical-speed --vessel v.toml --out link_v.toml", 2, "--out"},
  {"OutIsVesselOtherSpelling", "linearize --u 3 --vessel v.toml --out sub/../v.toml", 2, "--out"},
  {"OutIsScenario", "simulate --scenario s.toml --out s.toml", 2, "--out"},
  {"OutIsScenarioVessel", "simulate --scenario s.toml --out v.toml", 2, "--out"},
  {"TuneOutIsVessel", "tune --target-critical-speed 3 --free a22 --vessel v.toml --out v.toml", 2, "--out"},
  {"TuneHistoryIsOut", "tune --target-critical-speed 3 --free a22 --out t.toml --history t.toml", 2, "--history"},
  {"TuneHistoryIsOutOtherSpelling", "tune --target-critical-speed 3 --free a22 --out t.toml --history sub/../t.toml", 2, "--history"},
  {"SweepOutIsVessel", "sweep --u-min 1 --u-max 5 --n 10 --vessel v.toml --out v.toml", 2, "--out"},
};
// clang-format on

class BadInput : public Reliability, public ::testing::WithParamInterface<BadCase> {};

TEST_P(BadInput, ExitCodeOneLineNothingChanged) {
  const BadCase& c = GetParam();
  const Snapshot before = snapshot(dir_);
  const CliRun r = run(c.args);
  EXPECT_EQ(r.code, c.code) << c.args << "\nstderr: " << r.err;
  expect_one_line(r.err, c.needle);
  EXPECT_EQ(r.out, "") << c.args << ": printed output before failing";
  EXPECT_EQ(diff(before, snapshot(dir_)), "") << c.args;
}

INSTANTIATE_TEST_SUITE_P(Corpus, BadInput, ::testing::ValuesIn(kBad),
                         [](const auto& param_info) { return std::string(param_info.param.name); });

// ---- Stdout: full, closed, a closed pipe: exit 1 with one line, never 0 ----------------------

struct VerbCase {
  const char* name;
  const char* args;
};
const VerbCase kVerbs[] = {
    {"Simulate", "simulate --duration 50"},
    {"Linearize", "linearize --u 3"},
    {"CriticalSpeed", "critical-speed --json"},
    {"Turn", "turn --u 6 --r 0.02"},
    {"Branch", "branch --u 6 --r-max 0.05"},
    {"Pivot", "pivot --u 6"},
    {"Sweep", "sweep --u-min 1 --u-max 8 --n 50"},
    {"Tune", "tune --target-critical-speed 3 --free a22 --out t.toml"},
    {"Help", "--help"},
};

class Stdout : public Reliability, public ::testing::WithParamInterface<VerbCase> {};

TEST_P(Stdout, FullDeviceFails) {
  const VerbCase& c = GetParam();
  ASSERT_EQ(::mknod(p("full").c_str(), S_IFCHR | 0666, makedev(1, 7)), 0) << "mknod";
  const Snapshot before = snapshot(dir_);
  const int code = shell(cli() + " " + c.args + " >full 2>stderr.txt");
  EXPECT_EQ(code, 1) << c.args;
  expect_one_line(slurp(p("stderr.txt")), "stdout");
  Snapshot after = snapshot(dir_);
  after.erase("t.toml");  // tune's vessel file is written before its summary
  EXPECT_EQ(diff(before, after), "");
  EXPECT_EQ(after["full"].type, "chr");
}

TEST_P(Stdout, ClosedFails) {
  const VerbCase& c = GetParam();
  const Snapshot before = snapshot(dir_);
  const int code = shell(cli() + " " + c.args + " >&- 2>stderr.txt");
  EXPECT_EQ(code, 1) << c.args;
  expect_one_line(slurp(p("stderr.txt")), "stdout");
  Snapshot after = snapshot(dir_);
  after.erase("t.toml");
  EXPECT_EQ(diff(before, after), "") << "a closed stdout must not send output into a file";
}

INSTANTIATE_TEST_SUITE_P(Verbs, Stdout, ::testing::ValuesIn(kVerbs),
                         [](const auto& param_info) { return std::string(param_info.param.name); });

TEST_F(Reliability, ClosedPipeFails) {
  // 20000 samples (~4 MB) cannot fit in a pipe buffer: `head` closes it, the write fails.
  const int code = shell("bash -c \"" + cli() +
                         " simulate --duration 20000 2>stderr.txt | head -c 100 >head.txt; exit "
                         "\\${PIPESTATUS[0]}\"");
  EXPECT_EQ(code, 1);
  expect_one_line(slurp(p("stderr.txt")), "stdout");
  EXPECT_EQ(slurp(p("head.txt")).size(), 100u);
}

// ---- Devices, FIFOs, symbolic links: never replaced ------------------------------------------

TEST_F(Reliability, PrivateNullDeviceStaysADevice) {
  ASSERT_EQ(::mknod(p("null").c_str(), S_IFCHR | 0666, makedev(1, 3)), 0);
  const Snapshot before = snapshot(dir_);
  for (const char* args :
       {"critical-speed --out null", "sweep --u-min 1 --u-max 2 --n 5 --out null",
        "tune --target-critical-speed 3 --free a22 --out null"}) {
    const CliRun r = run(args);
    EXPECT_EQ(r.code, 0) << args << r.err;
    EXPECT_EQ(diff(before, snapshot(dir_)), "") << args << ": the device was replaced";
  }
}

TEST_F(Reliability, PrivateFullDeviceFailsAndStays) {
  ASSERT_EQ(::mknod(p("full").c_str(), S_IFCHR | 0666, makedev(1, 7)), 0);
  const Snapshot before = snapshot(dir_);
  for (const char* args :
       {"simulate --duration 5 --out full", "sweep --u-min 1 --u-max 2 --n 5 --out full",
        "tune --target-critical-speed 3 --free a22 --out full"}) {
    const CliRun r = run(args);
    EXPECT_EQ(r.code, 1) << args;
    expect_one_line(r.err, "No space left");
    EXPECT_EQ(diff(before, snapshot(dir_)), "") << args;
  }
}

TEST_F(Reliability, FifoWrittenInPlace) {
  ASSERT_EQ(::mkfifo(p("fifo").c_str(), 0644), 0);
  const std::string args = "sweep --u-min 1 --u-max 8 --n 2000";
  const CliRun direct = run(args);
  ASSERT_EQ(direct.code, 0);
  // Bounded by timeouts: a writer that replaced the FIFO would leave the reader waiting forever.
  const int code = shell("(timeout 20 cat fifo >got.csv &) ; timeout 20 " + cli() + " " + args +
                         " --out fifo 2>stderr.txt; rc=$?; sleep 0.2; exit $rc");
  EXPECT_EQ(code, 0) << slurp(p("stderr.txt"));
  EXPECT_EQ(slurp(p("got.csv")), direct.out);
  EXPECT_EQ(snapshot(dir_)["fifo"].type, "fifo");
}

TEST_F(Reliability, SymlinkKeptTargetWritten) {
  write("real.csv", "old\n");
  ::chmod(p("real.csv").c_str(), 0640);
  fs::create_symlink("real.csv", p("link.csv"));
  const CliRun r = run("pivot --u 6 --n 3 --out link.csv");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(fs::is_symlink(p("link.csv")));
  EXPECT_EQ(fs::read_symlink(p("link.csv")), "real.csv");
  EXPECT_EQ(slurp(p("real.csv")).rfind("r,v,x_p,x_pr,x_p_linear\n", 0), 0u);
  EXPECT_EQ(snapshot(dir_)["real.csv"].mode, 0640u);
}

TEST_F(Reliability, DanglingSymlinkCreatesItsTarget) {
  fs::create_symlink("sub/new.csv", p("link.csv"));
  const CliRun r = run("pivot --u 6 --n 3 --out link.csv");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(fs::is_symlink(p("link.csv")));
  EXPECT_EQ(slurp(p("sub/new.csv")).rfind("r,v,", 0), 0u);
}

TEST_F(Reliability, PlantedTempNamesAreNotFollowed) {
  // The old writer used "<out>.tmp.<pid>": plant links to a victim under every name the next
  // few hundred processes would get, and the other usual spellings.
  write("victim.txt", "victim\n");
  const long last = std::stol(slurp("/proc/sys/kernel/ns_last_pid"));
  for (long pid = last; pid < last + 400; ++pid)
    for (const std::string& name :
         {fmt::format("s.csv.tmp.{}", pid), fmt::format(".s.csv.tmp.{}", pid)})
      fs::create_symlink("victim.txt", p(name));
  fs::create_symlink("victim.txt", p("s.csv.tmp"));
  const Snapshot before = snapshot(dir_);
  const CliRun r = run("sweep --u-min 1 --u-max 8 --n 100 --out s.csv");
  ASSERT_EQ(r.code, 0) << r.err;
  Snapshot after = snapshot(dir_);
  ASSERT_EQ(after["s.csv"].type, "file");
  EXPECT_EQ(after["s.csv"].content.rfind("u0,max_real", 0), 0u);
  after.erase("s.csv");
  EXPECT_EQ(diff(before, after), "");
}

// ---- Modes --------------------------------------------------------------------------------

TEST_F(Reliability, NewFileFollowsUmask) {
  for (const auto& [mask, mode] :
       {std::pair{"027", 0640u}, std::pair{"077", 0600u}, std::pair{"002", 0664u}}) {
    fs::remove(p("c.json"));
    EXPECT_EQ(shell(fmt::format("umask {} && {} critical-speed --json --out c.json", mask, cli())),
              0);
    EXPECT_EQ(snapshot(dir_)["c.json"].mode, mode) << "umask " << mask;
    fs::remove(p("t.toml"));
    EXPECT_EQ(shell(fmt::format("umask {} && {} tune --target-critical-speed 3 --free a22 --out "
                                "t.toml >tune.txt 2>&1",
                                mask, cli())),
              0);
    EXPECT_EQ(snapshot(dir_)["t.toml"].mode, mode) << "umask " << mask;
  }
}

TEST_F(Reliability, ReplacedFileKeepsItsMode) {
  for (const unsigned mode : {0600u, 0604u, 0444u, 0755u}) {
    write("out.csv", "old\n");
    ::chmod(p("out.csv").c_str(), mode);
    const CliRun r = run("sweep --u-min 1 --u-max 2 --n 5 --out out.csv");
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_EQ(snapshot(dir_)["out.csv"].mode, mode);
    EXPECT_NE(slurp(p("out.csv")), "old\n");
  }
}

// The library's writer (report, save_vessel) follows the same file rules.
TEST_F(Reliability, LibraryWriterKeepsModeLinkAndDevice) {
  write("m.txt", "old\n");
  ::chmod(p("m.txt").c_str(), 0604);
  fs::create_symlink("m.txt", p("link.txt"));
  ASSERT_EQ(::mknod(p("null").c_str(), S_IFCHR | 0666, makedev(1, 3)), 0);
  shipstab::write_file_atomically(p("link.txt"), "new\n");
  shipstab::write_file_atomically(p("null"), "discarded\n");
  Snapshot s = snapshot(dir_);
  for (const char* name : {"link.txt", "m.txt", "null"}) ASSERT_TRUE(s.count(name)) << name;
  EXPECT_EQ(s.at("link.txt").type, "link");
  EXPECT_EQ(s.at("m.txt").content, "new\n");
  EXPECT_EQ(s.at("m.txt").mode, 0604u);
  EXPECT_EQ(s.at("null").type, "chr");
  const mode_t mask = ::umask(027);
  shipstab::write_file_atomically(p("fresh.txt"), "x");
  ::umask(mask);
  s = snapshot(dir_);
  ASSERT_TRUE(s.count("fresh.txt"));
  EXPECT_EQ(s.at("fresh.txt").mode, 0640u);
  for (const auto& e : fs::directory_iterator(dir_))
    EXPECT_EQ(e.path().filename().string().find(".tmp."), std::string::npos) << e.path();
}

// ---- Full disk: a small private tmpfs (root), else RLIMIT_FSIZE -----------------------------

TEST_F(Reliability, FullDiskLeavesNothing) {
  fs::create_directory(p("small"));
  write("small/s.csv", "precious\n");
  const std::string sweep = cli() + " sweep --u-min 1 --u-max 8 --n 200000 --out small/s.csv";
  // In a private mount namespace: the mount is invisible to everyone else and gone with it.
  const int code = shell(
      "unshare -m sh -c 'mount -t tmpfs -o size=64k tmpfs small && echo precious >small/s.csv && " +
      sweep + " 2>stderr.txt; rc=$?; ls -A small >left.txt; cat small/s.csv >kept.txt; exit $rc'");
  if (!fs::exists(p("left.txt"))) GTEST_SKIP() << "no private tmpfs here; see FileSizeLimit";
  EXPECT_EQ(code, 1);
  expect_one_line(slurp(p("stderr.txt")), "No space left");
  EXPECT_EQ(slurp(p("left.txt")), "s.csv\n") << "temporary file left behind";
  EXPECT_EQ(slurp(p("kept.txt")), "precious\n");
}

TEST_F(Reliability, FileSizeLimitLeavesNothing) {
  const Snapshot before = snapshot(dir_);
  const int code = shell("ulimit -f 64 && " + cli() +
                         " sweep --u-min 1 --u-max 8 --n 200000 --out precious.csv 2>stderr.txt");
  EXPECT_EQ(code, 1);
  expect_one_line(slurp(p("stderr.txt")), "precious.csv");
  EXPECT_EQ(diff(before, snapshot(dir_)), "");
}

// ---- Signals: the temporary file is removed, exit 128 + n ----------------------------------

class Signals : public Reliability, public ::testing::WithParamInterface<int> {};

TEST_P(Signals, InterruptedSweepLeavesNothing) {
  const int sig = GetParam();
  const Snapshot before = snapshot(dir_);
  const std::string out = p("precious.csv").string(), err = p("stderr.txt").string();
  std::vector<std::string> argv_s{SHIPSTAB_CLI, "sweep",   "--u-min",   "1", "--u-max", "8",
                                  "--n",        "5000000", "--threads", "1", "--out",   out};
  std::vector<char*> argv;
  for (auto& s : argv_s) argv.push_back(s.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_addopen(&fa, 2, err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  pid_t pid = 0;
  ASSERT_EQ(posix_spawn(&pid, SHIPSTAB_CLI, &fa, nullptr, argv.data(), environ), 0);
  posix_spawn_file_actions_destroy(&fa);
  // Wait until the temporary file exists and has grown (the run is under way).
  bool started = false;
  for (int i = 0; i < 400 && !started; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(25));
    for (const auto& e : fs::directory_iterator(dir_))
      if (e.path().filename().string().starts_with(".precious.csv.tmp.") &&
          fs::file_size(e.path()) > 100000)
        started = true;
  }
  EXPECT_TRUE(started) << "no temporary file appeared";
  ::kill(pid, sig);
  int status = 0;
  ASSERT_EQ(::waitpid(pid, &status, 0), pid);
  ASSERT_TRUE(WIFEXITED(status)) << "killed instead of a clean exit";
  EXPECT_EQ(WEXITSTATUS(status), 128 + sig);
  expect_one_line(slurp(err), "signal");
  Snapshot after = snapshot(dir_);
  after.erase("stderr.txt");
  EXPECT_EQ(diff(before, after), "");
}

INSTANTIATE_TEST_SUITE_P(Each, Signals, ::testing::Values(SIGINT, SIGTERM, SIGHUP),
                         [](const auto& param_info) {
                           return "Signal" + std::to_string(param_info.param);
                         });

// ---- Concurrency: two writers of one file, each result whole --------------------------------

TEST_F(Reliability, ConcurrentWritersEachWhole) {
  const std::string args = "sweep --u-min 1 --u-max 8 --n 100000 --threads 1";
  const CliRun single = run(args);
  ASSERT_EQ(single.code, 0);
  const int code = shell("(" + cli() + " " + args + " --out c.csv 2>e1.txt & " + cli() + " " +
                         args + " --out c.csv 2>e2.txt & wait)");
  EXPECT_EQ(code, 0);
  EXPECT_EQ(slurp(p("c.csv")), single.out);
  int temps = 0;
  for (const auto& e : fs::directory_iterator(dir_))
    temps += e.path().filename().string().find(".tmp.") != std::string::npos;
  EXPECT_EQ(temps, 0);
}

// ---- Wrong answers with exit 0 -------------------------------------------------------------

TEST_F(Reliability, HugeShardCountStaysInsideTheGrid) {
  // 10 points, N = 2^62 shards: K·T overflowed a long. Shard K holds [(K-1)·10/N, K·10/N):
  // the last shard the last point, the first none, the middle ones point 4 or none.
  const std::string base = "sweep --u-min 1 --u-max 10 --n 10 --no-header --shard ";
  CliRun r = run(base + "4611686018427387904/4611686018427387904");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(lines(r.out), 1);
  EXPECT_EQ(r.out.rfind("10,", 0), 0u) << r.out;
  r = run(base + "1/4611686018427387904");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.out, "");
  r = run(base + "2305843009213693952/4611686018427387904");  // index 2^61 - 1: point 4
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(lines(r.out), 1) << r.out;
  EXPECT_EQ(r.out.rfind("5,", 0), 0u) << r.out;
  r = run(base + "2305843009213693953/4611686018427387904");  // [5, 5): empty
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.out, "");
}

TEST_F(Reliability, ZeroDampingIsMarginalNotStable) {
  // cdy = 0: d22 = d33 = 0; a22 = a11: the sway-yaw matrix is [[0, m11 u/m22], [0, 0]], a double
  // eigenvalue 0 at every speed. Not "stable throughout": marginal.
  const std::string sets = "--set damping.cdy=0 --set added_mass.a22_ratio=0.05";
  CliRun r = run("critical-speed " + sets);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.out.find("none: stable throughout"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("marginal"), std::string::npos) << r.out;
  r = run("critical-speed --json " + sets);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(nlohmann::json::parse(r.out)["range"], "marginal");
  // The default ship stays a pitchfork crossing and a stable ship (a22 < a11) stays stable.
  r = run("critical-speed --json --set added_mass.a22_ratio=0.01");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(nlohmann::json::parse(r.out)["range"], "stable");
}

TEST_F(Reliability, JsonKeysKeepTheirOrder) {
  const CliRun r = run("critical-speed --json");
  ASSERT_EQ(r.code, 0);
  const auto j = nlohmann::ordered_json::parse(r.out);
  std::vector<std::string> keys;
  for (auto it = j.begin(); it != j.end(); ++it) keys.push_back(it.key());
  const std::vector<std::string> expected{
      "status",        "kind",        "u_crit",   "closed_form", "closed_form_note",
      "iterations",    "evaluations", "residual", "u_min",       "u_max",
      "sensitivities", "message",     "range",    "marginal_at"};
  EXPECT_EQ(keys, expected);
}

}  // namespace
