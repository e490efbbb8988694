// apply_scenario_flags (lib/src/scenario.cpp): the scenario flags of `simulate` and the report.
#include "shipstab/scenario.h"

#include <gtest/gtest.h>

#include "shipstab/kinetics.h"

using namespace shipstab;

namespace {
Scenario stepped_scenario() {
  Scenario sc;
  sc.input.nu0 = Vec3(2.0, 0.1, 0.01);
  sc.input.force.initial = Vec3(1.0, 2.0, 3.0);
  sc.input.force.steps = {{10.0, Vec3(0, 0, 5.0)}, {20.0, Vec3(4.0, 0, 0)}};
  return sc;
}
}  // namespace

TEST(ScenarioFlags, NoFlagsLeaveTheInputAsItIs) {
  Scenario sc = stepped_scenario();
  EXPECT_TRUE(apply_scenario_flags(Vessel(), 4.5, sc));
  EXPECT_EQ(sc.input.nu0, stepped_scenario().input.nu0);
  EXPECT_EQ(sc.input.force.initial, stepped_scenario().input.force.initial);
  EXPECT_EQ(sc.input.force.steps[1].force, stepped_scenario().input.force.steps[1].force);
}

TEST(ScenarioFlags, StartAtCriticalSpeedAndHoldSurgeSpeed) {
  const Vessel v;
  Scenario sc = stepped_scenario();
  sc.start_at_critical_speed = true;
  sc.hold_surge_speed = true;
  ASSERT_TRUE(apply_scenario_flags(v, 4.5, sc));
  EXPECT_EQ(sc.input.nu0, Vec3(4.5, 0.1, 0.01));  // only u replaced
  // Still-water surge damping at (u0, 0, 0): d11 u0 + d11q u0² (componentwise drag law).
  const double thrust = v.linear_damping()(0, 0) * 4.5 + v.quadratic_damping()(0) * 4.5 * 4.5;
  EXPECT_DOUBLE_EQ(damping_force(v, Vec3(4.5, 0, 0))(0), thrust);
  EXPECT_DOUBLE_EQ(sc.input.force.initial(0), 1.0 + thrust);
  EXPECT_DOUBLE_EQ(sc.input.force.steps[0].force(0), thrust);
  EXPECT_DOUBLE_EQ(sc.input.force.steps[1].force(0), 4.0 + thrust);
  EXPECT_EQ(sc.input.force.steps[0].force(2), 5.0);
}

TEST(ScenarioFlags, HoldSurgeSpeedAloneUsesTheGivenSpeed) {
  const Vessel v;
  Scenario sc = stepped_scenario();
  sc.hold_surge_speed = true;
  ASSERT_TRUE(apply_scenario_flags(v, std::nullopt, sc));
  EXPECT_EQ(sc.input.nu0(0), 2.0);
  EXPECT_DOUBLE_EQ(sc.input.force.initial(0), 1.0 + damping_force(v, Vec3(2.0, 0, 0))(0));
}

TEST(ScenarioFlags, NoCriticalSpeedLeavesTheScenarioUnchanged) {
  Scenario sc = stepped_scenario();
  sc.start_at_critical_speed = true;
  sc.hold_surge_speed = true;
  EXPECT_FALSE(apply_scenario_flags(Vessel(), std::nullopt, sc));
  EXPECT_EQ(sc.input.nu0, stepped_scenario().input.nu0);
  EXPECT_EQ(sc.input.force.initial, stepped_scenario().input.force.initial);
}
