// The sliver command line: subcommands and their shared conventions (exit codes, errors).
#pragma once

namespace sliver::app {

// Parses argv, runs the chosen subcommand, returns the process exit code
// (0 success; 2 bad usage or malformed input; 1 out of memory, with one line on stderr; 130 / 143
// after SIGINT / SIGTERM, which stop every command within a second without partial output; other
// codes as each subcommand documents).
int run_command_line(int argc, char** argv);

}  // namespace sliver::app
