// shipstab — command-line front end. main() only parses and dispatches one function per verb.
#include <fmt/format.h>

#include <csignal>
#include <iostream>

#include "cli_common.h"
#include "shipstab/types.h"

int main(int argc, char** argv) {
  using namespace shipstab;
  std::signal(SIGPIPE, SIG_IGN);  // a closed pipe (gnuplot, `| head`) is an error, not a kill
  CLI::App app{
      "shipstab — linearization and stability analysis of 3-DOF ship maneuvering models.\n"
      "SI units and radians everywhere. Exit status: 0 ok, 2 usage error, 1 invalid input or "
      "numerical failure.",
      "shipstab"};
  app.require_subcommand(1, 1);
  app.failure_message([](const CLI::App*, const CLI::Error& e) {
    return fmt::format("shipstab: error: {} (see --help)\n", shipstab::one_line(e.what()));
  });
  cli::register_simulate(app);
  cli::register_linearize(app);
  cli::register_sweep(app);
  cli::register_critical_speed(app);
  cli::register_turn(app);
  cli::register_branch(app);
  cli::register_pivot(app);
  cli::register_tune(app);
  cli::register_report(app);
  cli::register_trim(app);
  try {
    // An unknown verb is named (CLI11 alone would only say that a subcommand is required).
    if (argc > 1 && argv[1][0] != '-') {
      std::string verbs;
      bool known = false;
      for (const auto* sub : app.get_subcommands({})) {
        known = known || sub->check_name(argv[1]);
        verbs += (verbs.empty() ? "" : ", ") + sub->get_name();
      }
      if (!known)
        throw cli::UsageError(fmt::format("unknown verb '{}' (verbs: {})", argv[1], verbs));
    }
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : 2;
  } catch (const cli::UsageError& e) {
    std::cerr << "shipstab: error: " << e.what() << '\n';
    return 2;
  } catch (const InvalidInput& e) {
    std::cerr << "shipstab: error: " << e.what() << '\n';
    return 1;
  } catch (const NumericalFailure& e) {
    std::cerr << "shipstab: numerical failure: " << e.what() << '\n';
    return 1;
  } catch (const std::exception& e) {
    std::cerr << "shipstab: error: " << e.what() << '\n';
    return 1;
  }
  return 0;
}
