#include <cmath>

#include "plants/motor_rig.hpp"
#include "runtime/adaptive_smc.hpp"

namespace sliver::runtime {

double ElectropneumaticChannel::sliding_variable(const StepInput& in) {
  // y = [y, v, a, p_P, p_N]; state layout of the model: [p_P, p_N, v, y].
  const double x[4] = {in.y[3], in.y[4], in.y[1], in.y[0]};
  return plants::electropneumatic_sliding_variable(x, in.y[2], lambda_,
                                                   plants::electropneumatic_reference(in.t, amplitude_, period_));
}

double ElectropneumaticChannel::plant_input(const StepInput& in, double v) {
  const double x[4] = {in.y[3], in.y[4], in.y[1], in.y[0]};
  const auto model = plants::electropneumatic_sliding_model(
      nominal_, x, in.y[2], lambda_, plants::electropneumatic_reference(in.t, amplitude_, period_));
  return plants::invert_sliding_model(model, v);
}

AdaptiveSmcController::AdaptiveSmcController(std::unique_ptr<AdaptiveGain> gain,
                                             std::unique_ptr<SlidingChannel> channel, double epsilon_factor)
    : gain_(std::move(gain)), channel_(std::move(channel)), epsilon_factor_(epsilon_factor) {}

double AdaptiveSmcController::control(const StepInput& in) {
  sigma_ = channel_->sliding_variable(in);
  gain_logged_ = gain_->gain();
  tau_logged_ = gain_->filter_state();
  epsilon_ = epsilon_factor_ * gain_logged_ * in.sample_time;
  v_ = -gain_logged_ * plants::sign_of(sigma_);
  gain_->update(sigma_, epsilon_, in.sample_time);
  return channel_->plant_input(in, v_);
}

void AdaptiveSmcController::log_values(double* out) const {
  out[0] = sigma_;
  out[1] = gain_logged_;
  out[2] = epsilon_;
  out[3] = v_;
  out[4] = tau_logged_;
}

}  // namespace sliver::runtime
