#include "runtime/law_pendulum_smc.hpp"

#include <stdexcept>

#include "plants/inverted_pendulum.hpp"

namespace sliver::runtime {

TerminalSmcConstants<double> PendulumSmcParams::constants() const {
  if (law != "tsm" && law != "ftsm" && law != "smc-dd") throw std::invalid_argument("unknown law \"" + law + "\"");
  TerminalSmcConstants<double> c;
  c.alpha = law == "tsm" ? 0.0 : alpha;
  c.beta = law == "smc-dd" ? 0.0 : beta;
  c.ratio = q / p;
  c.floor = singular_floor;
  c.gain = disturbance_bound + delta;
  return c;
}

PendulumSmcLaw::PendulumSmcLaw(PendulumSmcParams params)
    : params_(std::move(params)), c_(params_.constants()), icd_(params_.icd, params_.icd_x0) {}

double PendulumSmcLaw::control(const StepInput& in) {
  icd_at_sample_ = icd_.estimate();
  if (params_.use_differentiator) {
    x_hat_ = {icd_.estimate()[0], icd_.estimate()[1]};
  } else {
    x_hat_ = {in.y[0], in.y[1]};
  }
  const auto& ref = params_.reference;
  const double e1 = x_hat_[0] - ref.value(in.t), e2 = x_hat_[1] - ref.rate(in.t);
  sigma_ = terminal_sliding_variable(c_, e1, e2);
  const auto m = plants::pendulum_model(params_.theta_hat, x_hat_[0], x_hat_[1]);
  f_hat_ = m.f;
  return terminal_smc_command(c_, m.f, m.g, ref.acceleration(in.t), e1, e2, sigma_);
}

void PendulumSmcLaw::hold(const StepInput& in, double) { icd_.advance(in.y[0], in.sample_time); }

void PendulumSmcLaw::log_values(double* out) const {
  // The differentiator's estimate at t_k (what the law used when it runs on the estimate).
  out[0] = icd_at_sample_[0];
  out[1] = icd_at_sample_[1];
  out[2] = icd_at_sample_[2];
  out[3] = sigma_;
  out[4] = f_hat_;
}

std::vector<double> PendulumSmcLaw::state_estimate() const { return {x_hat_[0], x_hat_[1]}; }

}  // namespace sliver::runtime
