// Randomized property tests of the core model over random physical vessels and states (seeded
// loops, std::mt19937_64 with the seed printed by test::seeded_rng): energy identities of the
// kinetics, Coriolis skew-symmetry, energy conservation of the undamped simulation, and the exact
// write/read round trip of vessel files.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <string>

#include "shipstab/kinetics.h"
#include "shipstab/simulation.h"
#include "shipstab/vessel_io.h"
#include "test_util.h"

namespace shipstab {
namespace {

constexpr int kTrials = 300;

// Typical magnitudes of a state of a ship of length L: speeds O(5 m/s), yaw rate O(U/L).
Vec3 random_nu(std::mt19937_64& rng, double length) {
  return test::random_vec3(rng, Vec3(8.0, 3.0, 8.0 / length));
}

double length_of(const Vessel& vessel) {
  // L from the yaw radius of gyration of the idealized ship family, l = L/4 (good to a factor).
  return 4.0 * std::sqrt(vessel.rigid_body_mass()(2, 2) / vessel.mass());
}

VesselSpec random_idealized(std::mt19937_64& rng) {
  VesselSpec spec = samples::idealized_ship(test::uniform(rng, 1.0, 1e4));
  auto& in = std::get<IdealizedShipInputs>(spec.inputs);
  in.breadth_ratio = test::uniform(rng, 0.05, 0.3);
  in.draft_ratio = test::uniform(rng, 0.02, 0.1);
  in.a11_ratio = test::uniform(rng, 0.0, 0.2);
  in.a22_ratio = test::uniform(rng, 0.0, 1.5);
  if (test::uniform(rng, 0, 1) < 0.5) in.a33_ratio = test::uniform(rng, 0.0, 1.0);
  in.cdx = test::uniform(rng, 0.1, 1.0);
  in.cdy = test::uniform(rng, 0.1, 2.0);
  spec.drag_law = test::uniform(rng, 0, 1) < 0.5 ? DragLaw::kComponentwise : DragLaw::kIsotropic;
  return spec;
}

// νᵀ C(ν) ν = 0 for C_RB(ν) (eq. 16) and ν_rᵀ C_A(ν_r) ν_r = 0 (eq. 18), for every symmetric mass
// (the momentum parametrisation C = [[0,0,−h_v],[0,0,h_u],[h_v,−h_u,0]] is skew-symmetric). The
// tolerance is relative to |ν| |C(ν) ν|-sized products: ‖C‖‖ν‖².
TEST(Property, CoriolisMatricesAreSkewAndDoNoWork) {
  auto rng = test::seeded_rng(20260101);
  for (int k = 0; k < kTrials; ++k) {
    const Vessel vessel(test::random_general_vessel(rng));
    const Vec3 nu = random_nu(rng, length_of(vessel));
    const Mat3 c_rb = rigid_body_coriolis(vessel, nu);
    const Mat3 c_a = added_mass_coriolis(vessel, nu);
    const double scale_rb = c_rb.norm() * nu.squaredNorm();
    const double scale_a = c_a.norm() * nu.squaredNorm();
    EXPECT_LE(std::abs(nu.dot(c_rb * nu)), 1e-14 * scale_rb) << "trial " << k;
    EXPECT_LE(std::abs(nu.dot(c_a * nu)), 1e-14 * scale_a) << "trial " << k;
    EXPECT_LE((c_rb + c_rb.transpose()).norm(), 1e-15 * c_rb.norm()) << "trial " << k;
    EXPECT_LE((c_a + c_a.transpose()).norm(), 1e-15 * c_a.norm()) << "trial " << k;
  }
}

// Without current: T = ½ νᵀ M ν, so dT/dt = νᵀ M ν̇ = νᵀ (F − D(ν)ν − C(ν)ν) = νᵀF − νᵀD(ν)ν
// by eq. (9) and the skew-symmetry of C. Checked as an algebraic identity of acceleration() and
// against a central difference of kinetic_energy() along ν̇.
TEST(Property, PowerBalanceWithoutCurrent) {
  auto rng = test::seeded_rng(20260102);
  const Current still{};
  for (int k = 0; k < kTrials; ++k) {
    const Vessel vessel(k % 2 ? test::random_general_vessel(rng) : random_idealized(rng));
    const double length = length_of(vessel);
    const Vec3 nu = random_nu(rng, length);
    const double psi = test::uniform(rng, -3.0, 3.0);
    const Vec3 force = test::random_vec3(rng, Vec3(1.0, 1.0, length)) * vessel.mass() * 0.01;
    const Vec3 nu_dot = acceleration(vessel, still, psi, nu, force);
    const double power = nu.dot(vessel.mass_matrix() * nu_dot);
    const Vec3 d_nu = damping_force(vessel, nu);
    const double expected = nu.dot(force) - nu.dot(d_nu);
    const double scale = std::abs(nu.dot(force)) + std::abs(nu.dot(d_nu)) +
                         std::abs(nu.dot(rigid_body_coriolis(vessel, nu) * nu)) +
                         nu.cwiseAbs().dot((vessel.mass_matrix() * nu_dot).cwiseAbs());
    EXPECT_NEAR(power, expected, 1e-12 * scale) << "trial " << k;
    // Dissipation: νᵀ D(ν) ν ≥ 0 for the random vessels (diagonally dominant couplings).
    EXPECT_GE(nu.dot(d_nu), -1e-12 * nu.cwiseAbs().dot(d_nu.cwiseAbs())) << "trial " << k;

    const double h = 1e-6;
    const double fd = (kinetic_energy(vessel, still, psi, nu + h * nu_dot) -
                       kinetic_energy(vessel, still, psi, nu - h * nu_dot)) /
                      (2 * h);
    EXPECT_NEAR(fd, expected, 1e-6 * scale + 1e-9 * kinetic_energy(vessel, still, psi, nu))
        << "trial " << k;
  }
}

// With a current, E = ½ νᵀ M_RB ν + ½ ν_rᵀ M_A ν_r (kinetic_energy()). Along the motion
//   dE/dt = νᵀ M_RB ν̇ + ν_rᵀ M_A ν̇_r.
// Write ν = ν_r + ν_c in the first term and use eq. (8), M_RB ν̇ + M_A ν̇_r = F − C_RB(ν)ν −
// C_A(ν_r)ν_r − D(ν_r)ν_r:
//   dE/dt = ν_rᵀ(F − C_RB(ν)ν − C_A(ν_r)ν_r − D ν_r) + ν_cᵀ M_RB ν̇.
// ν_rᵀ C_A(ν_r) ν_r = 0, and ν_rᵀ C_RB(ν) ν = (ν − ν_c)ᵀ C_RB(ν) ν = −ν_cᵀ C_RB(ν) ν, so
//   dE/dt = ν_rᵀ (F − D(ν_r) ν_r) + ν_cᵀ (M_RB ν̇ + C_RB(ν) ν).
// E depends on ψ through ν_c(ψ), so the check is a central difference of E along the state
// derivative (ψ̇ = r, ν̇ from eq. 9) — independent of the algebra above.
TEST(Property, PowerBalanceWithCurrent) {
  auto rng = test::seeded_rng(20260103);
  for (int k = 0; k < kTrials; ++k) {
    const Vessel vessel(k % 2 ? test::random_general_vessel(rng) : random_idealized(rng));
    const double length = length_of(vessel);
    const Vec3 nu = random_nu(rng, length);
    const Vec3 p(test::uniform(rng, -100, 100), test::uniform(rng, -100, 100),
                 test::uniform(rng, -3.0, 3.0));
    const Current current{test::uniform(rng, 0.0, 3.0), test::uniform(rng, -3.0, 3.0)};
    const Vec3 force = test::random_vec3(rng, Vec3(1.0, 1.0, length)) * vessel.mass() * 0.01;
    const StateDerivative xd = dynamics(vessel, current, p, nu, force);
    const Vec3 nu_c = current_velocity(current, p(2));
    const Vec3 nu_r = nu - nu_c;
    const Vec3 d_nu_r = damping_force(vessel, nu_r);
    const Vec3 inertial =
        vessel.rigid_body_mass() * xd.nu_dot + rigid_body_coriolis(vessel, nu) * nu;
    const double expected = nu_r.dot(force - d_nu_r) + nu_c.dot(inertial);
    const double scale = nu_r.cwiseAbs().dot(force.cwiseAbs() + d_nu_r.cwiseAbs()) +
                         nu_c.cwiseAbs().dot(inertial.cwiseAbs()) +
                         nu.cwiseAbs().dot((vessel.mass_matrix() * xd.nu_dot).cwiseAbs());

    const double h = 1e-6;
    const double e_plus =
        kinetic_energy(vessel, current, p(2) + h * xd.p_dot(2), nu + h * xd.nu_dot);
    const double e_minus =
        kinetic_energy(vessel, current, p(2) - h * xd.p_dot(2), nu - h * xd.nu_dot);
    const double fd = (e_plus - e_minus) / (2 * h);
    EXPECT_NEAR(fd, expected, 1e-6 * scale + 1e-9 * std::abs(e_plus)) << "trial " << k;
  }
}

// An undamped vessel without force and current conserves T = ½ νᵀ M ν exactly (dT/dt = 0 above);
// the adaptive integrator keeps it to its tolerance. Also U is not conserved in general (added
// mass a11 ≠ a22 exchanges energy between surge/sway and yaw), but T is.
TEST(Property, UndampedSimulationConservesEnergy) {
  auto rng = test::seeded_rng(20260104);
  for (int k = 0; k < 20; ++k) {
    GeneralVesselInputs g = std::get<GeneralVesselInputs>(test::random_general_vessel(rng).inputs);
    g.d11 = g.d12 = g.d13 = g.d21 = g.d22 = g.d23 = g.d31 = g.d32 = g.d33 = 0.0;
    g.d11q = g.d22q = g.d33q = g.d11c = g.d22c = g.d33c = 0.0;
    VesselSpec spec;
    spec.inputs = g;
    const Vessel vessel(spec);
    SimulationInput input;
    input.nu0 = random_nu(rng, length_of(vessel));
    SimulationOptions options;
    options.duration = 50.0;
    options.output_interval = 5.0;
    options.abs_tol = 1e-12;
    options.rel_tol = 1e-12;
    const SimulationResult result = simulate(vessel, input, options);
    ASSERT_TRUE(result.ok()) << result.brief_report();
    const double t0 = kinetic_energy(vessel, {}, 0.0, input.nu0);
    for (const Sample& s : result.samples)
      EXPECT_NEAR(kinetic_energy(vessel, {}, s.p(2), s.nu), t0, 1e-8 * t0)
          << "trial " << k << " t=" << s.t;
  }
}

bool bit_equal(double a, double b) {
  return std::memcmp(&a, &b, sizeof a) == 0;
}

void expect_same_spec(const VesselSpec& a, const VesselSpec& b, int trial) {
  EXPECT_EQ(a.name, b.name) << trial;
  EXPECT_EQ(a.source, b.source) << trial;
  EXPECT_EQ(a.drag_law, b.drag_law) << trial;
  ASSERT_EQ(a.is_idealized(), b.is_idealized()) << trial;
  if (a.is_idealized()) {
    EXPECT_EQ(std::get<IdealizedShipInputs>(a.inputs).a33_ratio.has_value(),
              std::get<IdealizedShipInputs>(b.inputs).a33_ratio.has_value())
        << trial;
  }
  for (const auto& key : parameter_names(a))
    EXPECT_TRUE(bit_equal(get_parameter(a, key), get_parameter(b, key)))
        << "trial " << trial << " key " << key << ": " << get_parameter(a, key) << " vs "
        << get_parameter(b, key);
}

// parse_vessel(vessel_to_toml(s)) == s bit for bit (vessel_io.h), for random numbers (full
// 53-bit mantissas) and awkward strings (quotes, backslashes, newlines, tabs, non-ASCII).
TEST(Property, VesselFileRoundTripIsExact) {
  auto rng = test::seeded_rng(20260105);
  const char* names[] = {"plain", "quote \" and back\\slash", "two\nlines\ttab", "ø ship — ψ",
                         "",      "#not a comment",           "'single'"};
  for (int k = 0; k < kTrials; ++k) {
    VesselSpec spec = k % 2 ? test::random_general_vessel(rng) : random_idealized(rng);
    spec.name = names[k % std::size(names)];
    spec.source = names[(k + 3) % std::size(names)];
    const std::string text = vessel_to_toml(spec);
    const VesselSpec back = parse_vessel(text, "roundtrip.toml");
    expect_same_spec(spec, back, k);
    // Idempotent: writing the parsed spec gives the same text.
    EXPECT_EQ(vessel_to_toml(back), text) << "trial " << k;
  }
}

}  // namespace
}  // namespace shipstab
