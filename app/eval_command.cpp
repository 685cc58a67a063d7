#include "app/subcommands.hpp"
namespace sliver::app {
void add_eval_command(CLI::App&, Action&) {}
}
