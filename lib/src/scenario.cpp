#include "shipstab/scenario.h"

#include "shipstab/kinetics.h"

namespace shipstab {

bool apply_scenario_flags(const Vessel& vessel, std::optional<double> critical_speed,
                          Scenario& scenario) {
  SimulationInput& in = scenario.input;
  if (scenario.start_at_critical_speed) {
    if (!critical_speed) return false;
    in.nu0(0) = *critical_speed;
  }
  if (scenario.hold_surge_speed) {
    // Thrust that balances still-water surge damping at the initial speed: F_u = [D(nu0) nu0]_u.
    const double thrust = damping_force(vessel, Vec3(in.nu0(0), 0.0, 0.0))(0);
    in.force.initial(0) += thrust;
    for (auto& step : in.force.steps) step.force(0) += thrust;
  }
  return true;
}

}  // namespace shipstab
