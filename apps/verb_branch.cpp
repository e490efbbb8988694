// Placeholder: the 'branch' verb is being built (see the open issue); it fails honestly until then.
#include "cli_common.h"

namespace shipstab::cli {

void register_branch(CLI::App& app) {
  auto* verb = app.add_subcommand("branch", "(not yet available)");
  verb->callback([] { throw NumericalFailure("verb 'branch' is not implemented yet"); });
}

}  // namespace shipstab::cli
