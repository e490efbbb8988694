// Placeholder: simulate is being built.
#include "cli_common.h"

namespace shipstab::cli {
void register_simulate(CLI::App& app) {
  auto* verb = app.add_subcommand("simulate", "(not yet available)");
  verb->callback([] { throw NumericalFailure("verb 'simulate' is not implemented yet"); });
}
}  // namespace shipstab::cli
