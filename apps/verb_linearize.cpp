// Placeholder: the 'linearize' verb is being built (see the open issue); it fails honestly until
// then.
#include "cli_common.h"

namespace shipstab::cli {

void register_linearize(CLI::App& app) {
  auto* verb = app.add_subcommand("linearize", "(not yet available)");
  verb->callback([] { throw NumericalFailure("verb 'linearize' is not implemented yet"); });
}

}  // namespace shipstab::cli
