// Kinematics and current, technical note §2, eq. (1)–(7), (25)–(28).
#include "shipstab/kinematics.h"

#include <gtest/gtest.h>

#include <Eigen/LU>
#include <numbers>

#include "test_util.h"

namespace shipstab {
namespace {

constexpr double kPi = std::numbers::pi;

TEST(Kinematics, RotationIsOrthogonalAndRotatesClockwiseFromNorth) {
  auto rng = test::seeded_rng(11);
  for (int i = 0; i < 50; ++i) {
    const double psi = test::uniform(rng, -10, 10);
    const Mat3 R = rotation(psi);
    EXPECT_TRUE((R.transpose() * R).isApprox(Mat3::Identity(), 1e-14));
    EXPECT_NEAR(R.determinant(), 1.0, 1e-14);
  }
  // ψ = π/2 (heading east): surge u moves the ship along +y (east), eq. (1).
  const Vec3 p_dot = rotation(kPi / 2) * Vec3(1.0, 0.0, 0.0);
  EXPECT_NEAR(p_dot(0), 0.0, 1e-15);
  EXPECT_NEAR(p_dot(1), 1.0, 1e-15);
}

TEST(Kinematics, WrapAngle) {
  EXPECT_DOUBLE_EQ(wrap_angle(0.5), 0.5);
  EXPECT_DOUBLE_EQ(wrap_angle(kPi), kPi);
  EXPECT_DOUBLE_EQ(wrap_angle(-kPi), -kPi);
  EXPECT_NEAR(wrap_angle(3 * kPi / 2), -kPi / 2, 1e-15);
  EXPECT_NEAR(wrap_angle(-3 * kPi / 2), kPi / 2, 1e-15);
  EXPECT_NEAR(wrap_angle(20 * kPi + 0.25), 0.25, 1e-12);
  auto rng = test::seeded_rng(12);
  for (int i = 0; i < 200; ++i) {
    const double a = test::uniform(rng, -100, 100);
    const double w = wrap_angle(a);
    EXPECT_LE(std::abs(w), kPi);
    EXPECT_NEAR(std::sin(w), std::sin(a), 1e-12);
    EXPECT_NEAR(std::cos(w), std::cos(a), 1e-12);
  }
}

TEST(Kinematics, CourseEqualsHeadingPlusDrift) {
  // eq. (2)–(4): χ = atan2(ẏ, ẋ), β = atan2(v, u), χ = ψ + β (mod 2π), U = |(ẋ, ẏ)| = |(u, v)|.
  auto rng = test::seeded_rng(13);
  for (int i = 0; i < 200; ++i) {
    const double psi = test::uniform(rng, -kPi, kPi);
    const Vec3 nu = test::random_vec3(rng, Vec3(8, 3, 0.1));
    const double chi = *course_angle(psi, nu);
    const double beta = *drift_angle(nu);
    EXPECT_NEAR(wrap_angle(chi - psi - beta), 0.0, 1e-12);
    const Vec3 p_dot = rotation(psi) * nu;
    EXPECT_NEAR(std::hypot(p_dot(0), p_dot(1)), speed(nu), 1e-12);
    EXPECT_NEAR(p_dot(0), speed(nu) * std::cos(chi), 1e-12);
    EXPECT_NEAR(p_dot(1), speed(nu) * std::sin(chi), 1e-12);
    if (nu(0) > 0) {
      EXPECT_NEAR(beta, std::asin(nu(1) / speed(nu)), 1e-12);  // Fossen's form
    }
  }
  EXPECT_FALSE(course_angle(0.3, Vec3(0, 0, 0.1)).has_value());
  EXPECT_FALSE(drift_angle(Vec3(0, 0, 0.1)).has_value());
}

TEST(Current, BodyFixedVelocityIsTheInertialCurrentRotated) {
  // eq. (5): nu_c = R(ψ)ᵀ [U_c cos β_c, U_c sin β_c, 0]ᵀ.
  auto rng = test::seeded_rng(14);
  for (int i = 0; i < 100; ++i) {
    const Current c{test::uniform(rng, 0, 2), test::uniform(rng, -kPi, kPi)};
    const double psi = test::uniform(rng, -kPi, kPi);
    const Vec3 inertial(c.speed * std::cos(c.direction), c.speed * std::sin(c.direction), 0.0);
    EXPECT_TRUE(current_velocity(c, psi).isApprox(rotation(psi).transpose() * inertial, 1e-13) ||
                c.speed < 1e-12);
    EXPECT_NEAR(current_velocity(c, psi).head<2>().norm(), c.speed, 1e-13);
  }
}

TEST(Current, AccelerationIsTheTimeDerivativeAlongTheMotion) {
  // eq. (6): d/dt nu_c(ψ(t)) with ψ̇ = r, checked by a central difference in time.
  auto rng = test::seeded_rng(15);
  const double h = 1e-4;
  for (int i = 0; i < 100; ++i) {
    const Current c{test::uniform(rng, 0, 2), test::uniform(rng, -kPi, kPi)};
    const double psi = test::uniform(rng, -kPi, kPi), r = test::uniform(rng, -0.1, 0.1);
    const Vec3 fd = (current_velocity(c, psi + r * h) - current_velocity(c, psi - r * h)) / (2 * h);
    EXPECT_TRUE((current_acceleration(c, psi, r) - fd).norm() < 1e-9 * (1 + fd.norm()));
  }
}

TEST(Current, RelativeQuantities) {
  const Vec3 nu_r(3.0, -4.0, 0.2);
  EXPECT_DOUBLE_EQ(relative_speed(nu_r), 5.0);
  EXPECT_DOUBLE_EQ(*relative_drift_angle(nu_r), std::atan2(-4.0, 3.0));  // eq. (7)
  EXPECT_FALSE(relative_drift_angle(Vec3(0, 0, 1)).has_value());
}

TEST(PivotPoint, DefinitionAndUndefinedAtZeroYawRate) {
  // eq. (25)–(26): v + r x_p = 0. eq. (28) for the relative velocity.
  const Vec3 nu(5.0, -0.3, 0.01);
  const double xp = *pivot_point(nu);
  EXPECT_DOUBLE_EQ(xp, 30.0);
  EXPECT_NEAR(nu(1) + nu(2) * xp, 0.0, 1e-15);
  EXPECT_FALSE(pivot_point(Vec3(5.0, 0.1, 0.0)).has_value());
  EXPECT_DOUBLE_EQ(*relative_pivot_point(Vec3(5.0, -0.2, 0.01)), 20.0);
}

}  // namespace
}  // namespace shipstab
