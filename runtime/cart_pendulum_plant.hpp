// The two-input cart pendulum (plants/cart_pendulum.hpp) as a simulator plant: full-state
// measurement y = x = [y, θ, ẏ, θ̇] without noise, u1 through the simulator's input channel (not
// saturated unless the scenario says so), u2 through a SecondInput the law writes at each sample and
// the plant holds over the period. Tracking error θ; logged d1, d2 (N).
#pragma once

#include <memory>

#include "plants/cart_pendulum.hpp"
#include "runtime/law_boundary_layer_smc.hpp"
#include "runtime/simulator.hpp"

namespace sliver::runtime {

class CartPendulumPlant : public Plant {
 public:
  CartPendulumPlant(plants::CartPendulumParams params, std::vector<double> x0)
      : p_(params), x0_(std::move(x0)), second_(std::make_shared<SecondInput>()) {}
  std::string name() const override { return "cart-pendulum"; }
  std::vector<std::string> state_names() const override { return {"y", "theta", "y_dot", "theta_dot"}; }
  std::vector<double> initial_state() const override { return x0_; }
  void drift(double t, const double* x, double u, double* dx) const override {
    const auto d = plants::cart_pendulum_drift(p_, x, {u, second_->value}, t);
    std::copy(d.begin(), d.end(), dx);
  }
  int output_dim() const override { return 4; }
  void measure(double, const double* x, double* y) const override { std::copy(x, x + 4, y); }
  double tracking_error(double, const double* x) const override { return x[1]; }
  std::vector<std::string> log_names() const override { return {"d1", "d2"}; }
  void log_values(double t, const double* x, double* out) const override {
    const double w = std::sin(p_.disturbance_frequency * t);
    out[0] = p_.disturbance * w;
    out[1] = p_.disturbance * std::cos(x[1]) * w;
  }
  const plants::CartPendulumParams& params() const { return p_; }
  std::shared_ptr<SecondInput> second_input() const { return second_; }

 private:
  plants::CartPendulumParams p_;
  std::vector<double> x0_;
  std::shared_ptr<SecondInput> second_;
};

}  // namespace sliver::runtime
