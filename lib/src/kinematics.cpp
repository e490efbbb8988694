#include "shipstab/kinematics.h"

#include <cmath>
#include <numbers>

namespace shipstab {

Mat3 rotation(double psi) {
  const double c = std::cos(psi), s = std::sin(psi);
  Mat3 r;
  r << c, -s, 0.0, s, c, 0.0, 0.0, 0.0, 1.0;
  return r;
}

double wrap_angle(double angle) {
  constexpr double pi = std::numbers::pi;
  if (angle >= -pi && angle <= pi) return angle;
  double a = std::fmod(angle + pi, 2.0 * pi);
  if (a < 0.0) a += 2.0 * pi;
  return a - pi;
}

double speed(const Vec3& nu) {
  return std::hypot(nu(0), nu(1));
}

std::optional<double> course_angle(double psi, const Vec3& nu) {
  if (speed(nu) == 0.0) return std::nullopt;
  const double c = std::cos(psi), s = std::sin(psi);
  const double x_dot = c * nu(0) - s * nu(1);
  const double y_dot = s * nu(0) + c * nu(1);
  return std::atan2(y_dot, x_dot);
}

std::optional<double> drift_angle(const Vec3& nu) {
  if (speed(nu) == 0.0) return std::nullopt;
  return std::atan2(nu(1), nu(0));
}

Vec3 current_velocity(const Current& current, double psi) {
  const double a = current.direction - psi;
  return {current.speed * std::cos(a), current.speed * std::sin(a), 0.0};
}

Vec3 current_acceleration(const Current& current, double psi, double r) {
  const double a = current.direction - psi;
  return {current.speed * std::sin(a) * r, -current.speed * std::cos(a) * r, 0.0};
}

double relative_speed(const Vec3& nu_r) {
  return std::hypot(nu_r(0), nu_r(1));
}

std::optional<double> relative_drift_angle(const Vec3& nu_r) {
  if (relative_speed(nu_r) == 0.0) return std::nullopt;
  return std::atan2(nu_r(1), nu_r(0));
}

std::optional<double> pivot_point(const Vec3& nu) {
  if (nu(2) == 0.0) return std::nullopt;
  const double x_p = -nu(1) / nu(2);
  if (!std::isfinite(x_p)) return std::nullopt;  // r so small (subnormal) that −v/r overflows
  return x_p;
}

std::optional<double> relative_pivot_point(const Vec3& nu_r) {
  return pivot_point(nu_r);
}

}  // namespace shipstab
