// The report's analyses (reporting/src/report_data.cpp): options checked before any work, the
// built-in note example equal to the shipped file, and a vessel without a critical speed.
#include "shipstab/report/report_data.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <limits>

namespace fs = std::filesystem;
using namespace shipstab;
namespace an = shipstab::analysis;

TEST(ReportData, NoteExampleIsTheShippedScenarioFile) {
  // One source of truth: the built-in scenario is data/scenarios/note_example.toml embedded at
  // build time (without its vessel key).
  const Scenario file =
      load_scenario(fs::path(SHIPSTAB_SOURCE_DIR) / "data/scenarios/note_example.toml");
  const Scenario built_in = report::note_example_scenario();
  EXPECT_EQ(built_in.name, file.name);
  EXPECT_TRUE(built_in.vessel_file.empty());
  EXPECT_FALSE(file.vessel_file.empty());
  EXPECT_EQ(built_in.start_at_critical_speed, file.start_at_critical_speed);
  EXPECT_EQ(built_in.hold_surge_speed, file.hold_surge_speed);
  EXPECT_EQ(built_in.input.p0, file.input.p0);
  EXPECT_EQ(built_in.input.nu0, file.input.nu0);
  EXPECT_EQ(built_in.input.current.speed, file.input.current.speed);
  EXPECT_EQ(built_in.input.current.direction, file.input.current.direction);
  EXPECT_EQ(built_in.input.force.initial, file.input.force.initial);
  ASSERT_EQ(built_in.input.force.steps.size(), file.input.force.steps.size());
  for (std::size_t k = 0; k < file.input.force.steps.size(); ++k) {
    EXPECT_EQ(built_in.input.force.steps[k].t, file.input.force.steps[k].t);
    EXPECT_EQ(built_in.input.force.steps[k].force, file.input.force.steps[k].force);
  }
  const SimulationOptions &a = built_in.options, &b = file.options;
  EXPECT_EQ(a.integrator, b.integrator);
  EXPECT_EQ(a.duration, b.duration);
  EXPECT_EQ(a.output_interval, b.output_interval);
  EXPECT_EQ(a.dt, b.dt);
  EXPECT_EQ(a.abs_tol, b.abs_tol);
  EXPECT_EQ(a.rel_tol, b.rel_tol);
  EXPECT_EQ(a.min_step, b.min_step);
  EXPECT_EQ(a.max_steps, b.max_steps);
}

TEST(ReportData, OptionsAreCheckedBeforeAnyWork) {
  report::ReportDataOptions o;
  EXPECT_FALSE(report::invalid_options(o).has_value());
  const auto [lo, hi] = report::tune_target_range();
  EXPECT_GT(lo, 0.0);
  EXPECT_GT(hi, 3.0);
  int progress_lines = 0;
  o.progress = [&](const std::string&) { ++progress_lines; };
  for (const double bad : {-1.0, 0.0, lo, hi, 25.0, std::numeric_limits<double>::quiet_NaN()}) {
    o.tune_target_u_crit = bad;
    const auto why = report::invalid_options(o);
    ASSERT_TRUE(why.has_value()) << bad;
    EXPECT_NE(why->find("tune target"), std::string::npos) << *why;
    EXPECT_THROW(report::compute_report_data(samples::idealized_ship(), o), InvalidInput);
  }
  EXPECT_EQ(progress_lines, 0);  // nothing was started
  o.tune_target_u_crit = 3.0;
  Scenario bad_scenario = report::note_example_scenario();
  bad_scenario.options.duration = -1.0;
  o.scenario = bad_scenario;
  ASSERT_TRUE(report::invalid_options(o).has_value());
  EXPECT_EQ(report::invalid_options(o)->rfind("scenario: ", 0), 0u);
}

TEST(ReportData, VesselWithoutCriticalSpeedIsReportedNotInvented) {
  // a22 < a11: eq. (24) does not apply and max Re λ < 0 at every speed. The eigenvalue table and
  // the turn speeds are placed around the note's ship's u_crit, and the report says so.
  VesselSpec spec = samples::idealized_ship();
  set_parameter(spec, "added_mass.a22_ratio", 0.01);
  ASSERT_FALSE(an::critical_speed_closed_form(Vessel(spec)).has_value());
  const report::ReportData d = report::compute_report_data(spec);
  EXPECT_FALSE(d.critical.closed_form.has_value());
  EXPECT_FALSE(d.critical.numeric.usable() && d.critical.numeric.u_crit);
  EXPECT_DOUBLE_EQ(d.critical.u_ref, *an::critical_speed_closed_form(Vessel()));
  bool said = false;
  for (const auto& w : d.warnings)
    said = said || w.find("note's ship's u_crit") != std::string::npos;
  EXPECT_TRUE(said);
  EXPECT_FALSE(d.simulation.run);  // the note example starts at u_crit: there is none
  ASSERT_EQ(d.eigenvalues.size(), 4u);
  EXPECT_EQ(d.eigenvalues[2].u0, d.critical.u_ref);
  ASSERT_EQ(d.turns.speeds.size(), 4u);
  for (const auto& t : d.turns.speeds) EXPECT_LT(t.straight_max_real, 0.0) << t.u;
}
