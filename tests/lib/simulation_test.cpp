// Time integration: RK4 order, adaptive tolerance, force schedules, failures, and the
// directional stability the note predicts (eq. 24: u_crit ≈ 4.56 m/s).
#include "shipstab/simulation.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "test_util.h"

namespace shipstab {
namespace {

constexpr double kPi = std::numbers::pi;

SimulationInput turning_input() {
  SimulationInput in;
  in.p0 = Vec3(0, 0, 0.3);
  in.nu0 = Vec3(5.0, 0.2, 0.01);
  in.current = Current{0.5, kPi / 4};
  in.force.initial = Vec3(2e5, 0.0, 5e6);
  in.force.steps.push_back({20.0, Vec3(2e5, 0.0, -5e6)});
  return in;
}

Vec6 final_state(const SimulationResult& r) {
  Vec6 x;
  x << r.samples.back().p, r.samples.back().nu;
  return x;
}

TEST(Simulation, OutputSampledAtRequestedTimes) {
  const Vessel vessel;
  SimulationOptions opt;
  opt.duration = 10.0;
  opt.output_interval = 0.25;
  for (auto integrator : {Integrator::kRk4, Integrator::kAdaptive}) {
    opt.integrator = integrator;
    const auto res = simulate(vessel, turning_input(), opt);
    ASSERT_TRUE(res.ok()) << res.brief_report();
    ASSERT_EQ(res.samples.size(), 41u);
    for (std::size_t k = 0; k < res.samples.size(); ++k)
      EXPECT_DOUBLE_EQ(res.samples[k].t, 0.25 * static_cast<double>(k));
    EXPECT_TRUE(res.samples.front().nu.isApprox(turning_input().nu0, 0.0));
  }
  opt.duration = 10.1;  // not a multiple: the last sample is at the duration itself
  opt.output_interval = 1.0;
  const auto res = simulate(vessel, turning_input(), opt);
  ASSERT_EQ(res.samples.size(), 12u);
  EXPECT_DOUBLE_EQ(res.samples.back().t, 10.1);
}

TEST(Simulation, Rk4GlobalErrorFalls16TimesWhenTheStepHalves) {
  // Fourth order: e(h) ≈ K h⁴, so e(h)/e(h/2) ≈ 2⁴ = 16. Reference: RK4 at h/64.
  // The drag terms |x|x are only C¹ at x = 0, which costs RK4 an order at each sign change, so
  // the test turn keeps the signs of u_r, v_r, r: a clockwise turn (v < 0, r > 0), no current.
  const Vessel vessel(samples::coupled_ship());
  SimulationInput in;
  in.p0 = Vec3(0, 0, 0.3);
  in.nu0 = Vec3(5.0, -0.2, 0.01);
  in.force.initial = Vec3(4e5, 0.0, 5e6);
  SimulationOptions opt;
  opt.integrator = Integrator::kRk4;
  opt.duration = 40.0;
  opt.output_interval = 8.0;
  auto run = [&](double dt) {
    opt.dt = dt;
    const auto r = simulate(vessel, in, opt);
    EXPECT_TRUE(r.ok());
    for (const auto& s : r.samples) EXPECT_TRUE(s.nu(1) < 0 && s.nu(2) > 0 && s.nu(0) > 0);
    return final_state(r);
  };
  const Vec6 ref = run(2.0 / 256);
  const double e1 = (run(2.0) - ref).norm(), e2 = (run(1.0) - ref).norm(),
               e3 = (run(0.5) - ref).norm();
  EXPECT_GT(e1 / e2, 14.0);
  EXPECT_LT(e1 / e2, 18.0);
  EXPECT_GT(e2 / e3, 14.0);
  EXPECT_LT(e2 / e3, 18.0);
}

TEST(Simulation, AdaptiveMeetsItsToleranceAgainstAReference) {
  const Vessel vessel(samples::coupled_ship());
  SimulationOptions ref_opt;
  ref_opt.integrator = Integrator::kRk4;
  ref_opt.dt = 0.005;
  ref_opt.duration = 60.0;
  ref_opt.output_interval = 1.0;
  const auto ref = simulate(vessel, turning_input(), ref_opt);
  ASSERT_TRUE(ref.ok());
  for (double tol : {1e-5, 1e-7, 1e-9}) {
    SimulationOptions opt = ref_opt;
    opt.integrator = Integrator::kAdaptive;
    opt.abs_tol = opt.rel_tol = tol;
    const auto res = simulate(vessel, turning_input(), opt);
    ASSERT_TRUE(res.ok()) << res.brief_report();
    ASSERT_EQ(res.samples.size(), ref.samples.size());
    double worst = 0;  // error relative to the per-component scale, as odeint controls it
    for (std::size_t k = 0; k < res.samples.size(); ++k) {
      const Vec3 dp = res.samples[k].p - ref.samples[k].p,
                 dnu = res.samples[k].nu - ref.samples[k].nu;
      for (int i = 0; i < 3; ++i) {
        worst = std::max(worst, std::abs(dp(i)) / (1 + std::abs(ref.samples[k].p(i))));
        worst = std::max(worst, std::abs(dnu(i)) / (1 + std::abs(ref.samples[k].nu(i))));
      }
    }
    // Local tolerance per step; the global error over ~60 s stays within 100× of it.
    EXPECT_LT(worst, 100 * tol) << "tol " << tol;
  }
}

TEST(Simulation, ForceScheduleIsPiecewiseConstant) {
  ForceSchedule f;
  f.initial = Vec3(1, 2, 3);
  f.steps = {{100.0, Vec3(0, 0, 1e7)}, {700.0, Vec3(0, 0, -1e7)}, {1300.0, Vec3::Zero()}};
  EXPECT_TRUE(f.at(0.0).isApprox(Vec3(1, 2, 3)));
  EXPECT_TRUE(f.at(99.999).isApprox(Vec3(1, 2, 3)));
  EXPECT_DOUBLE_EQ(f.at(100.0)(2), 1e7);
  EXPECT_DOUBLE_EQ(f.at(700.5)(2), -1e7);
  EXPECT_TRUE(f.at(5000.0).isZero());
  f.steps.push_back({1200.0, Vec3::Zero()});
  EXPECT_THROW(f.validate(), InvalidInput);
}

TEST(Simulation, Rk4AndAdaptiveAgreeAcrossForceSteps) {
  const Vessel vessel;
  SimulationInput in = turning_input();
  in.force.steps = {{3.3, Vec3(2e5, 0, -5e6)}, {7.7, Vec3(0, 0, 1e7)}};
  SimulationOptions opt;
  opt.duration = 12.0;
  opt.output_interval = 0.5;
  opt.abs_tol = opt.rel_tol = 1e-11;
  const auto a = simulate(vessel, in, opt);
  opt.integrator = Integrator::kRk4;
  opt.dt = 0.01;
  const auto b = simulate(vessel, in, opt);
  ASSERT_TRUE(a.ok() && b.ok());
  EXPECT_LT((final_state(a) - final_state(b)).norm(), 1e-8);
  EXPECT_DOUBLE_EQ(a.samples[6].force(2), 5e6);   // t = 3.0 s: before the step at 3.3 s
  EXPECT_DOUBLE_EQ(a.samples[7].force(2), -5e6);  // t = 3.5 s
  EXPECT_DOUBLE_EQ(a.samples[16].force(2), 1e7);  // t = 8.0 s: after the step at 7.7 s
}

TEST(Simulation, ReportsNumericalFailures) {
  const Vessel vessel;
  SimulationInput in;
  in.nu0 = Vec3(1e200, 1e200, 1e100);  // quadratic damping overflows to inf
  SimulationOptions opt;
  opt.duration = 10;
  for (auto integrator : {Integrator::kRk4, Integrator::kAdaptive}) {
    opt.integrator = integrator;
    const auto res = simulate(vessel, in, opt);
    EXPECT_FALSE(res.ok());
    EXPECT_TRUE(res.status == SimulationStatus::kNonFinite ||
                res.status == SimulationStatus::kStepUnderflow)
        << res.brief_report();
  }
  SimulationOptions few = SimulationOptions{};
  few.max_steps = 5;
  const auto capped = simulate(vessel, turning_input(), few);
  EXPECT_EQ(capped.status, SimulationStatus::kTooManySteps);
  EXPECT_LT(capped.final_time, few.duration);
  SimulationOptions tight;
  tight.abs_tol = tight.rel_tol = 1e-14;
  tight.min_step = 5.0;  // any real step is "too small"
  EXPECT_EQ(simulate(vessel, turning_input(), tight).status, SimulationStatus::kStepUnderflow);
}

TEST(Simulation, RejectsInvalidInput) {
  const Vessel vessel;
  SimulationOptions bad;
  bad.duration = -1;
  EXPECT_THROW(simulate(vessel, {}, bad), InvalidInput);
  bad = {};
  bad.dt = 0;
  EXPECT_THROW(simulate(vessel, {}, bad), InvalidInput);
  SimulationInput in;
  in.nu0(1) = std::nan("");
  EXPECT_THROW(simulate(vessel, in, {}), InvalidInput);
  in = {};
  in.current.speed = -1;
  EXPECT_THROW(simulate(vessel, in, {}), InvalidInput);
}

// Held at surge speed u0 by F_u = [D(ν0) ν0]_u, then disturbed in yaw by r = 0.005 rad/s.
double final_yaw_rate(double u0) {
  const Vessel vessel;
  SimulationInput in;
  in.nu0 = Vec3(u0, 0.0, 0.005);
  in.force.initial = Vec3(damping_force(vessel, Vec3(u0, 0, 0))(0), 0, 0);
  SimulationOptions opt;
  opt.duration = 600;
  opt.output_interval = 10;
  const auto res = simulate(vessel, in, opt);
  EXPECT_TRUE(res.ok());
  return res.samples.back().nu(2);
}

TEST(Simulation, BelowCriticalSpeedAYawDisturbanceDiesOut) {
  // u_crit = sqrt(d22 d33 / (m11 (a22 − a11))) ≈ 4.56 m/s (eq. 24).
  EXPECT_LT(std::abs(final_yaw_rate(3.5)), 1e-6);
  EXPECT_LT(std::abs(final_yaw_rate(4.3)), 5e-4);
}

TEST(Simulation, AboveCriticalSpeedTheShipDepartsIntoATurn) {
  const double r = final_yaw_rate(6.0);
  EXPECT_GT(std::abs(r), 0.005 * 2);  // grew, and settled in a steady turn of the same sign
  EXPECT_GT(r, 0.0);
}

TEST(Simulation, Rk4StepMatchesSimulate) {
  const Vessel vessel;
  const SimulationInput in = turning_input();
  Vec3 p = in.p0, nu = in.nu0;
  for (int k = 0; k < 10; ++k) rk4_step(vessel, in.current, in.force.initial, 0.1, p, nu);
  SimulationOptions opt;
  opt.integrator = Integrator::kRk4;
  opt.dt = 0.1;
  opt.duration = 1.0;
  const auto res = simulate(vessel, in, opt);
  EXPECT_TRUE(res.samples.back().nu.isApprox(nu, 1e-13));
  EXPECT_NEAR(res.samples.back().p(0), p(0), 1e-12);
}

}  // namespace
}  // namespace shipstab
