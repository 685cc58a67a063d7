// State feedback with feedforward of paper 000: u = S·w − kᵀ x̂ (x̂ from a Luenberger observer with
// the nominal model). The baseline the ISMC is compared with.
#pragma once

#include <array>
#include <memory>

#include "runtime/motor_design.hpp"
#include "runtime/observer_luenberger.hpp"
#include "runtime/simulator.hpp"

namespace sliver::runtime {

// The command u = u_FF − kᵀ x̂ (u_FF = S·w), written once for the simulator (double) and the
// verifier (expr::Expr).
template <class S>
S state_feedback_command(const S& u_ff, const std::array<S, 2>& k, const std::array<S, 2>& x_hat) {
  return u_ff - (k[0] * x_hat[0] + k[1] * x_hat[1]);
}

class StateFeedbackLaw : public Controller {
 public:
  StateFeedbackLaw(MotorDesign design, Eigen::Vector2d k, Eigen::Vector3d S, LuenbergerObserver observer);
  std::string name() const override { return "state-feedback"; }
  double control(const StepInput& in) override;
  void hold(const StepInput& in, double applied) override;
  std::vector<std::string> log_names() const override { return {"phi_hat", "omega_hat", "u_ff", "u_fb"}; }
  void log_values(double* out) const override;
  std::vector<double> state_estimate() const override;

 private:
  MotorDesign design_;
  Eigen::Vector2d k_;
  Eigen::Vector3d S_;
  LuenbergerObserver observer_;
  double u_ff_ = 0, u_fb_ = 0;
};

}  // namespace sliver::runtime
