#include "app/commands.hpp"

#include <CLI/CLI.hpp>

#include <iostream>

#include "app/subcommands.hpp"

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
  return action ? action() : kExitBadInput;
}

}  // namespace sliver::app
