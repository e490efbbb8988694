// Extreme but valid inputs of the core model, and non-finite inputs refused at the API boundary.
#include <gtest/gtest.h>

#include <Eigen/LU>

#include <cmath>
#include <limits>
#include <numbers>

#include "shipstab/kinetics.h"
#include "shipstab/simulation.h"
#include "shipstab/vessel_io.h"

namespace shipstab {
namespace {

constexpr double kNan = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

bool all_finite(const SimulationResult& r) {
  for (const Sample& s : r.samples)
    if (!s.p.allFinite() || !s.nu.allFinite() || !std::isfinite(s.t)) return false;
  return true;
}

// Station keeping (u = 0, no force, no current): nu = 0 is an equilibrium, the simulation stays
// exactly at rest, and a small constant force gives ν̇(0) = M⁻¹ F (eq. 9 with ν = 0: every
// Coriolis and damping term vanishes).
TEST(Extreme, StationKeepingAtRest) {
  const Vessel vessel;
  SimulationInput input;
  SimulationOptions options;
  options.duration = 20.0;
  const SimulationResult rest = simulate(vessel, input, options);
  ASSERT_TRUE(rest.ok()) << rest.brief_report();
  for (const Sample& s : rest.samples) {
    EXPECT_EQ(s.p, Vec3::Zero());
    EXPECT_EQ(s.nu, Vec3::Zero());
  }
  const Vec3 force(1e4, -2e4, 3e6);
  const Vec3 nu_dot = acceleration(vessel, {}, 0.0, Vec3::Zero(), force);
  const Vec3 expected = vessel.mass_matrix().inverse() * force;
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(nu_dot(i), expected(i), 1e-14 * expected.norm());
  input.force.initial = force;
  const SimulationResult pushed = simulate(vessel, input, options);
  ASSERT_TRUE(pushed.ok()) << pushed.brief_report();
  EXPECT_TRUE(all_finite(pushed));
  // First-order growth: after a short time ν ≈ M⁻¹ F t (t = 1 s is early: d11/m11 ≈ 0.014 1/s).
  EXPECT_NEAR(pushed.samples[1].nu(0), expected(0) * 1.0, 0.05 * std::abs(expected(0)));
}

// Very large (L = 1e4 m) and small (L = 1 m) ships build and simulate; m = L B D ρ = L³/200·1e3.
TEST(Extreme, VeryLargeAndSmallShips) {
  for (const double length : {1.0, 1e4}) {
    const Vessel vessel(samples::idealized_ship(length));
    EXPECT_NEAR(vessel.mass(), length * length * length / 200.0 * 1e3, 1e-12 * vessel.mass());
    SimulationInput input;
    input.nu0 = Vec3(0.5 * std::sqrt(length), 0.01, 0.001 / length);
    SimulationOptions options;
    options.duration = 50.0;
    const SimulationResult r = simulate(vessel, input, options);
    ASSERT_TRUE(r.ok()) << "L=" << length << ": " << r.brief_report();
    EXPECT_TRUE(all_finite(r));
    // The round trip keeps the extreme length exactly.
    const VesselSpec back = parse_vessel(vessel_to_toml(vessel.spec()), "x.toml");
    EXPECT_EQ(get_parameter(back, "length"), length);
  }
}

// A current (5 m/s) faster than the ship (1 m/s): with no force the only forces act on ν_r, so
// the ship is carried until ν_r → 0: its inertial velocity R(ψ)ν tends to the current's
// (U_c cos β_c, U_c sin β_c) and the yaw rate to 0. Every sample is finite.
TEST(Extreme, CurrentFasterThanTheShip) {
  const Vessel vessel;
  SimulationInput input;
  input.nu0 = Vec3(1.0, 0.0, 0.0);
  input.current = Current{5.0, 2.0};
  SimulationOptions options;
  options.duration = 3000.0;
  options.output_interval = 10.0;
  const SimulationResult r = simulate(vessel, input, options);
  ASSERT_TRUE(r.ok()) << r.brief_report();
  ASSERT_TRUE(all_finite(r));
  const Sample& last = r.samples.back();
  const Vec3 nu_c = current_velocity(input.current, last.p(2));
  const Vec3 nu_r = last.nu - nu_c;
  EXPECT_LT(nu_r.head<2>().norm(), 1e-3) << nu_r.transpose();
  const Vec3 p_dot = rotation(last.p(2)) * last.nu;
  EXPECT_NEAR(p_dot(0), 5.0 * std::cos(2.0), 1e-3);
  EXPECT_NEAR(p_dot(1), 5.0 * std::sin(2.0), 1e-3);
  EXPECT_NEAR(last.nu(2), 0.0, 1e-5);
  // The relative velocity of eq. (5): |ν_c| = U_c in every sample.
  for (const Sample& s : r.samples)
    EXPECT_NEAR(current_velocity(input.current, s.p(2)).norm(), 5.0, 1e-12);
  // At t = 0 the relative surge speed is u − U_c cos(β_c − ψ) = 1 − 5 cos 2 (ψ = 0).
  const Vec3 nu_r0 = r.samples.front().nu - current_velocity(input.current, 0.0);
  EXPECT_DOUBLE_EQ(nu_r0(0), 1.0 - 5.0 * std::cos(2.0));
  EXPECT_DOUBLE_EQ(nu_r0(1), 0.0 - 5.0 * std::sin(2.0));
}

// An absurd force (1e300 N): the state overflows; the result is a failure status (not success)
// with a message, and the samples kept up to the failure are finite (no garbage).
TEST(Extreme, AbsurdForceFailsWithStatus) {
  const Vessel vessel;
  for (const Integrator integrator : {Integrator::kRk4, Integrator::kAdaptive}) {
    SimulationInput input;
    input.force.initial = Vec3(1e300, 1e300, 1e300);
    SimulationOptions options;
    options.integrator = integrator;
    options.duration = 100.0;
    options.max_steps = 100000;
    const SimulationResult r = simulate(vessel, input, options);
    EXPECT_FALSE(r.ok()) << to_string(integrator) << ": " << r.brief_report();
    EXPECT_FALSE(r.message.empty());
    EXPECT_TRUE(all_finite(r)) << to_string(integrator);
    EXPECT_LT(r.final_time, options.duration);
  }
}

// Non-finite states, forces and parameters are refused with InvalidInput at the boundary.
TEST(Extreme, NonFiniteInputsAreRefused) {
  const Vessel vessel;
  SimulationOptions options;
  options.duration = 1.0;
  for (const double bad : {kNan, kInf, -kInf}) {
    SimulationInput a;
    a.nu0 = Vec3(1.0, bad, 0.0);
    EXPECT_THROW(simulate(vessel, a, options), InvalidInput);
    SimulationInput b;
    b.p0 = Vec3(0.0, 0.0, bad);
    EXPECT_THROW(simulate(vessel, b, options), InvalidInput);
    SimulationInput c;
    c.force.initial = Vec3(bad, 0.0, 0.0);
    EXPECT_THROW(simulate(vessel, c, options), InvalidInput);
    SimulationInput d;
    d.force.steps.push_back({0.5, Vec3(0.0, 0.0, bad)});
    EXPECT_THROW(simulate(vessel, d, options), InvalidInput);
    SimulationInput e;
    e.current = Current{bad, 0.0};
    EXPECT_THROW(simulate(vessel, e, options), InvalidInput);
    SimulationInput f;
    f.current = Current{1.0, bad};
    EXPECT_THROW(simulate(vessel, f, options), InvalidInput);
    SimulationOptions o = options;
    o.duration = bad;
    EXPECT_THROW(simulate(vessel, SimulationInput{}, o), InvalidInput);

    VesselSpec spec = samples::idealized_ship();
    set_parameter(spec, "length", bad);
    EXPECT_THROW(Vessel{spec}, InvalidInput);
    VesselSpec general = samples::coupled_ship();
    set_parameter(general, "damping.d23", bad);
    EXPECT_THROW(Vessel{general}, InvalidInput);
  }
  VesselSpec spec = samples::idealized_ship();
  EXPECT_THROW(apply_override(spec, "length=nan"), InvalidInput);
  EXPECT_THROW(apply_override(spec, "length=inf"), InvalidInput);
  EXPECT_THROW(apply_override(spec, "length=1e999"), InvalidInput);
  EXPECT_EQ(get_parameter(spec, "length"), 100.0);  // unchanged by the refused overrides
  EXPECT_THROW(require_finite(Vec3(0, kNan, 0), "nu"), InvalidInput);
}

// Negative and zero step sizes are invalid options, not an endless loop.
TEST(Extreme, NonPositiveStepsAreInvalidOptions) {
  std::string why;
  for (const double bad : {0.0, -1.0}) {
    SimulationOptions o;
    o.dt = bad;
    EXPECT_FALSE(o.is_valid(&why));
    EXPECT_FALSE(why.empty());
    EXPECT_THROW(simulate(Vessel{}, SimulationInput{}, o), InvalidInput);
    SimulationOptions d;
    d.duration = bad;
    EXPECT_FALSE(d.is_valid(&why));
    SimulationOptions i;
    i.output_interval = bad;
    EXPECT_FALSE(i.is_valid(&why));
  }
}

}  // namespace
}  // namespace shipstab
