// The higher-order sliding-mode experiments of `sliver reproduce` (neurocontrol paper's HOSM part):
// hosm-differentiator (accuracy of the robust exact differentiator against Levant's orders) and
// hosm-controllers (Levant's r-th order controllers and super-twisting, with the super-twisting
// certificates). Registered in runtime/reproduce.cpp.
#pragma once

#include "runtime/reproduce_context.hpp"

namespace sliver::runtime {

void reproduce_hosm_differentiator(ReproduceContext& ctx);
void reproduce_hosm_controllers(ReproduceContext& ctx);

}  // namespace sliver::runtime
