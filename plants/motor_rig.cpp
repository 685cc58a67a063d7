#include "plants/motor_rig.hpp"

#include <numbers>

namespace sliver::plants {

DrivingCycle::Sample DrivingCycle::at(double t) const {
  const double w = std::numbers::pi / period;
  const double s = std::sin(w * t);
  Sample out;
  out.rate = peak_rate * s * s;
  // ∫ Ω sin²(w t) dt = Ω (t/2 − sin(2 w t) / (4 w))
  out.angle = peak_rate * (0.5 * t - std::sin(2.0 * w * t) / (4.0 * w));
  out.acceleration = peak_rate * w * std::sin(2.0 * w * t);
  return out;
}

std::vector<std::string> motor_rig_model_expressions() { return {"x2", "alpha*x2 + beta*u"}; }

}  // namespace sliver::plants
