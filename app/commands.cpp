#include "app/commands.hpp"

#include <CLI/CLI.hpp>

#include <iostream>
#include <new>

#include "app/subcommands.hpp"
#include "numerics/interrupt.hpp"

namespace sliver::app {

int run_command_line(int argc, char** argv) {
  CLI::App cli{"sliver: design, certify and run sliding-mode controllers and observers"};
  cli.require_subcommand(1);
  cli.set_version_flag("--version", "sliver 0.1");
  std::function<int()> action;
  register_subcommands(cli, action);
  try {
    cli.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) return cli.exit(e);  // --help, --version
    // One line, like every other input error (CLI11's own report adds a "Run with --help" line).
    std::cerr << "sliver: " << e.what() << "\n";
    return kExitBadInput;
  }
  if (!action) return kExitBadInput;
  install_interrupt_handlers();
  try {
    const int code = action();
    // A command that finished while a signal was pending still reports the interruption.
    return interrupted() ? 128 + interrupt_signal() : code;
  } catch (const Interrupted& e) {
    return 128 + e.signal_number();
  } catch (const std::bad_alloc&) {
    std::cerr << "sliver: out of memory (lower --max-boxes or --max-memory)\n";
    return 1;
  }
}

}  // namespace sliver::app
