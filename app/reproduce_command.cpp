#include "app/subcommands.hpp"
namespace sliver::app {
void add_reproduce_command(CLI::App&, Action&) {}
}
