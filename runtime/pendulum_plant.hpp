// The inverted pendulum of paper 002 (plants/inverted_pendulum.hpp) as a simulator plant: state
// (x1, x2) (rad, rad/s), input the cart force u (N, unsaturated), disturbance d(t) = D sin(w_d t)
// added to ẋ2, outputs y = (x1, x2) noise free (the paper's laws read x1 only, through the integral
// chain differentiator; x2 is measured so that a run can also use the exact state), tracking error
// x1 − y_d with y_d = A sin(w t). Logs y_d and d.
#pragma once

#include <array>

#include "plants/inverted_pendulum.hpp"
#include "runtime/simulator.hpp"
#include "runtime/terminal_smc.hpp"

namespace sliver::runtime {

struct PendulumPlantOptions {
  plants::PendulumParams params;
  SineReference reference;
  double disturbance_amplitude = 0.3, disturbance_frequency = 1.0;  // d = D sin(w_d t) (rad/s²)
  std::array<double, 2> x0{0.0, 0.0};
};

class PendulumPlant : public Plant {
 public:
  explicit PendulumPlant(PendulumPlantOptions o) : o_(o), theta_(plants::pendulum_theta(o.params)) {}
  std::string name() const override { return "inverted-pendulum"; }
  std::vector<std::string> state_names() const override { return {"x1", "x2"}; }
  std::vector<double> initial_state() const override { return {o_.x0[0], o_.x0[1]}; }
  void drift(double t, const double* x, double u, double* dx) const override {
    const auto m = plants::pendulum_model(theta_, x[0], x[1]);
    dx[0] = x[1];
    dx[1] = m.f + m.g * u + disturbance(t);
  }
  int output_dim() const override { return 2; }
  void measure(double, const double* x, double* y) const override {
    y[0] = x[0];
    y[1] = x[1];
  }
  double tracking_error(double t, const double* x) const override { return x[0] - o_.reference.value(t); }
  std::vector<std::string> log_names() const override { return {"y_d", "d"}; }
  void log_values(double t, const double*, double* out) const override {
    out[0] = o_.reference.value(t);
    out[1] = disturbance(t);
  }
  double disturbance(double t) const { return o_.disturbance_amplitude * std::sin(o_.disturbance_frequency * t); }
  const PendulumPlantOptions& options() const { return o_; }
  const std::array<double, 3>& theta() const { return theta_; }

 private:
  PendulumPlantOptions o_;
  std::array<double, 3> theta_;
};

}  // namespace sliver::runtime
