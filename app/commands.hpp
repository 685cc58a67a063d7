// The sliver command line: subcommands and their shared conventions (exit codes, errors).
#pragma once

namespace sliver::app {

// Parses argv, runs the chosen subcommand, returns the process exit code
// (0 success; 2 bad usage or malformed input; other codes as each subcommand documents).
int run_command_line(int argc, char** argv);

}  // namespace sliver::app
