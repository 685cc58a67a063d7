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
    const int code = cli.exit(e);
    return code == 0 ? 0 : kExitBadInput;
  }
  return action ? action() : kExitBadInput;
}

}  // namespace sliver::app
