// form = "mmg" on the KVLCC2 of Yasukawa & Yoshimura (2015): loading, the forces of the paper's
// formulas at one point, the sign convention, mirror symmetry of the symmetrized model, the
// kinks at β = 0 and Froude scaling between the model-scale and the full-scale file.
#include "shipstab/models/mmg.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "shipstab/model/registry.h"

namespace shipstab {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

std::unique_ptr<Model> load(const char* name) {
  return load_model(std::string(SHIPSTAB_SOURCE_DIR) + "/data/vessels/" + name);
}

TEST(Mmg, Kvlcc2L7Loads) {
  const auto m = load("kvlcc2_l7.toml");
  EXPECT_EQ(m->form(), "mmg");
  EXPECT_EQ(m->input_names(), "delta, n, F_u, F_v, F_r");
  EXPECT_DOUBLE_EQ(m->length(), 7.0);
  EXPECT_EQ(m->current_form(), CurrentForm::kAddedMass);
  const auto& mmg = dynamic_cast<const MmgModel&>(*m);
  const double mass = 1025.0 * 3.27, L = 7.0, d = 0.46, h = 0.5 * 1025.0;
  EXPECT_DOUBLE_EQ(mmg.mass(), mass);
  const Mat3& M = m->mass_matrix();
  EXPECT_DOUBLE_EQ(M(0, 0), mass + 0.022 * h * L * L * d);
  EXPECT_DOUBLE_EQ(M(1, 1), mass + 0.223 * h * L * L * d);
  EXPECT_DOUBLE_EQ(M(1, 2), mass * 0.25);
  EXPECT_NEAR(M(2, 2),
              mass * std::pow(0.25 * L, 2) + mass * 0.25 * 0.25 + 0.011 * h * std::pow(L, 4) * d,
              1e-9 * M(2, 2));
  EXPECT_EQ(M, M.transpose());
  const auto rudder = m->rudder();
  ASSERT_TRUE(rudder);
  EXPECT_DOUBLE_EQ(rudder->max_angle, 35.0 * kDeg);
  EXPECT_DOUBLE_EQ(rudder->max_rate, 15.68 * kDeg);
  EXPECT_EQ(rudder->time_constant, 0.0);
  ASSERT_TRUE(m->propeller());
  EXPECT_EQ(m->propeller()->min_n, 0.0);
  EXPECT_NEAR(dynamic_cast<const MmgModel&>(*load("kvlcc2.toml")).rudder()->max_rate / kDeg, 2.32,
              0.005);
}

// The paper's formulas written out once more at one point of a starboard turn.
TEST(Mmg, ForcesFollowTheStandardMethod) {
  const auto m = load("kvlcc2_l7.toml");
  const double rho = 1025.0, L = 7.0, d = 0.46, Dp = 0.216, mass = rho * 3.27, xg = 0.25;
  const double u = 1.0, v = -0.1, r = 0.05, delta = 20.0 * kDeg, n = 12.0;
  const double U = std::hypot(u, v), beta = std::atan2(-v, u), vp = v / U, rp = r * L / U;
  const double XH =
      -0.022 - 0.040 * vp * vp + 0.002 * vp * rp + 0.011 * rp * rp + 0.771 * std::pow(vp, 4);
  const double YH = -0.315 * vp + 0.083 * rp - 1.607 * std::pow(vp, 3) + 0.379 * vp * vp * rp -
                    0.391 * vp * rp * rp + 0.008 * std::pow(rp, 3);
  const double NH = -0.137 * vp - 0.049 * rp - 0.030 * std::pow(vp, 3) - 0.294 * vp * vp * rp +
                    0.055 * vp * rp * rp - 0.013 * std::pow(rp, 3);
  const double beta_p = beta + 0.48 * rp;
  const double wake =
      0.6 * (1.0 + (1.0 - std::exp(-2.0 * std::abs(beta_p))) * ((beta_p > 0 ? 1.6 : 1.1) - 1.0));
  const double J = u * wake / (n * Dp), KT = 0.2931 - 0.2753 * J - 0.1385 * J * J;
  const double T = rho * n * n * std::pow(Dp, 4) * KT;
  const double eta = Dp / 0.345, kappa = 0.5, eps = 1.09;
  const double uR =
      eps * u * wake *
      std::sqrt(
          eta *
              std::pow(1.0 + kappa * (std::sqrt(1.0 + 8.0 * KT / (std::numbers::pi * J * J)) - 1.0),
                       2) +
          (1.0 - eta));
  const double beta_r = beta + 0.710 * rp;
  const double vR = U * (beta_r > 0 ? 0.640 : 0.395) * beta_r;
  const double alpha = delta - std::atan2(vR, uR);
  const double FN = 0.5 * rho * 0.0539 * (uR * uR + vR * vR) * 2.747 * std::sin(alpha);
  const double mx = 0.022 * 0.5 * rho * L * L * d, my = 0.223 * 0.5 * rho * L * L * d;
  const double q = 0.5 * rho * L * d * U * U;
  const Vec3 expected(
      q * XH + (1 - 0.22) * T - (1 - 0.387) * FN * std::sin(delta) + (mass + my) * v * r +
          xg * mass * r * r,
      q * YH - (1 + 0.312) * FN * std::cos(delta) - (mass + mx) * u * r,
      q * L * NH - (-0.5 + 0.312 * -0.464) * L * FN * std::cos(delta) - xg * mass * u * r);
  InputVec in = m->default_input();
  in(0) = delta;
  in(1) = n;
  const Vec3 nu(u, v, r);
  const Vec3 tau = m->force(nu, nu, in);
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(tau(i), expected(i), 1e-10 * expected.norm()) << i;
}

TEST(Mmg, PositiveRudderTurnsToStarboard) {
  const auto m = load("kvlcc2_l7.toml");
  InputVec in = m->default_input();
  in(1) = 11.85;
  const Vec3 nu(1.179, 0.0, 0.0);
  const double a0 = m->acceleration(Current{}, 0.0, nu, in)(2);
  in(0) = 10.0 * kDeg;
  EXPECT_GT(m->acceleration(Current{}, 0.0, nu, in)(2), a0);
}

// With C2 and γ_R the same on both sides the model is mirror symmetric.
TEST(Mmg, SymmetrizedModelMirrors) {
  auto m = load("kvlcc2_l7.toml");
  m = m->with("propeller.C2_minus", m->get("propeller.C2_plus"));
  m = m->with("rudder.gamma_R_minus", m->get("rudder.gamma_R_plus"));
  const Vec3 nu(1.1, 0.12, -0.03), flip(1.0, -1.0, -1.0);
  InputVec in = m->default_input(), mirrored = in;
  in << 0.2, 11.0, 3.0, 4.0, 5.0;
  mirrored << -0.2, 11.0, 3.0, -4.0, -5.0;
  const Vec3 a = m->force(nu, nu, in);
  const Vec3 b = m->force(nu.cwiseProduct(flip), nu.cwiseProduct(flip), mirrored);
  EXPECT_TRUE(b.isApprox(a.cwiseProduct(flip), 1e-13)) << a.transpose() << "\n" << b.transpose();
}

TEST(Mmg, KinkAtStraightMotion) {
  const auto m = load("kvlcc2_l7.toml");
  InputVec in = m->default_input();
  in(1) = 11.85;
  const Vec3 straight(1.179, 0.0, 0.0);
  EXPECT_TRUE(m->has_kink(straight, straight, in));
  const ForceJacobians plus = m->force_jacobians(straight, straight, in, +1);
  const ForceJacobians minus = m->force_jacobians(straight, straight, in, -1);
  EXPECT_NE(plus.d_nu_r.col(1), minus.d_nu_r.col(1));
  // Each side equals the one-sided difference quotient.
  const double h = 1e-7;
  for (int side : {+1, -1}) {
    // β = atan2(−v, u) > 0 for v < 0: the positive branch is v → 0⁻.
    const Vec3 step(0.0, -side * h, 0.0);
    const Vec3 q =
        (m->force(straight + step, straight + step, in) - m->force(straight, straight, in)) /
        (-side * h);
    const ForceJacobians& j = side > 0 ? plus : minus;
    const Vec3 dv = j.d_nu_r.col(1) + j.d_nu.col(1);
    EXPECT_TRUE(q.isApprox(dv, 1e-5)) << side << ": " << q.transpose() << " vs " << dv.transpose();
  }
  const auto smooth = m->with_text("propeller.wake_law", "constant")
                          ->with("rudder.gamma_R_minus", m->get("rudder.gamma_R_plus"));
  EXPECT_FALSE(smooth->has_kink(straight, straight, in));
}

TEST(Mmg, WakeLawAndErrors) {
  const auto m = load("kvlcc2_l7.toml");
  const auto c = apply_model_override(*m, "propeller.wake_law=constant");
  EXPECT_NE(c->to_toml().find("wake_law = \"constant\""), std::string::npos);
  EXPECT_THROW(apply_model_override(*m, "propeller.wake_law=other"), InvalidInput);
  EXPECT_EQ(apply_model_override(*m, "hull.Y_v=-0.3")->get("hull.Y_v"), -0.3);
  std::string text = m->to_toml();
  text.replace(text.find("R0 = "), 5, "R00 = ");
  try {
    parse_model(text, "k.toml");
    ADD_FAILURE();
  } catch (const InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("k.toml:"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("key 'hull.R00': unknown key (did you mean 'hull.R0'?)"),
              std::string::npos)
        << e.what();
  }
}

// Froude similarity: with λ = L_full / L_model, at speeds scaled by √λ and n by 1/√λ, forces
// scale by λ³ (moments λ⁴) and accelerations are the same (yaw rate and angular acceleration by
// 1/√λ and 1/λ).
TEST(Mmg, FroudeScalingBetweenTheKvlcc2Files) {
  const auto model = load("kvlcc2_l7.toml");
  const auto full = load("kvlcc2.toml");
  const double lambda = full->length() / model->length();
  EXPECT_NEAR(lambda, 45.714, 1e-9);
  EXPECT_NEAR(model->get("scale"), 1.0 / lambda, 1e-12);
  EXPECT_NEAR(dynamic_cast<const MmgModel&>(*model).full_scale_length(), full->length(), 1e-9);
  EXPECT_EQ(dynamic_cast<const MmgModel&>(*full).full_scale_length(), full->length());
  const double s = std::sqrt(lambda);
  const Vec3 nu_m(1.1, -0.05, 0.02);
  const Vec3 nu_f(nu_m(0) * s, nu_m(1) * s, nu_m(2) / s);
  InputVec in_m = model->default_input(), in_f = full->default_input();
  in_m << 15.0 * kDeg, 11.0, 1.0, 2.0, 3.0;
  in_f << 15.0 * kDeg, 11.0 / s, 1.0 * std::pow(lambda, 3), 2.0 * std::pow(lambda, 3),
      3.0 * std::pow(lambda, 4);
  const Vec3 tm = model->force(nu_m, nu_m, in_m), tf = full->force(nu_f, nu_f, in_f);
  EXPECT_NEAR(tf(0), tm(0) * std::pow(lambda, 3), 1e-10 * std::abs(tf(0)));
  EXPECT_NEAR(tf(1), tm(1) * std::pow(lambda, 3), 1e-10 * std::abs(tf(1)));
  EXPECT_NEAR(tf(2), tm(2) * std::pow(lambda, 4), 1e-10 * std::abs(tf(2)));
  const Vec3 am = model->acceleration(Current{}, 0.0, nu_m, in_m);
  const Vec3 af = full->acceleration(Current{}, 0.0, nu_f, in_f);
  EXPECT_TRUE(af.isApprox(Vec3(am(0), am(1), am(2) / lambda), 1e-10));
}

}  // namespace
}  // namespace shipstab
