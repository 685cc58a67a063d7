#include "runtime/law_super_twisting.hpp"

#include <cmath>

namespace sliver::runtime {
namespace {
double sgn(double v) { return v > 0 ? 1.0 : (v < 0 ? -1.0 : 0.0); }
}  // namespace

SuperTwistingStep super_twisting_step(const SuperTwistingParams& p, double u1, double s, double ts) {
  if (p.reduced) {
    const double u = u1 - p.lambda * std::sqrt(std::fabs(s)) * sgn(s);
    return {u, u1 - ts * p.W * sgn(s)};
  }
  const double magnitude = std::fabs(s) > std::fabs(p.s0) ? std::fabs(p.s0) : std::fabs(s);
  const double u = u1 - p.lambda * std::pow(magnitude, p.q) * sgn(s);
  const double rate = std::fabs(u) > 1.0 ? -u : -p.W * sgn(s);
  return {u, u1 + ts * rate};
}

double SuperTwistingLaw::control(const StepInput& in) {
  s_ = in.y[0];
  const auto step = super_twisting_step(p_, u1_, s_, in.sample_time);
  u1_ = step.u1_next;
  return step.u;
}

}  // namespace sliver::runtime
