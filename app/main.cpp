// sliver command line: dispatches to the subcommands in app/.
#include <iostream>

#include "app/commands.hpp"

int main(int argc, char** argv) { return sliver::app::run_command_line(argc, argv); }
