// sliver synth robust-lyap: reads the spec (A, B or C affine in "params", Q, constants), builds the
// vertex matrices, runs synthesis/robust_lyapunov and prints the result (docs/synthesis.md).
#pragma once

#include "numerics/json_input.hpp"
#include "synthesis/robust_lyapunov.hpp"

namespace sliver::app {

// The spec read and solved (also the Python module's synth.robust_lyap); throws
// std::invalid_argument (one line naming the field) for bad input.
struct RobustLyapSpecResult {
  RobustLyapunovResult result;
  std::size_t vertices = 0;  // of the parameter box
};
RobustLyapSpecResult solve_robust_lyap_spec(const Json& spec);

// Exit 0 proved, 20 not proved (no common P found or the proof failed); throws
// std::invalid_argument (one line naming the field) for bad input.
int run_synth_robust_lyap(const Json& spec, bool json);

}  // namespace sliver::app
