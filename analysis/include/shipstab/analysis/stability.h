// Directional stability: the sway–yaw system of eq. (20)–(22), eigenvalue sweeps over u0 and
// over vessel parameters, and the critical speed of eq. (24) with a numerical root finder.
#pragma once

#include <array>
#include <complex>
#include <optional>
#include <string>
#include <vector>

#include "shipstab/analysis/linearize.h"

namespace shipstab::analysis {

/// Which linearization the eigenvalues are taken of, about straight motion nu = (u0, 0, 0).
enum class Subsystem {
  kSwayYaw,  ///< 2×2 (v, r) block of ∂nu_dot/∂nu — eq. (21) for the idealized ship
  kVelocity, ///< 3×3 ∂nu_dot/∂nu (surge included)
  kFull,     ///< 6×6 (p, nu) with current; the pose adds zero eigenvalues (x, y, and ψ when U_c=0)
};

enum class Stability { kStable, kUnstable, kUndetermined };
std::string_view to_string(Stability s);
/// kUnstable if max Re λ > tol, kStable if < −tol, otherwise kUndetermined. The default tol
/// is relative to the largest |λ|.
Stability classify(double max_real, double scale, double rel_tol = 1e-9);

/// The closed-form sway–yaw state matrix of eq. (21) for a vessel with diagonal M and D_l and
/// x_g = 0 (the idealized ship): −[[d22/m22, m11 u0/m22], [(a22−a11) u0/m33, d33/m33]].
/// Returns nullopt for a vessel with couplings, where eq. (21) does not apply.
std::optional<Eigen::Matrix2d> sway_yaw_matrix_closed_form(const Vessel& vessel, double u0);
/// Eigenvalues of eq. (22) (real by the note's argument), ordered λ1 ≥ λ2.
std::optional<std::array<double, 2>> sway_yaw_eigenvalues_closed_form(const Vessel& vessel,
                                                                      double u0);
/// u_crit = sqrt(d22 d33 / (m11 (a22 − a11))) of eq. (24); nullopt where it does not apply
/// (couplings present, or a22 ≤ a11 so that the ship is stable at every speed).
std::optional<double> critical_speed_closed_form(const Vessel& vessel);

/// Eigenvalues of the chosen subsystem about straight motion at surge speed u0 (no current).
std::vector<std::complex<double>> eigenvalues_at(const Vessel& vessel, double u0,
                                                 Subsystem subsystem = Subsystem::kSwayYaw);
/// The largest real part of those eigenvalues, ignoring the pose's structural zeros (kFull).
double max_real_eigenvalue(const Vessel& vessel, double u0,
                           Subsystem subsystem = Subsystem::kSwayYaw);

enum class CrossingKind {
  kNone,       ///< stable throughout the range: no crossing
  kPitchfork,  ///< a real eigenvalue crosses zero (steady-turn branches split off)
  kHopf,       ///< a complex pair crosses the imaginary axis (oscillatory instability)
  kUnstableThroughout,  ///< unstable already at the lower end of the range
};
std::string_view to_string(CrossingKind kind);

struct CriticalSpeedOptions {
  double u_min{0.01};    ///< lower end of the search range [m/s], > 0
  double u_max{20.0};    ///< upper end [m/s], > u_min
  int n_bracket{64};     ///< grid intervals used to find the first sign change, >= 1
  double x_tol{1e-13};   ///< relative tolerance of the root in u [-]
  int max_iterations{200};
  Subsystem subsystem{Subsystem::kSwayYaw};
  bool is_valid(std::string* why) const;
};

enum class SolverStatus { kConverged, kNoCrossing, kNotConverged, kInvalid };
std::string_view to_string(SolverStatus s);

struct CriticalSpeedResult {
  SolverStatus status{SolverStatus::kInvalid};
  CrossingKind kind{CrossingKind::kNone};
  std::optional<double> u_crit{};       ///< numerical root of max Re λ(u) = 0 [m/s]
  std::optional<double> closed_form{};  ///< eq. (24) where it applies [m/s]
  int iterations{0};                    ///< root-finder iterations
  int evaluations{0};                   ///< eigenvalue evaluations, bracketing included
  double residual{0.0};                 ///< max Re λ at u_crit [1/s]
  std::string message{};
  bool usable() const { return status == SolverStatus::kConverged; }
  std::string brief_report() const;
};

/// First u in [u_min, u_max] where the largest real eigenvalue changes sign (TOMS 748).
CriticalSpeedResult critical_speed(const Vessel& vessel, const CriticalSpeedOptions& options = {});

}  // namespace shipstab::analysis
