// Plestan, Shtessel, Brégeault, Poznyak (2010), Algorithm 1 (eqs. 7-9 with the low-pass filter).
#include <cmath>

#include "plants/motor_rig.hpp"
#include "runtime/adaptive_smc.hpp"

namespace sliver::runtime {

void PlestanAlgorithm1Gain::update(double sigma, double epsilon, double te) {
  // The filter runs all the time from t = 0 (otherwise K would collapse to K̄3 at t*).
  tau_ += te / filter_time_ * (plants::sign_of(sigma) - tau_);
  if (std::abs(sigma) > epsilon) {
    sliding_ = false;
    k_ += te * k_bar1_ * std::abs(sigma);
    return;
  }
  if (!sliding_) {  // t*: the first sample of this sliding phase
    sliding_ = true;
    k_star_ = k_;
  }
  k_ = k_star_ * std::abs(tau_) + k_bar3_;
}

}  // namespace sliver::runtime
