// Kinematics of the technical note §2: eq. (1)–(7).
#pragma once

#include <optional>

#include "shipstab/types.h"

namespace shipstab {

/// R(ψ) of eq. (1): p_dot = R(ψ) nu.
Mat3 rotation(double psi);

/// Wraps an angle to [−π, π] (π maps to π, −π to −π).
double wrap_angle(double angle);

/// Ship speed U = |(u, v)| [m/s].
double speed(const Vec3& nu);

/// Course angle χ = atan2(ẏ, ẋ) of eq. (2) [rad], wrapped to [−π, π]; undefined for U = 0.
std::optional<double> course_angle(double psi, const Vec3& nu);

/// Drift angle β = atan2(v, u) of eq. (3) [rad]; undefined for U = 0.
std::optional<double> drift_angle(const Vec3& nu);

/// A steady (time-invariant) and uniform (in space) current, §2.2.
struct Current {
  /// U_c: current speed [m/s], domain [0, +Inf), default 0 (no current).
  double speed{0.0};
  /// β_c: direction the current flows towards, inertial [rad], domain [−π, π], default 0.
  double direction{0.0};
};

/// Body-fixed current velocity nu_c = [U_c cos(β_c − ψ), U_c sin(β_c − ψ), 0]ᵀ, eq. (5).
Vec3 current_velocity(const Current& current, double psi);

/// Its time derivative along the motion, eq. (6): nu_c_dot = U_c [sin(β_c − ψ), −cos(β_c − ψ), 0]ᵀ
/// r.
Vec3 current_acceleration(const Current& current, double psi, double r);

/// Fluid-relative speed U_r = |(u_r, v_r)| [m/s].
double relative_speed(const Vec3& nu_r);

/// Relative drift angle β_r = atan2(v_r, u_r) of eq. (7) [rad]; undefined for U_r = 0.
std::optional<double> relative_drift_angle(const Vec3& nu_r);

/// Pivot point x_p = −v/r of eq. (26) [m, body x]; undefined at r = 0 (and where −v/r overflows).
std::optional<double> pivot_point(const Vec3& nu);

/// Fluid-relative pivot point x_pr = −v_r/r of eq. (28) [m]; undefined at r = 0.
std::optional<double> relative_pivot_point(const Vec3& nu_r);

}  // namespace shipstab
