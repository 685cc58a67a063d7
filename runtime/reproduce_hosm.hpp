// The higher-order sliding-mode experiments of `sliver reproduce` (neurocontrol paper's HOSM part):
// hosm-differentiator (accuracy of the robust exact differentiator against Levant's orders) and
// hosm-controllers (Levant's r-th order controllers and super-twisting, with the super-twisting
// certificates). Registered in runtime/reproduce.cpp.
#pragma once

#include <vector>

#include "runtime/reproduce_context.hpp"

namespace sliver::runtime {

// The differentiator's test signal f(t) = sin t + 0.5 cos(t/2): its k-th derivative at t, and
// L = 1 + 2^{−(n+2)}, which bounds |f^(n+1)| (|f^(m)| ≤ 1 + 0.5·2^{−m}).
double hosm_test_signal(int k, double t);
double hosm_test_lipschitz(int n);
// Least-squares slope of log y against log x (the fitted accuracy exponents).
double log_log_slope(const std::vector<double>& x, const std::vector<double>& y);

void reproduce_hosm_differentiator(ReproduceContext& ctx);
void reproduce_hosm_controllers(ReproduceContext& ctx);

}  // namespace sliver::runtime
