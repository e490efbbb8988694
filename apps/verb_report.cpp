// Placeholder: the 'report' verb is being built (see the open issue); it fails honestly until then.
#include "cli_common.h"

namespace shipstab::cli {

void register_report(CLI::App& app) {
  auto* verb = app.add_subcommand("report", "(not yet available)");
  verb->callback([] { throw NumericalFailure("verb 'report' is not implemented yet"); });
}

}  // namespace shipstab::cli
