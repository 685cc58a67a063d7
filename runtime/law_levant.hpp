// Levant's r-th order sliding controllers (relative degree r = 1..4 of the sliding variable S):
//   r=1  u = −α sign(S)
//   r=2  u = −α sign(Ṡ + |S|^{1/2} sign S)
//   r=3  u = −α sign(S̈ + 2(|Ṡ|³ + |S|²)^{1/6} sign(Ṡ + |S|^{2/3} sign S))
//   r=4  u = −α sign(S⃛ + 3(S̈⁶ + Ṡ⁴ + |S|³)^{1/12} sign(S̈ + (Ṡ⁴ + |S|³)^{1/6} sign(Ṡ + 0.5|S|^{3/4} sign S)))
// The law only sees the measured S: for r ≥ 2 the derivatives S^(1..r−1) are the estimates of a
// differentiator of order r − 1 (runtime/hosm_differentiator.hpp) fed with S at each sample (sampling
// step Ts), with L = the bound of |S^(r)| the user gives; the law is evaluated at the estimates
// z_0..z_{r−1} (output feedback, as in Levant 2003). sign(0) = 0. The command is held over the sample
// (zero-order hold).
#pragma once

#include <array>
#include <optional>

#include "runtime/hosm_differentiator.hpp"
#include "runtime/simulator.hpp"

namespace sliver::runtime {

// The control of the r-th order law for S, S', ..., S^(r−1) (s[0..r−1]); throws for r outside 1..4.
double levant_control(int r, double alpha, const double* s);

struct LevantParams {
  int r = 2;
  double alpha = 1.0;
  double lipschitz = 1.0;  // L of the differentiator: a bound of |S^(r)| in closed loop
  DifferentiatorScheme scheme = DifferentiatorScheme::euler;
  double reach_band = 1e-2;  // |S| ≤ band defines the reaching time
};

class LevantLaw : public Controller {
 public:
  explicit LevantLaw(const LevantParams& params);
  std::string name() const override { return "levant"; }
  double control(const StepInput& in) override;
  std::vector<std::string> log_names() const override;
  void log_values(double* out) const override;
  bool has_sliding_variable() const override { return true; }
  double sliding_variable() const override { return estimate_[0]; }
  double sliding_band() const override { return p_.reach_band; }
  const LevantParams& params() const { return p_; }
  // The estimates z_0..z_{r−1} of S, ..., S^(r−1) the last command used (r = 1: S measured).
  const std::array<double, 4>& estimate() const { return estimate_; }

 private:
  LevantParams p_;
  std::optional<HosmDifferentiator> differentiator_;
  bool started_ = false;
  std::array<double, 4> estimate_{};
};

}  // namespace sliver::runtime
