// Plestan, Shtessel, Brégeault, Poznyak (2010), Algorithm 2 (eqs. 15-16).
#include <cmath>

#include "plants/motor_rig.hpp"
#include "runtime/adaptive_smc.hpp"

namespace sliver::runtime {

void PlestanAlgorithm2Gain::update(double sigma, double epsilon, double te) {
  if (k_ > mu_)
    k_ += te * k_bar_ * std::abs(sigma) * plants::sign_of(std::abs(sigma) - epsilon);
  else
    k_ += te * mu_;
}

}  // namespace sliver::runtime
