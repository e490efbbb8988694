// `shipstab maneuver KIND` and `shipstab imo` on the shipped ships: the JSON numbers against the
// trajectory the same run writes with --out (advance and transfer from the CSV's x, y at 90°),
// port/starboard, one-line errors with exit 2 (flags) or 1 (a rudder beyond the limit, no
// propeller, a heading that is never reached).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>
#include <numbers>
#include <sstream>

#include "cli_runner.h"

namespace shipstab {
namespace {

using nlohmann::json;

const std::string kVessels = std::string(SHIPSTAB_SOURCE_DIR) + "/data/vessels/";
const std::string kMariner = "--vessel '" + kVessels + "mariner.toml'";

class ManeuverCli : public test::CliTest {};

TEST_F(ManeuverCli, TurningJsonMatchesItsTrajectoryCsv) {
  const auto r =
      run("maneuver turning " + kMariner + " --rudder-deg 35 --side port --json --out t.csv");
  ASSERT_EQ(r.code, 0) << r.err;
  const json j = json::parse(r.out);
  EXPECT_EQ(j["kind"], "turning");
  EXPECT_EQ(j["side"], "port");
  EXPECT_NEAR(j["rudder_deg"].get<double>(), -35.0, 1e-12);
  const double L = j["start"]["length"].get<double>();
  EXPECT_NEAR(j["advance_L"].get<double>() * L, j["advance"].get<double>(), 1e-9);
  // The CSV: the heading (wrapped) passes -90° between two samples; the marked point lies
  // between them, near the chord.
  std::istringstream csv(test::slurp(dir_ / "t.csv"));
  std::string line;
  std::getline(csv, line);
  EXPECT_EQ(line.rfind("t,x,y,psi,u,v,r", 0), 0u);
  double prev_psi = 0.0, prev_x = 0.0, prev_y = 0.0;
  bool found = false;
  while (std::getline(csv, line)) {
    double t, x, y, psi;
    char c;
    std::istringstream row(line);
    row >> t >> c >> x >> c >> y >> c >> psi;
    if (!found && prev_psi > -std::numbers::pi / 2 && psi <= -std::numbers::pi / 2) {
      const double x90 = j["at_90"]["x"].get<double>(), y90 = j["at_90"]["y"].get<double>();
      EXPECT_GE(x90, std::min(prev_x, x) - 1e-9);
      EXPECT_LE(x90, std::max(prev_x, x) + 1e-9);
      EXPECT_GE(y90, std::min(prev_y, y) - 1e-9);
      EXPECT_LE(y90, std::max(prev_y, y) + 1e-9);
      found = true;
    }
    prev_psi = psi;
    prev_x = x;
    prev_y = y;
  }
  EXPECT_TRUE(found);
  EXPECT_GT(j["transfer"].get<double>(), 0.0);
}

TEST_F(ManeuverCli, ZigzagOvershootsAndText) {
  const auto r = run("maneuver zigzag " + kMariner + " --rudder-deg 10 --heading-deg 10 --json");
  ASSERT_EQ(r.code, 0) << r.err;
  const json j = json::parse(r.out);
  ASSERT_EQ(j["overshoots_deg"].size(), 3u);
  // MSS zigzag.m (untrimmed start, Euler h = 0.1 s): 4.99° and 4.54°; shipstab's trimmed start
  // with an error-controlled integrator is within a few per cent.
  EXPECT_NEAR(j["overshoots_deg"][0].get<double>(), 4.99, 0.05 * 4.99);
  EXPECT_NEAR(j["overshoots_deg"][1].get<double>(), 4.54, 0.05 * 4.54);
  const auto t = run("maneuver zigzag " + kMariner + " --rudder-deg 10 --heading-deg 10");
  ASSERT_EQ(t.code, 0) << t.err;
  EXPECT_NE(t.out.find("overshoots_deg: "), std::string::npos) << t.out;
}

TEST_F(ManeuverCli, EveryKindRunsOnTheMariner) {
  for (const std::string kind :
       {"initial-turning", "spiral", "reverse-spiral", "pull-out", "identify-kt"}) {
    const auto r = run("maneuver " + kind + " " + kMariner + " --json");
    ASSERT_EQ(r.code, 0) << kind << ": " << r.err;
    EXPECT_EQ(json::parse(r.out)["status"], "ok") << kind;
  }
}

TEST_F(ManeuverCli, BadInputIsOneLineWithTheRightExitCode) {
  struct Case {
    std::string args;
    int code;
    std::string needle;
  };
  const std::vector<Case> cases{
      {"maneuver circle " + kMariner, 2, "KIND 'circle'"},
      {"maneuver turning " + kMariner, 2, "--rudder-deg is required"},
      {"maneuver turning " + kMariner + " --rudder-deg -5", 2, "--rudder-deg"},
      {"maneuver turning " + kMariner + " --rudder-deg 45", 1, "limit"},
      {"maneuver turning " + kMariner + " --rudder-deg 10 --side aft", 2, "--side"},
      {"maneuver turning " + kMariner + " --rudder-deg 10 --heading-deg 5", 2, "--heading-deg"},
      {"maneuver zigzag " + kMariner + " --rudder-deg 10", 2, "--heading-deg is required"},
      {"maneuver zigzag " + kMariner + " --rudder-deg 10 --heading-deg 200", 2, "--heading-deg"},
      {"maneuver stopping " + kMariner, 1, "no propeller"},
      {"maneuver stopping --vessel '" + kVessels + "kvlcc2_l7.toml'", 1, "ahead running only"},
      {"maneuver turning --rudder-deg 10 --u 3", 1, "no rudder"},
      // δ0 = −1.1°: an ordered −0.01° still turns the Mariner to starboard, never to port.
      {"maneuver turning " + kMariner + " --rudder-deg 0.01 --side port", 1, "not reached"},
      {"imo --vessel '" + kVessels + "idealized_ship.toml' --u 3", 1, "no rudder"},
      // KVLCC2 L7: spiral loop 0.42° wide, a ±0.1° zig-zag stays in its turn.
      {"maneuver zigzag --vessel '" + kVessels +
           "kvlcc2_l7.toml' --rudder-deg 0.1 --heading-deg 5 --first port",
       1, "never checked"},
  };
  for (const Case& c : cases) {
    const auto r = run(c.args);
    EXPECT_EQ(r.code, c.code) << c.args << "\n" << r.err;
    EXPECT_NE(r.err.find(c.needle), std::string::npos) << c.args << "\n" << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_TRUE(r.out.empty()) << c.args;
  }
}

TEST_F(ManeuverCli, ImoJsonVerdictIsTheConjunctionOfTheRows) {
  const auto r = run("imo " + kMariner + " --json");
  ASSERT_EQ(r.code, 0) << r.err;
  const json j = json::parse(r.out);
  bool all = true;
  for (const auto& c : j["criteria"]) {
    EXPECT_EQ(c["pass"].get<bool>(), c["value"].get<double>() <= c["limit"].get<double>());
    all = all && c["pass"].get<bool>();
  }
  EXPECT_EQ(j["pass"].get<bool>(), all);
  EXPECT_EQ(j["status"], "ok");
  EXPECT_TRUE(j.contains("stopping_note"));
}

}  // namespace
}  // namespace shipstab
