// Huang, Kuo and Chang (2008): K̇ = K̄|σ| (the gain never decreases).
#include <cmath>

#include "runtime/adaptive_smc.hpp"

namespace sliver::runtime {

void HuangGain::update(double sigma, double, double te) { k_ += te * k_bar_ * std::abs(sigma); }

}  // namespace sliver::runtime
