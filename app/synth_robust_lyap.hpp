// sliver synth robust-lyap: reads the spec (A, B or C affine in "params", Q, constants), builds the
// vertex matrices, runs synthesis/robust_lyapunov and prints the result (docs/synthesis.md).
#pragma once

#include "numerics/json_input.hpp"

namespace sliver::app {

// Exit 0 proved, 20 not proved (no common P found or the proof failed); throws
// std::invalid_argument (one line naming the field) for bad input.
int run_synth_robust_lyap(const Json& spec, bool json);

}  // namespace sliver::app
