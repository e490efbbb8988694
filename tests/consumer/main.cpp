// Prints the idealized ship's critical speed (eq. 24) computed through the installed library and
// exits non-zero unless it is the note's 4.56 m/s to three decimals.
#include <cmath>
#include <cstdio>

#include "shipstab/analysis/stability.h"

int main() {
  const shipstab::Vessel vessel;  // the idealized ship of the technical note
  const auto result = shipstab::analysis::critical_speed(vessel);
  if (!result.usable()) return 1;
  std::printf("u_crit = %.6f m/s\n", *result.u_crit);
  return std::abs(*result.u_crit - 4.558) < 5e-4 ? 0 : 1;
}
