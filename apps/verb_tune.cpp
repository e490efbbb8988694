// Placeholder: the 'tune' verb is being built (see the open issue); it fails honestly until then.
#include "cli_common.h"

namespace shipstab::cli {

void register_tune(CLI::App& app) {
  auto* verb = app.add_subcommand("tune", "(not yet available)");
  verb->callback([] { throw NumericalFailure("verb 'tune' is not implemented yet"); });
}

}  // namespace shipstab::cli
