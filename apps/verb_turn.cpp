// Placeholder: the 'turn' verb is being built (see the open issue); it fails honestly until then.
#include "cli_common.h"

namespace shipstab::cli {

void register_turn(CLI::App& app) {
  auto* verb = app.add_subcommand("turn", "(not yet available)");
  verb->callback([] { throw NumericalFailure("verb 'turn' is not implemented yet"); });
}

}  // namespace shipstab::cli
