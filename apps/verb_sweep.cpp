// Placeholder: the 'sweep' verb is being built (see the open issue); it fails honestly until then.
#include "cli_common.h"

namespace shipstab::cli {

void register_sweep(CLI::App& app) {
  auto* verb = app.add_subcommand("sweep", "(not yet available)");
  verb->callback([] { throw NumericalFailure("verb 'sweep' is not implemented yet"); });
}

}  // namespace shipstab::cli
