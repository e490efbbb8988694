// form = "abkowitz" on the Mariner of MSS mariner.m: loading, the rudder sign convention, the
// prime-system scaling, parameters and file errors.
#include "shipstab/models/abkowitz.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "shipstab/model/registry.h"

namespace shipstab {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

std::string mariner_file() {
  return std::string(SHIPSTAB_SOURCE_DIR) + "/data/vessels/mariner.toml";
}

std::unique_ptr<Model> mariner() {
  return load_model(mariner_file());
}

std::string mariner_text() {
  return mariner()->to_toml();
}

TEST(Abkowitz, MarinerLoads) {
  const auto m = mariner();
  EXPECT_EQ(m->form(), "abkowitz");
  EXPECT_EQ(m->name(), "Mariner class vessel");
  EXPECT_DOUBLE_EQ(m->length(), 160.93);
  EXPECT_TRUE(m->speed_scaled());
  EXPECT_EQ(m->current_form(), CurrentForm::kRelative);
  EXPECT_EQ(m->input_names(), "delta, F_u, F_v, F_r");
  EXPECT_DOUBLE_EQ(m->get("coefficients.Y.v"), -1160e-5);
  EXPECT_DOUBLE_EQ(m->get("U0"), 7.7175);
  EXPECT_EQ(m->get("rudder_sign"), -1.0);
  const auto rudder = m->rudder();
  ASSERT_TRUE(rudder);
  EXPECT_DOUBLE_EQ(rudder->max_angle, 40.0 * kDeg);
  EXPECT_DOUBLE_EQ(rudder->max_rate, 5.0 * kDeg);
  EXPECT_DOUBLE_EQ(rudder->time_constant, 1.0);
  EXPECT_DOUBLE_EQ(m->inputs()[0].upper, 40.0 * kDeg);
}

// Mass matrix: ρ/2 (m' − X_u̇) L³ etc.; not symmetric (Y_ṙ ≠ N_v̇).
TEST(Abkowitz, MassMatrixInThePrimeSystem) {
  const auto m = mariner();
  const double l = 160.93, h = 0.5 * 1025.0;
  const Mat3& mm = m->mass_matrix();
  EXPECT_DOUBLE_EQ(mm(0, 0), h * (798e-5 + 42e-5) * l * l * l);
  EXPECT_DOUBLE_EQ(mm(1, 1), h * (798e-5 + 748e-5) * l * l * l);
  EXPECT_DOUBLE_EQ(mm(1, 2), h * (798e-5 * -0.023 + 9.354e-5) * l * l * l * l);
  EXPECT_DOUBLE_EQ(mm(2, 1), h * (798e-5 * -0.023 - 4.646e-5) * l * l * l * l);
  EXPECT_DOUBLE_EQ(mm(2, 2), h * (39.2e-5 + 43.8e-5) * l * l * l * l * l);
  EXPECT_NE(mm(1, 2), mm(2, 1));
  EXPECT_TRUE((mm * m->mass_matrix_inverse()).isIdentity(1e-12));
  EXPECT_EQ(m->current_inertia(), mm);
}

// The forces of MSS mariner.m: the published sign of δ enters as δ_p = −δ (rudder_sign = −1).
TEST(Abkowitz, ForcesMatchThePublishedPolynomials) {
  const auto m = mariner();
  const double l = 160.93, u0 = 7.7175;
  const double du = 0.3, v = -0.4, r = 0.004, delta = 10.0 * kDeg;
  const Vec3 nu(u0 + du, v, r);
  InputVec in = m->default_input();
  in(0) = delta;
  const double speed = std::hypot(u0 + du, v);
  const double up = du / speed, vp = v / speed, rp = r * l / speed, d = -delta;  // published δ
  const double x = -184e-5 * up - 110e-5 * up * up - 215e-5 * up * up * up - 899e-5 * vp * vp +
                   18e-5 * rp * rp - 95e-5 * d * d - 190e-5 * up * d * d + 798e-5 * rp * vp +
                   93e-5 * vp * d + 93e-5 * up * vp * d;
  const double y = -1160e-5 * vp - 499e-5 * rp - 8078e-5 * vp * vp * vp + 15356e-5 * vp * vp * rp -
                   1160e-5 * vp * up - 499e-5 * rp * up + 278e-5 * d - 90e-5 * d * d * d +
                   556e-5 * up * d + 278e-5 * up * up * d - 4e-5 * vp * d * d +
                   1190e-5 * vp * vp * d + (-4e-5 - 8e-5 * up - 4e-5 * up * up);
  const double n = -264e-5 * vp - 166e-5 * rp + 1636e-5 * vp * vp * vp - 5483e-5 * vp * vp * rp -
                   264e-5 * vp * up - 166e-5 * rp * up - 139e-5 * d + 45e-5 * d * d * d -
                   278e-5 * up * d - 139e-5 * up * up * d + 13e-5 * vp * d * d -
                   489e-5 * vp * vp * d + (3e-5 + 6e-5 * up + 3e-5 * up * up);
  const double q = 0.5 * 1025.0 * l * l * speed * speed;
  const Vec3 tau = m->force(nu, nu, in);
  EXPECT_NEAR(tau(0), q * x, 1e-12 * q);
  EXPECT_NEAR(tau(1), q * y, 1e-12 * q);
  EXPECT_NEAR(tau(2), q * l * n, 1e-12 * q * l);
  // External force adds.
  in.tail<3>() = Vec3(1e4, 2e4, 3e6);
  EXPECT_TRUE((m->force(nu, nu, in) - tau).isApprox(Vec3(1e4, 2e4, 3e6), 1e-9));
}

// One rudder sign for all models: δ > 0 turns to starboard: at the design speed a positive
// rudder angle gives a positive yaw acceleration (and the file's rudder_sign = −1 is what makes
// it so: with rudder_sign = +1 the same coefficients turn the ship to port).
TEST(Abkowitz, PositiveRudderTurnsToStarboard) {
  const auto m = mariner();
  InputVec in = m->default_input();
  in(0) = 10.0 * kDeg;
  const Vec3 nu(7.7175, 0.0, 0.0);
  const Vec3 a = m->acceleration(Current{}, 0.0, nu, in);
  InputVec zero = m->default_input();
  const Vec3 a0 = m->acceleration(Current{}, 0.0, nu, zero);
  EXPECT_GT(a(2) - a0(2), 0.0);
  const auto flipped = m->with("rudder_sign", 1.0);
  const Vec3 af = flipped->acceleration(Current{}, 0.0, nu, in);
  EXPECT_LT(af(2) - a0(2), 0.0);
  // rudder_sign converts: the +1 model at −δ is the −1 model at +δ.
  InputVec minus = in;
  minus(0) = -in(0);
  EXPECT_EQ(flipped->force(nu, nu, minus), m->force(nu, nu, in));
}

TEST(Abkowitz, WriterWritesBackWhatWasRead) {
  const std::string text = mariner_text();
  EXPECT_NE(text.find("rudder_sign = -1.0\n"), std::string::npos) << text;
  EXPECT_NE(text.find("Y.v = -0.0116\n"), std::string::npos) << text;
  EXPECT_NE(text.find("N.0uu = 3e-05\n"), std::string::npos) << text;
  EXPECT_EQ(text.find("Y.rrr"), std::string::npos) << "absent coefficients are not written";
  EXPECT_EQ(parse_model(text, "x")->to_toml(), text);
}

TEST(Abkowitz, SetAndWithSpeed) {
  const auto m = mariner();
  const auto set = apply_model_override(*m, "coefficients.Y.v=-0.012");
  EXPECT_EQ(set->get("coefficients.Y.v"), -0.012);
  EXPECT_EQ(apply_model_override(*m, "name=Other")->name(), "Other");
  EXPECT_THROW(apply_model_override(*m, "coefficients.Y.vv=1"), InvalidInput);
  const auto fast = m->with_speed(10.0);
  EXPECT_EQ(fast->get("design_speed"), 10.0);
  EXPECT_THROW(m->with_speed(0.0), InvalidInput);
  const TrimRequest req = m->straight_trim_request(7.7175);
  // u = U0 held (the implicit surge balance of the source: F_u free), v and δ free.
  ASSERT_TRUE(req.u);
  EXPECT_EQ(*req.u, 7.7175);
  EXPECT_FALSE(req.v);
  ASSERT_TRUE(req.r);
  EXPECT_EQ(*req.r, 0.0);
  EXPECT_EQ(req.free_inputs, (std::vector<std::string>{"delta", "F_u"}));
}

std::string expect_error(const std::string& text) {
  try {
    parse_model(text, "bad.toml");
  } catch (const InvalidInput& e) {
    return e.what();
  }
  ADD_FAILURE() << "no error for\n" << text;
  return {};
}

TEST(Abkowitz, FileErrorsNameFileLineAndKey) {
  std::string text = mariner_text();
  const std::string bad_key = text + "Y.vx = 1.0\n";
  EXPECT_NE(expect_error(bad_key).find("key 'coefficients.Y.vx': unknown key"), std::string::npos);
  std::string bad_sign = text;
  bad_sign.replace(bad_sign.find("rudder_sign = -1.0"), 18, "rudder_sign = 0.5");
  const std::string sign_error = expect_error(bad_sign);
  EXPECT_NE(sign_error.find("bad.toml:"), std::string::npos) << sign_error;
  EXPECT_NE(sign_error.find("key 'rudder_sign': must be +1 or -1"), std::string::npos)
      << sign_error;
  std::string bad_mass = text;
  bad_mass.replace(bad_mass.find("Y.vdot = -0.00748"), 17, "Y.vdot = 0.00900");
  const std::string mass_error = expect_error(bad_mass);
  EXPECT_NE(mass_error.find("key 'coefficients.Y.vdot'"), std::string::npos) << mass_error;
  std::string missing = text;
  missing.erase(missing.find("length = "), std::string("length = 160.93\n").size());
  EXPECT_NE(expect_error(missing).find("key 'length': missing"), std::string::npos);
  EXPECT_THROW(mariner()->with("coefficients.N.rdot", 1.0), InvalidInput);
}

}  // namespace
}  // namespace shipstab
