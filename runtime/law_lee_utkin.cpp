// Lee and Utkin (2007): K = K̄|τ| + K1 with the equivalent-control filter λ τ̇ = sign(σ) − τ.
#include <cmath>

#include "plants/motor_rig.hpp"
#include "runtime/adaptive_smc.hpp"

namespace sliver::runtime {

void LeeUtkinGain::update(double sigma, double, double te) {
  tau_ += te / lambda_ * (plants::sign_of(sigma) - tau_);
}

}  // namespace sliver::runtime
