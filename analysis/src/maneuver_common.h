// Internal pieces shared by the maneuvers (maneuver.cpp, maneuver_spiral.cpp, imo.cpp): the
// straight start, rudder checks and a runner that chains simulation phases from one state.
#pragma once

#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "shipstab/analysis/maneuver.h"

namespace shipstab::analysis::detail {

/// The model an analysis at surge speed u runs (with_speed for a speed-scaled model).
std::unique_ptr<Model> at_speed(const Model& model, double u);
/// InvalidInput naming `what` for a model without rudder or |rudder| beyond its limit.
void check_rudder(const Model& model, double rudder, std::string_view what);
void check_options(const ManeuverOptions& options);
ManeuverStart straight_start(const Model& model, double u);
/// side ψ − change crossing upward.
SimulationEvent heading_event(double side, double change, bool terminal);
/// Chord length of the samples' track, continued to `end` [m].
double track_length(const std::vector<Sample>& samples, const Vec3& end);
double deg(double rad);

/// Chains simulations: each phase starts from the end state of the previous one (the
/// integrator restarts exactly there) and appends its samples to one trajectory.
struct PhaseRunner {
  struct State {
    double t{0.0};
    Vec3 p{Vec3::Zero()};
    Vec3 nu{Vec3::Zero()};
    double delta{0.0};
    double n{0.0};
  };
  PhaseRunner(const Model& model, ManeuverStart start, const ManeuverOptions& options);
  /// One phase with a constant rudder command [rad] for at most `duration` [s]; false on an
  /// integrator failure (last holds it).
  bool phase(double rudder_cmd, std::vector<SimulationEvent> events, double duration);
  TrackPoint point(const EventHit& hit) const;  ///< a hit of the last phase (set state_t0)
  TrackPoint now() const;
  Vec3 along_across(const Vec3& p) const;  ///< (along χ0, across χ0, ψ)
  std::string failure() const;

  const Model& model;
  ManeuverStart start;
  ManeuverOptions options;
  double time_scale{1.0};  ///< L / U0 [s]
  State state{};
  double state_t0{0.0};  ///< start time of the last phase
  double n_cmd{0.0};     ///< propeller command of the phases
  bool record{true};     ///< keep the samples
  SimulationResult last{};
  std::vector<Sample> trajectory{};
  long steps{0};
};

}  // namespace shipstab::analysis::detail
