// The least-squares baseline of paper 000's ISMO comparison: parameters (α, β) identified by batch
// least squares once per driving cycle, states by a Luenberger observer that uses the latest
// estimates (updated at each cycle end).
// Identification (state-variable-filter method, a classical continuous-time LS; Young 1981): φ_m
// and u pass through F(s) = (λ_f / (s + λ_f))³ (three first-order lags z1..z3 and w1..w3), so that
// s²F φ = λ_f²(z1 − 2z2 + z3), sF φ = λ_f(z2 − z3), F u = w3 are available without differentiating
// the measurement; over each cycle the normal equations of s²Fφ = α sFφ + β Fu are accumulated and
// solved at the cycle end (estimates clamped into [α] × [β]).
#pragma once

#include <Eigen/Dense>

#include "runtime/motor_design.hpp"
#include "runtime/observer_luenberger.hpp"
#include "runtime/simulator.hpp"

namespace sliver::runtime {

struct LeastSquaresParams {
  double pole = -30.0;             // double pole of the Luenberger observer
  double filter_bandwidth = 20.0;  // λ_f (rad/s)
  double cycle = 8.0;              // adaptation period (s): one driving cycle
  Eigen::Vector2d x0 = Eigen::Vector2d::Zero();
  double alpha0 = 1.5, beta0 = 60.0;  // estimates used during the first cycle
};

class LeastSquaresMonitor : public Monitor {
 public:
  LeastSquaresMonitor(MotorDesign design, LeastSquaresParams params);
  std::string name() const override { return "lsq"; }
  std::vector<std::string> log_names() const override { return {"phi_hat", "omega_hat", "alpha_hat", "beta_hat"}; }
  void log_values(double* out) const override;
  std::vector<double> state_estimate() const override;
  void advance(const StepInput& in, double u) override;
  double alpha_hat() const { return alpha_; }
  double beta_hat() const { return beta_; }
  int updates() const { return updates_; }

 private:
  void set_parameters(double alpha, double beta);
  MotorDesign design_;
  LeastSquaresParams params_;
  LuenbergerObserver observer_;
  double alpha_, beta_;
  Eigen::Vector3d z_ = Eigen::Vector3d::Zero(), w_ = Eigen::Vector3d::Zero();
  Eigen::Matrix2d normal_ = Eigen::Matrix2d::Zero();
  Eigen::Vector2d rhs_ = Eigen::Vector2d::Zero();
  long long cycle_index_ = 0;
  int updates_ = 0;
};

}  // namespace sliver::runtime
