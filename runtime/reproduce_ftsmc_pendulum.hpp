// The `sliver reproduce ftsmc-pendulum` experiment (paper 002); rows and files in docs/reproduce/.
#pragma once

#include "runtime/reproduce_context.hpp"

namespace sliver::runtime {

void reproduce_ftsmc_pendulum(ReproduceContext& ctx);

}  // namespace sliver::runtime
