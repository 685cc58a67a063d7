// Registration of sliver's subcommands. Each subcommand file defines one add_*_command that adds its
// CLI11 subcommand and, when chosen, stores the code to run in `action` (run after parsing).
#pragma once

#include <CLI/CLI.hpp>

#include <functional>

namespace sliver::app {

constexpr int kExitOk = 0;
constexpr int kExitBadInput = 2;

using Action = std::function<int()>;

void add_eval_command(CLI::App& cli, Action& action);
void add_verify_command(CLI::App& cli, Action& action);
void add_pave_command(CLI::App& cli, Action& action);
void add_simulate_command(CLI::App& cli, Action& action);
void add_reproduce_command(CLI::App& cli, Action& action);
void add_synth_command(CLI::App& cli, Action& action);
void add_tune_command(CLI::App& cli, Action& action);
void add_check_command(CLI::App& cli, Action& action);

inline void register_subcommands(CLI::App& cli, Action& action) {
  add_eval_command(cli, action);
  add_verify_command(cli, action);
  add_pave_command(cli, action);
  add_simulate_command(cli, action);
  add_reproduce_command(cli, action);
  add_synth_command(cli, action);
  add_tune_command(cli, action);
  add_check_command(cli, action);
}

}  // namespace sliver::app
