// Kinetics, technical note §3, eq. (8)–(19), and the general matrix form.
#include "shipstab/kinetics.h"

#include <gtest/gtest.h>

#include <numbers>

#include "shipstab/simulation.h"
#include "test_util.h"

namespace shipstab {
namespace {

constexpr double kPi = std::numbers::pi;

// eq. (9) for the idealized ship written out literally from the note, as an independent check:
// C_rb from the first form of eq. (16), C_a from eq. (18), D from §3.2, ν̇_c from eq. (6).
Vec3 note_eq9(const IdealizedShipDerived& d, const Current& c, double psi, const Vec3& nu,
              const Vec3& F) {
  const double m = d.mass, a11 = d.a11, a22 = d.a22, a33 = d.a33, Iz = d.iz;
  const Vec3 nu_c(c.speed * std::cos(c.direction - psi), c.speed * std::sin(c.direction - psi), 0);
  const Vec3 nu_c_dot =
      c.speed * Vec3(std::sin(c.direction - psi), -std::cos(c.direction - psi), 0) * nu(2);
  const Vec3 nr = nu - nu_c;
  Mat3 C_rb, C_a, D;
  C_rb << 0, 0, -m * nu(1), 0, 0, m * nu(0), 0, 0, 0;
  C_a << 0, 0, -a22 * nr(1), 0, 0, a11 * nr(0), a22 * nr(1), -a11 * nr(0), 0;
  D << d.d11 + d.d11q * std::abs(nr(0)), 0, 0, 0, d.d22 + d.d22q * std::abs(nr(1)), 0, 0, 0,
      d.d33 + d.d33q * std::abs(nr(2));
  const Vec3 M(m + a11, m + a22, Iz + a33);
  const Vec3 Ma(a11, a22, a33);
  return (F - D * nr - C_rb * nu - C_a * nr + Ma.cwiseProduct(nu_c_dot)).cwiseQuotient(M);
}

TEST(Kinetics, IdealizedShipMatchesTheNotesEquation9) {
  const VesselSpec spec = samples::idealized_ship();
  const Vessel vessel(spec);
  const auto d = derive(std::get<IdealizedShipInputs>(spec.inputs));
  auto rng = test::seeded_rng(21);
  for (int i = 0; i < 200; ++i) {
    const Current c{test::uniform(rng, 0, 1.5), test::uniform(rng, -kPi, kPi)};
    const double psi = test::uniform(rng, -kPi, kPi);
    const Vec3 nu = test::random_vec3(rng, Vec3(8, 3, 0.05));
    const Vec3 F = test::random_vec3(rng, Vec3(1e6, 1e6, 1e8));
    const Vec3 expected = note_eq9(d, c, psi, nu, F);
    const Vec3 got = acceleration(vessel, c, psi, nu, F);
    EXPECT_TRUE((got - expected).norm() <= 1e-12 * (1 + expected.norm()))
        << got.transpose() << " vs " << expected.transpose();
  }
}

TEST(Kinetics, CoriolisFormsReduceToEquations16And18) {
  const Vessel vessel;
  const double m = vessel.mass(), a11 = vessel.added_mass()(0, 0), a22 = vessel.added_mass()(1, 1);
  const Vec3 nu(5.0, -0.4, 0.02);
  // eq. (16): C_rb ν = [−m v r, m u r, 0]
  const Vec3 crb = rigid_body_coriolis(vessel, nu) * nu;
  EXPECT_NEAR(crb(0), -m * nu(1) * nu(2), 1e-9);
  EXPECT_NEAR(crb(1), m * nu(0) * nu(2), 1e-9);
  EXPECT_NEAR(crb(2), 0.0, 1e-9);
  // eq. (18)–(19): C_a ν_r = [−a22 v_r r, a11 u_r r, (a22 − a11) u_r v_r], Munk moment
  // (a22 − a11) u_r v_r = ½ (a22 − a11) U_r² sin 2β_r.
  const Vec3 ca = added_mass_coriolis(vessel, nu) * nu;
  EXPECT_NEAR(ca(0), -a22 * nu(1) * nu(2), 1e-9);
  EXPECT_NEAR(ca(1), a11 * nu(0) * nu(2), 1e-9);
  EXPECT_NEAR(ca(2), (a22 - a11) * nu(0) * nu(1), 1e-6);
  const double Ur = relative_speed(nu), beta_r = *relative_drift_angle(nu);
  EXPECT_NEAR(ca(2), 0.5 * (a22 - a11) * Ur * Ur * std::sin(2 * beta_r), 1e-6);
}

TEST(Kinetics, GeneralCoriolisMatchesFossen3Dof) {
  // Fossen (2011) eq. (6.99)–(6.100) for x_g ≠ 0 and Y_ṙ = N_v̇ = −a23 (a12 = a13 = 0):
  //   C_RB = [[0, 0, −m(x_g r + v)], [0, 0, m u], [m(x_g r + v), −m u, 0]]
  //   C_A  = [[0, 0, −(a22 v_r + a23 r)], [0, 0, a11 u_r], [a22 v_r + a23 r, −a11 u_r, 0]]
  const Vessel vessel(samples::coupled_ship());
  const auto& g = std::get<GeneralVesselInputs>(vessel.spec().inputs);
  const Vec3 nu(4.0, 0.3, -0.02);
  Mat3 crb, ca;
  crb << 0, 0, -g.mass * (g.xg * nu(2) + nu(1)), 0, 0, g.mass * nu(0),
      g.mass * (g.xg * nu(2) + nu(1)), -g.mass * nu(0), 0;
  ca << 0, 0, -(g.a22 * nu(1) + g.a23 * nu(2)), 0, 0, g.a11 * nu(0), g.a22 * nu(1) + g.a23 * nu(2),
      -g.a11 * nu(0), 0;
  EXPECT_TRUE(rigid_body_coriolis(vessel, nu).isApprox(crb, 1e-14));
  EXPECT_TRUE(added_mass_coriolis(vessel, nu).isApprox(ca, 1e-14));
}

TEST(Kinetics, CoriolisIsSkewAndDoesNoWorkForRandomGeneralVessels) {
  auto rng = test::seeded_rng(22);
  for (int i = 0; i < 300; ++i) {
    const Vessel vessel(test::random_general_vessel(rng));
    const Vec3 nu = test::random_vec3(rng, Vec3(10, 4, 0.2));
    for (const Mat3& C : {rigid_body_coriolis(vessel, nu), added_mass_coriolis(vessel, nu)}) {
      EXPECT_TRUE((C + C.transpose()).isZero(0.0));
      const double scale = C.norm() * nu.squaredNorm();
      EXPECT_LE(std::abs(nu.dot(C * nu)), 1e-14 * scale);
    }
  }
}

TEST(Kinetics, Equation9SolvesEquation8WithCurrent) {
  // Substitute ν̇ from eq. (9) into eq. (8) with ν̇_r = ν̇ − ν̇_c; the residual must vanish.
  auto rng = test::seeded_rng(23);
  for (int i = 0; i < 200; ++i) {
    const Vessel vessel(test::random_general_vessel(rng));
    const Current c{test::uniform(rng, 0, 2), test::uniform(rng, -kPi, kPi)};
    const double psi = test::uniform(rng, -kPi, kPi);
    const Vec3 nu = test::random_vec3(rng, Vec3(8, 3, 0.1));
    const Vec3 F = test::random_vec3(rng, Vec3(1e6, 1e6, 1e8));
    const Vec3 nu_dot = acceleration(vessel, c, psi, nu, F);
    const Vec3 nu_r = nu - current_velocity(c, psi);
    const Vec3 nu_r_dot = nu_dot - current_acceleration(c, psi, nu(2));
    const Vec3 residual = vessel.rigid_body_mass() * nu_dot + vessel.added_mass() * nu_r_dot +
                          rigid_body_coriolis(vessel, nu) * nu +
                          added_mass_coriolis(vessel, nu_r) * nu_r +
                          damping_matrix(vessel, nu_r) * nu_r - F;
    const double scale = F.norm() + (vessel.mass_matrix() * nu_dot).norm() +
                         damping_force(vessel, nu_r).norm() + 1.0;
    EXPECT_LE(residual.norm(), 1e-12 * scale);
  }
}

TEST(Kinetics, DragLaws) {
  VesselSpec spec = samples::idealized_ship();
  const Vessel comp(spec);
  spec.drag_law = DragLaw::kIsotropic;
  const Vessel iso(spec);
  const Vec3 nu_r(3.0, -4.0, 0.01);
  const Vec3 dq = comp.quadratic_damping();
  const Vec3 lin = comp.linear_damping() * nu_r;
  // componentwise: d11q|u_r|u_r, d22q|v_r|v_r; isotropic: d11q U_r u_r, d22q U_r v_r (U_r = 5)
  const Vec3 fc = damping_force(comp, nu_r) - lin;
  const Vec3 fi = damping_force(iso, nu_r) - lin;
  EXPECT_NEAR(fc(0), dq(0) * 3.0 * 3.0, 1e-9);
  EXPECT_NEAR(fc(1), -dq(1) * 4.0 * 4.0, 1e-6);
  EXPECT_NEAR(fi(0), dq(0) * 5.0 * 3.0, 1e-9);
  EXPECT_NEAR(fi(1), -dq(1) * 5.0 * 4.0, 1e-6);
  EXPECT_NEAR(fc(2), dq(2) * 0.01 * 0.01, 1e-6);
  EXPECT_NEAR(fi(2), fc(2), 1e-9);
  EXPECT_TRUE(damping_force(iso, nu_r).isApprox(damping_matrix(iso, nu_r) * nu_r, 1e-14));
}

TEST(Kinetics, GeneralModelWithDiagonalMatricesEqualsIdealized) {
  const VesselSpec ideal = samples::idealized_ship(80.0);
  VesselSpec general;
  general.inputs = to_general(ideal);
  const Vessel a(ideal), b(general);
  auto rng = test::seeded_rng(24);
  for (int i = 0; i < 100; ++i) {
    const Current c{test::uniform(rng, 0, 1), test::uniform(rng, -kPi, kPi)};
    const Vec3 p = test::random_vec3(rng, Vec3(100, 100, kPi));
    const Vec3 nu = test::random_vec3(rng, Vec3(8, 3, 0.1));
    const Vec3 F = test::random_vec3(rng, Vec3(1e6, 1e6, 1e8));
    const auto da = dynamics(a, c, p, nu, F), db = dynamics(b, c, p, nu, F);
    EXPECT_TRUE(da.nu_dot.isApprox(db.nu_dot, 1e-14));
    EXPECT_TRUE(da.p_dot.isApprox(db.p_dot, 1e-14));
  }
}

TEST(Kinetics, RigidBodyAloneConservesSpeed) {
  // eq. (14)–(15): with no added mass, damping or force, u̇ = v r, v̇ = −u r and U̇ = 0.
  GeneralVesselInputs g{};
  g.mass = 5e6;
  g.iz = 5e6 * 625.0;
  VesselSpec spec;
  spec.inputs = g;
  const Vessel vessel(spec);
  auto rng = test::seeded_rng(25);
  for (int i = 0; i < 100; ++i) {
    const Vec3 nu = test::random_vec3(rng, Vec3(8, 3, 0.1));
    const Vec3 a = acceleration(vessel, {}, 0.0, nu, Vec3::Zero());
    EXPECT_NEAR(a(0), nu(1) * nu(2), 1e-15);
    EXPECT_NEAR(a(1), -nu(0) * nu(2), 1e-15);
    EXPECT_NEAR(a(2), 0.0, 1e-15);
    EXPECT_NEAR(nu(0) * a(0) + nu(1) * a(1), 0.0, 1e-14);
  }
  // Along a simulated trajectory U stays constant.
  SimulationInput in;
  in.nu0 = Vec3(5.0, 1.0, 0.05);
  SimulationOptions opt;
  opt.duration = 300;
  opt.abs_tol = opt.rel_tol = 1e-11;
  const auto res = simulate(vessel, in, opt);
  ASSERT_TRUE(res.ok()) << res.brief_report();
  for (const auto& s : res.samples) EXPECT_NEAR(speed(s.nu), speed(in.nu0), 1e-8);
}

TEST(Kinetics, EnergyNeverGrowsWithDampingAndNoInput) {
  // dT/dt = νᵀ M ν̇ = −νᵀ D(ν) ν ≤ 0 without current or force (C does no work).
  auto rng = test::seeded_rng(26);
  for (int i = 0; i < 200; ++i) {
    const Vessel vessel(test::random_general_vessel(rng));
    const Vec3 nu = test::random_vec3(rng, Vec3(8, 3, 0.1));
    const Vec3 a = acceleration(vessel, {}, 0.0, nu, Vec3::Zero());
    const double power = nu.dot(vessel.mass_matrix() * a);
    EXPECT_NEAR(power, -nu.dot(damping_force(vessel, nu)), 1e-9 * std::abs(power) + 1e-9);
    EXPECT_LE(power, 0.0);
  }
  const Vessel vessel(samples::coupled_ship());
  SimulationInput in;
  in.nu0 = Vec3(6.0, -1.0, 0.03);
  SimulationOptions opt;
  opt.duration = 200;
  const auto res = simulate(vessel, in, opt);
  ASSERT_TRUE(res.ok());
  double previous = kinetic_energy(vessel, {}, 0.0, in.nu0);
  for (const auto& s : res.samples) {
    const double e = kinetic_energy(vessel, {}, s.p(2), s.nu);
    EXPECT_LE(e, previous * (1 + 1e-12));
    previous = e;
  }
  EXPECT_LT(previous, 0.5 * kinetic_energy(vessel, {}, 0.0, in.nu0));
}

TEST(Kinetics, NoDampingConservesKineticEnergy) {
  // With a11 ≠ a22 the Munk moment trades energy between sway-yaw and surge; the total is constant.
  GeneralVesselInputs g = to_general(samples::idealized_ship());
  g.d11 = g.d22 = g.d33 = g.d11q = g.d22q = g.d33q = 0.0;
  VesselSpec spec;
  spec.inputs = g;
  const Vessel vessel(spec);
  SimulationInput in;
  in.nu0 = Vec3(6.0, 0.5, 0.01);
  SimulationOptions opt;
  opt.duration = 500;
  opt.abs_tol = opt.rel_tol = 1e-11;
  const auto res = simulate(vessel, in, opt);
  ASSERT_TRUE(res.ok());
  const double e0 = kinetic_energy(vessel, {}, 0.0, in.nu0);
  double max_speed_change = 0;
  for (const auto& s : res.samples) {
    EXPECT_NEAR(kinetic_energy(vessel, {}, s.p(2), s.nu), e0, 1e-8 * e0);
    max_speed_change = std::max(max_speed_change, std::abs(speed(s.nu) - speed(in.nu0)));
  }
  EXPECT_GT(max_speed_change, 1e-3);  // energy moves between modes, so U itself is not conserved
}

}  // namespace
}  // namespace shipstab
