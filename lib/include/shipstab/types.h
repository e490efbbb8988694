// shipstab — linearization and stability analysis of 3-DOF ship maneuvering models.
//
// Conventions used throughout the library (stated once here, then carried in names):
//  - SI units everywhere (m, s, kg, N, N·m, kg·m²) and angles in radians.
//  - Frames follow the technical note (Marley 2020, §1.1): inertial x north/up, y east/right,
//    z down, yaw ψ positive clockwise; body x to the bow, y to starboard.
//  - `p`    = [x, y, ψ]ᵀ   the inertial pose.
//  - `nu`   = [u, v, r]ᵀ   the body-fixed velocity (surge, sway, yaw rate).
//  - `nu_c` = [u_c, v_c, 0]ᵀ the body-fixed current velocity, eq. (5).
//  - `nu_r` = nu − nu_c      the fluid-relative velocity.
//  - `force` = [F_u, F_v, F_r]ᵀ body-fixed forces and yaw moment that do not depend on motion.
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <stdexcept>
#include <string>
#include <string_view>

namespace shipstab {

using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;
using Vec6 = Eigen::Matrix<double, 6, 1>;
using Mat6 = Eigen::Matrix<double, 6, 6>;

/// Keeps a message on one line: newlines and other control characters are escaped ("\\n",
/// "\\x01"), tabs become spaces. Used by the exception types below, so that user text quoted
/// in a message (a key, a value, a file name) can never break the one-line error contract.
std::string one_line(std::string_view text);

/// Where a user-input error is: a file and line, a key (a dotted parameter or file key), a
/// command-line flag; any may be empty (line 0: unknown).
struct InputLocation {
  std::string file{};
  std::size_t line{0};
  std::string key{};
  std::string flag{};
};

/// Thrown for user input that is invalid (bad file, bad key, non-physical parameter).
/// The message is one line and names the file:line:key, the flag, or the parameter at fault.
/// The location is carried as data (where(), problem()); the message is formatted from it in
/// one place (format()):
///   file and key   "FILE:LINE: key 'KEY': PROBLEM"
///   file only      "FILE:LINE: PROBLEM"
///   flag           "FLAG: PROBLEM"  (with a key: "FLAG 'KEY': PROBLEM")
///   key only       "parameter 'KEY' PROBLEM"
///   nothing        "PROBLEM"
class InvalidInput : public std::runtime_error {
 public:
  explicit InvalidInput(std::string_view what)
      : std::runtime_error(one_line(what)), problem_(one_line(what)) {}
  InvalidInput(InputLocation where, std::string_view problem)
      : std::runtime_error(format(where, problem)),
        where_(std::move(where)),
        problem_(one_line(problem)) {}
  const InputLocation& where() const noexcept { return where_; }
  /// The message without its location.
  const std::string& problem() const noexcept { return problem_; }
  static std::string format(const InputLocation& where, std::string_view problem);

 private:
  InputLocation where_{};
  std::string problem_{};
};

/// Thrown when a numerical routine fails (no convergence, non-finite state, step underflow)
/// in a context where a summary cannot be returned instead. One line, like InvalidInput.
class NumericalFailure : public std::runtime_error {
 public:
  explicit NumericalFailure(std::string_view what) : std::runtime_error(one_line(what)) {}
};

/// Throws InvalidInput(what + " must be finite, got <value>") unless std::isfinite(value).
void require_finite(double value, const std::string& what);
void require_finite(const Vec3& value, const std::string& what);

}  // namespace shipstab
