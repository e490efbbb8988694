// Placeholder: the 'critical_speed' verb is being built (see the open issue); it fails honestly
// until then.
#include "cli_common.h"

namespace shipstab::cli {

void register_critical_speed(CLI::App& app) {
  auto* verb = app.add_subcommand("critical-speed", "(not yet available)");
  verb->callback([] { throw NumericalFailure("verb 'critical-speed' is not implemented yet"); });
}

}  // namespace shipstab::cli
