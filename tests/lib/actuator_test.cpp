// The simulator on a model with actuators (tests/rudder_ship.h): the rate-limited rudder ramps
// exactly, the lagged rudder follows 1 − e^(−t/T), δ > 0 turns to starboard, the generic path
// reproduces the matrix vessel's, and the hand-written RK4 equals odeint's bit for bit.
#include <gtest/gtest.h>

#include <boost/numeric/odeint.hpp>
#include <cmath>
#include <numbers>

#include "rudder_ship.h"
#include "shipstab/simulation.h"
#include "test_util.h"

namespace shipstab {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

SimulationOptions options(double duration, Integrator integrator = Integrator::kAdaptive) {
  SimulationOptions o;
  o.duration = duration;
  o.output_interval = 0.5;
  o.integrator = integrator;
  o.dt = 0.05;
  return o;
}

// T = 0: δ(t) = sign(A) min(rate (t − t0), |A|) exactly (the arrival is a segment boundary).
TEST(Actuators, RateLimitedRudderRampsExactly) {
  const test::RudderShip ship;
  const double rate = ship.rudder()->max_rate;
  for (const auto integrator : {Integrator::kRk4, Integrator::kAdaptive}) {
    SimulationInput in;
    in.nu0 = Vec3(5.0, 0.0, 0.0);
    in.rudder = InputSchedule{0.0, {{10.0, 20.0 * kDeg}}};
    const SimulationResult r = simulate(ship, in, options(40.0, integrator));
    ASSERT_TRUE(r.ok()) << r.brief_report();
    for (const Sample& s : r.samples) {
      const double expected = s.t <= 10.0 ? 0.0 : std::min(rate * (s.t - 10.0), 20.0 * kDeg);
      EXPECT_NEAR(s.delta, expected, 1e-12) << s.t;
      EXPECT_EQ(s.delta_cmd, s.t < 10.0 ? 0.0 : 20.0 * kDeg);
    }
    EXPECT_EQ(r.samples.back().delta, 20.0 * kDeg);  // landed on the command exactly
  }
}

// Commands beyond the limit saturate at ±max_angle.
TEST(Actuators, CommandSaturatesAtTheLimit) {
  const test::RudderShip ship;
  SimulationInput in;
  in.nu0 = Vec3(5.0, 0.0, 0.0);
  in.rudder = InputSchedule{-60.0 * kDeg, {}};
  const SimulationResult r = simulate(ship, in, options(5.0));
  ASSERT_TRUE(r.ok());
  EXPECT_EQ(r.samples.back().delta, -35.0 * kDeg);
  EXPECT_EQ(r.samples.back().delta_cmd, -35.0 * kDeg);
}

// T > 0 and a small step (the rate limit never binds): δ = A (1 − e^(−(t − t0)/T)).
TEST(Actuators, LaggedRudderFollowsFirstOrderResponse) {
  const test::RudderShip ship({35.0 * kDeg, 5.0 * kDeg, 2.5});
  SimulationInput in;
  in.nu0 = Vec3(5.0, 0.0, 0.0);
  in.rudder = InputSchedule{0.0, {{1.0, 2.0 * kDeg}}};
  SimulationOptions o = options(20.0);
  o.abs_tol = o.rel_tol = 1e-11;
  const SimulationResult r = simulate(ship, in, o);
  ASSERT_TRUE(r.ok());
  for (const Sample& s : r.samples) {
    const double expected = s.t <= 1.0 ? 0.0 : 2.0 * kDeg * (1.0 - std::exp(-(s.t - 1.0) / 2.5));
    EXPECT_NEAR(s.delta, expected, 1e-9) << s.t;
  }
}

// With the rate limit binding: |δ̇| ≤ rate between samples.
TEST(Actuators, LaggedRudderRespectsTheRateLimit) {
  const test::RudderShip ship({35.0 * kDeg, 2.0 * kDeg, 1.0});
  SimulationInput in;
  in.nu0 = Vec3(5.0, 0.0, 0.0);
  in.rudder = InputSchedule{0.0, {{0.0, 30.0 * kDeg}}};
  in.delta0 = 0.0;  // the actual rudder starts amidships, the command is 30° from t = 0
  const SimulationResult r = simulate(ship, in, options(30.0));
  ASSERT_TRUE(r.ok());
  for (std::size_t i = 1; i < r.samples.size(); ++i) {
    const double rate =
        (r.samples[i].delta - r.samples[i - 1].delta) / (r.samples[i].t - r.samples[i - 1].t);
    EXPECT_LE(rate, 2.0 * kDeg * (1 + 1e-9));
  }
  EXPECT_NEAR(r.samples[10].delta, 2.0 * kDeg * r.samples[10].t, 1e-9);  // still rate-limited
}

// One rudder sign for every model: δ > 0 turns to starboard (r > 0).
TEST(Actuators, PositiveRudderTurnsToStarboard) {
  const test::RudderShip ship;
  for (const double sign : {1.0, -1.0}) {
    SimulationInput in;
    in.nu0 = Vec3(5.0, 0.0, 0.0);
    in.rudder = InputSchedule{sign * 10.0 * kDeg, {}};
    in.propeller = InputSchedule{0.0, {}};
    const SimulationResult r = simulate(ship, in, options(60.0));
    ASSERT_TRUE(r.ok());
    EXPECT_GT(sign * r.samples.back().nu(2), 0.0);
    EXPECT_GT(sign * r.samples.back().p(2), 0.0);  // heading increases clockwise (starboard)
  }
}

// A propeller with lag: n = N (1 − e^(−t/T)) from n0 = 0; without lag, n = N at once.
TEST(Actuators, PropellerLagAndDirect) {
  const test::RudderShip lagged({35.0 * kDeg, 1.0, 0.0}, {0.0, 10.0, 4.0});
  SimulationInput in;
  in.nu0 = Vec3(2.0, 0.0, 0.0);
  in.propeller = InputSchedule{3.0, {}};
  in.n0 = 0.0;
  SimulationOptions o = options(10.0);
  o.abs_tol = o.rel_tol = 1e-11;
  const SimulationResult r = simulate(lagged, in, o);
  ASSERT_TRUE(r.ok());
  EXPECT_NEAR(r.samples.back().n, 3.0 * (1.0 - std::exp(-10.0 / 4.0)), 1e-8);
  const test::RudderShip direct;
  const SimulationResult d = simulate(direct, in, o);
  ASSERT_TRUE(d.ok());
  EXPECT_EQ(d.samples[1].n, 3.0);
}

// A rudder schedule for a model without rudder is refused.
TEST(Actuators, RudderForAModelWithoutRudderIsRefused) {
  const Vessel vessel;
  SimulationInput in;
  in.rudder = InputSchedule{0.1, {}};
  EXPECT_THROW((void)simulate(vessel, in, options(10.0)), InvalidInput);
  in.rudder.reset();
  in.propeller = InputSchedule{1.0, {}};
  EXPECT_THROW((void)simulate(vessel, in, options(10.0)), InvalidInput);
}

// The generic path (ModelSystem, 8 states) with the rudder at 0 and no thrust reproduces the
// matrix vessel's path (kinetics.h, 6 states) under the same forces, in a current.
TEST(Actuators, GenericPathEqualsVesselPath) {
  const test::RudderShip ship({35.0 * kDeg, 1.0, 0.0}, {0.0, 10.0, 0.0}, 0.0, 0.0, 0.0);
  SimulationInput in;
  in.nu0 = Vec3(4.5, 0.1, 0.005);
  in.current = Current{0.2, 0.7};
  in.force.initial = Vec3(1e5, 0.0, 0.0);
  in.force.steps = {{50.0, Vec3(1e5, 0.0, 2e6)}};
  for (const auto integrator : {Integrator::kRk4, Integrator::kAdaptive}) {
    const SimulationResult a = simulate(ship.hull(), in, options(100.0, integrator));
    const SimulationResult b = simulate(ship, in, options(100.0, integrator));
    ASSERT_TRUE(a.ok() && b.ok());
    ASSERT_EQ(a.samples.size(), b.samples.size());
    for (std::size_t i = 0; i < a.samples.size(); ++i) {
      EXPECT_LE((a.samples[i].nu - b.samples[i].nu).norm(), 1e-9) << i;
      EXPECT_LE((a.samples[i].p - b.samples[i].p).norm(), 1e-6) << i;
    }
  }
}

// rk4_step (hand-written) equals odeint's runge_kutta4 bit for bit.
TEST(Actuators, HandWrittenRk4EqualsOdeint) {
  const Vessel vessel;
  const Current current{0.1, 0.785};
  auto rng = test::seeded_rng(99);
  for (int trial = 0; trial < 100; ++trial) {
    Vec3 p = test::random_vec3(rng, Vec3(100.0, 100.0, 3.0));
    Vec3 nu = test::random_vec3(rng, Vec3(8.0, 1.0, 0.03));
    const Vec3 force = test::random_vec3(rng, Vec3(1e5, 1e5, 1e7));
    using State = std::array<double, 6>;
    State x{p(0), p(1), p(2), nu(0), nu(1), nu(2)};
    boost::numeric::odeint::runge_kutta4<State> stepper;
    stepper.do_step(
        [&](const State& s, State& d, double) {
          const StateDerivative sd =
              dynamics(vessel, current, Vec3(s[0], s[1], s[2]), Vec3(s[3], s[4], s[5]), force);
          d = {sd.p_dot(0), sd.p_dot(1), sd.p_dot(2), sd.nu_dot(0), sd.nu_dot(1), sd.nu_dot(2)};
        },
        x, 0.0, 0.05);
    rk4_step(vessel, current, force, 0.05, p, nu);
    for (int i = 0; i < 3; ++i) {
      EXPECT_EQ(p(i), x[static_cast<std::size_t>(i)]) << trial;
      EXPECT_EQ(nu(i), x[static_cast<std::size_t>(3 + i)]) << trial;
    }
  }
}

}  // namespace
}  // namespace shipstab
