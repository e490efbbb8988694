// Figure builders of the stability report: pure functions from analysis results to a Figure
// (no files, no gnuplot). Axis labels carry SI units; legends and titles say what is drawn.
#pragma once

#include <complex>
#include <vector>

#include "shipstab/analysis/pivot.h"
#include "shipstab/analysis/stability.h"
#include "shipstab/analysis/steady_turn.h"
#include "shipstab/analysis/tune.h"
#include "shipstab/plots/figure.h"
#include "shipstab/simulation.h"

namespace shipstab::plots {

/// Eigenvalues of the linearization about straight motion over a grid of surge speeds u0.
struct EigenSweep {
  std::vector<double> u0{};                                      ///< [m/s], increasing
  std::vector<std::vector<std::complex<double>>> eigenvalues{};  ///< per u0 [1/s]
  std::vector<double> max_real{};                                ///< max Re λ per u0 [1/s]
  std::string subsystem{"sway-yaw (v, r)"};                      ///< for legends
};

/// Eigenvalue locus in the complex plane as u0 varies; the crossing (λ = 0 at u_crit) marked.
Figure eigenvalue_locus_figure(const EigenSweep& sweep,
                               const analysis::CriticalSpeedResult& critical);
/// Largest real eigenvalue against u0 with u_crit marked (eq. 24 and the numerical root), and
/// the closed form eq. (22) beside the numerical values when `closed_form` is not empty.
Figure max_real_figure(const EigenSweep& sweep, const std::vector<double>& closed_form,
                       const analysis::CriticalSpeedResult& critical);

/// max Re λ over a grid u0 × a22/m (the report's stability map).
struct StabilityMap {
  std::vector<double> u0{};         ///< [m/s]
  std::vector<double> a22_ratio{};  ///< a22/m [-]
  std::vector<double> max_real{};   ///< row-major over a22_ratio: [j * u0.size() + i] [1/s]
  /// Eq. (24) solved for a22/m at each u0: a22/m = a11/m + d22 d33 / (m m11 u0²); NaN if none.
  std::vector<double> threshold_closed_form{};
  /// The numerical threshold per a22/m row: analysis::critical_speed of that vessel [m/s];
  /// NaN where there is none or it is off the map.
  std::vector<double> threshold_numeric_u0{};
  double vessel_a22_ratio{0.0};  ///< the vessel's own a22/m, drawn as a line
};
Figure stability_map_figure(const StabilityMap& map);

/// A steady-turn branch at fixed surge speed u: equilibria ordered by yaw rate r, with the
/// folds (turning points of F_r(r), where the sway–yaw stability changes).
struct TurnBranch {
  double u{0.0};                                ///< [m/s]
  std::vector<analysis::Equilibrium> points{};  ///< ordered by r
  std::vector<analysis::Equilibrium> folds{};   ///< dF_r/dr = 0
  double linear_pivot{0.0};                     ///< eq. (27): m11 u / d22 [m]
};
/// r(F_r) at several speeds below and above u_crit; sway–yaw-stable parts solid, unstable
/// dashed, folds marked (the hysteresis loop above u_crit).
Figure turn_branches_figure(const std::vector<TurnBranch>& branches, double u_crit);
/// Steady-turn pivot points at one surge speed (analysis::pivot_along_turns), ordered by r.
struct PivotCurve {
  double u{0.0};                                   ///< [m/s]
  std::vector<analysis::PivotTurnPoint> points{};  ///< x_p(r), r ≠ 0
  double linear_pivot{0.0};                        ///< eq. (27): m11 u / d22 [m]
};
/// Steady-turn pivot point x_p = −v/r against r at several speeds with eq. (27) dashed.
Figure pivot_figure(const std::vector<PivotCurve>& curves);

/// The note's example: trajectory with y on the abscissa and x on the ordinate (§1.1), equal
/// axes, start and force steps marked.
Figure trajectory_figure(const SimulationResult& result, const ForceSchedule& schedule);
/// Time series of u, u_r, v, v_r, ψ, r, U, U_r, β, β_r, x_p, x_pr (force steps marked).
/// x_p, x_pr (analysis::pivot_series) are drawn only where |r| > 1e-4 rad/s and clipped to
/// ±clip_x_p [m].
Figure time_series_figure(const SimulationResult& result, const Current& current,
                          const ForceSchedule& schedule, double clip_x_p);

/// Objective against NLopt evaluation (log scale), infeasible points flagged.
Figure tune_history_figure(const analysis::TuneResult& result);
/// max Re λ(u0) of the vessel before and after tuning, with the target and tuned u_crit marked.
Figure tune_threshold_figure(const EigenSweep& before, const EigenSweep& after,
                             double target_u_crit, std::optional<double> tuned_u_crit);

}  // namespace shipstab::plots
