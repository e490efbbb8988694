// Placeholder: the 'pivot' verb is being built (see the open issue); it fails honestly until then.
#include "cli_common.h"

namespace shipstab::cli {

void register_pivot(CLI::App& app) {
  auto* verb = app.add_subcommand("pivot", "(not yet available)");
  verb->callback([] { throw NumericalFailure("verb 'pivot' is not implemented yet"); });
}

}  // namespace shipstab::cli
