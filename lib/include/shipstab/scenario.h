// The flags of a simulation scenario (vessel_io.h: Scenario) applied to its input, once for
// every caller (`shipstab simulate` and the report's example simulation).
#pragma once

#include <optional>

#include "shipstab/vessel.h"
#include "shipstab/vessel_io.h"

namespace shipstab {

/// Applies the scenario's flags to `scenario.input`, in place:
///  - start_at_critical_speed: the initial surge speed nu0.u becomes `critical_speed` [m/s];
///  - hold_surge_speed: the thrust that balances still-water surge damping at the initial
///    speed, F_u = [D(nu0) nu0]_u with nu0 = (u0, 0, 0), is added to the initial force and to
///    every force step.
/// The critical speed is an analysis result, so the caller computes it (lib knows no analysis);
/// it is read only when start_at_critical_speed is set. Returns false, leaving the scenario
/// unchanged, when start_at_critical_speed is set and `critical_speed` is nullopt.
bool apply_scenario_flags(const Vessel& vessel, std::optional<double> critical_speed,
                          Scenario& scenario);

}  // namespace shipstab
