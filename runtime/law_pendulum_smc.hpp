// The sliding-mode laws of paper 002 on the inverted pendulum (formulas in runtime/terminal_smc.hpp):
// "tsm" (α = 0), "ftsm", "smc-dd" (linear surface, β = 0), each with the model f̂, ĝ of an estimate Θ̂
// and the state estimate of the integral chain differentiator fed the measured angle y[0] (or, with
// use_differentiator off, the measured state y[0], y[1] itself; the differentiator still runs and is
// logged, x1_hat, x2_hat, x3_hat). At each sample t_k the law computes σ
// and u from the estimate at t_k; the differentiator then advances over [t_k, t_k+1] with y[0] held.
#pragma once

#include <array>
#include <string>

#include "runtime/integral_chain_differentiator.hpp"
#include "runtime/simulator.hpp"
#include "runtime/terminal_smc.hpp"

namespace sliver::runtime {

struct PendulumSmcParams {
  std::string law = "ftsm";  // tsm, ftsm or smc-dd (fixes which of α, β is used)
  double p = 9, q = 7;       // r = q / p
  double alpha = 0.5, beta = 2;
  double disturbance_bound = 0.3;  // L_d
  double delta = 3;                // δ: K = L_d + δ
  double singular_floor = 1e-3;    // ε of φ(e1) = max(|e1|, ε)^{r−1}
  std::array<double, 3> theta_hat{1.52, 18.62, 0.24};  // the law's model Θ̂
  SineReference reference;
  bool use_differentiator = true;
  IcdParams icd;
  std::array<double, 3> icd_x0{0, 0, 0};
  double reach_band = 0.01;  // |σ| ≤ band defines the reaching time

  // The constants the formula uses (α = 0 for tsm, β = 0 for smc-dd).
  TerminalSmcConstants<double> constants() const;
};

class PendulumSmcLaw : public Controller {
 public:
  explicit PendulumSmcLaw(PendulumSmcParams params);
  std::string name() const override { return params_.law; }
  double control(const StepInput& in) override;
  void hold(const StepInput& in, double applied) override;
  std::vector<std::string> log_names() const override { return {"x1_hat", "x2_hat", "x3_hat", "sigma", "f_hat"}; }
  void log_values(double* out) const override;
  bool has_sliding_variable() const override { return true; }
  double sliding_variable() const override { return sigma_; }
  double sliding_band() const override { return params_.reach_band; }
  std::vector<double> state_estimate() const override;
  const PendulumSmcParams& params() const { return params_; }

 private:
  PendulumSmcParams params_;
  TerminalSmcConstants<double> c_;
  IntegralChainDifferentiator icd_;
  std::array<double, 2> x_hat_{0, 0};
  std::array<double, 3> icd_at_sample_{0, 0, 0};
  double sigma_ = 0, f_hat_ = 0;
};

}  // namespace sliver::runtime
