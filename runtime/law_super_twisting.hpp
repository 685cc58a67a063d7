// Super-twisting control of a sliding variable S of relative degree 1 (Levant 1993), as the
// neurocontrol paper writes it (its eq. 36), sampled with step Ts (Euler for the integral part):
//   full form:    u = u1 + u2,  u̇1 = −u if |u| > 1, else −W sign S,
//                 u2 = −λ |s0|^q sign S if |S| > |s0|, else −λ |S|^q sign S,  q = 1/2;
//   reduced form: u = −(W ∫ sign S dτ + λ |S|^{1/2} sign S)  (no |u| > 1 branch, no s0 switch).
// The |u| > 1 branch keeps the command near the unit bound (the paper's input is normalised), the s0
// switch caps the proportional part far from the surface. S is the first measurement. sign(0) = 0.
#pragma once

#include "runtime/simulator.hpp"

namespace sliver::runtime {

struct SuperTwistingParams {
  bool reduced = true;
  double W = 1.1;        // integral gain (k2 of the closed loop ẋ1 = −k1⌈x1⌋^{1/2} + x2, ẋ2 = −k2 sign x1 + ρ)
  double lambda = 1.5;   // proportional gain (k1)
  double s0 = 1.0;       // full form: |S| above |s0| uses |s0|^q
  double q = 0.5;
  double reach_band = 1e-2;
};

// One sample of the law: given the integral state u1 and S, the command, and u1 at the next sample.
struct SuperTwistingStep {
  double u, u1_next;
};
SuperTwistingStep super_twisting_step(const SuperTwistingParams& p, double u1, double s, double ts);

class SuperTwistingLaw : public Controller {
 public:
  explicit SuperTwistingLaw(const SuperTwistingParams& params) : p_(params) {}
  std::string name() const override { return "super-twisting"; }
  double control(const StepInput& in) override;
  std::vector<std::string> log_names() const override { return {"u1"}; }
  void log_values(double* out) const override { out[0] = u1_; }
  bool has_sliding_variable() const override { return true; }
  double sliding_variable() const override { return s_; }
  double sliding_band() const override { return p_.reach_band; }

 private:
  SuperTwistingParams p_;
  double u1_ = 0, s_ = 0;
};

}  // namespace sliver::runtime
