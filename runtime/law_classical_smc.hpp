// Classical first-order sliding mode control with a fixed gain (the "common" SMC of paper 000's
// slides): s = λ (x̂1 − φ_d) + (x̂2 − ω_d), u = (λ ω_d + dω_d/dt − (λ + α_nom) x̂2) / β_nom − η sign(s),
// η constant (sized by the user, for the reproduction for the whole parameter box).
#pragma once

#include "runtime/motor_design.hpp"
#include "runtime/observer_luenberger.hpp"
#include "runtime/simulator.hpp"

namespace sliver::runtime {

class ClassicalSmcLaw : public Controller {
 public:
  ClassicalSmcLaw(MotorDesign design, double lambda, double eta, double reach_band, LuenbergerObserver observer);
  std::string name() const override { return "classical-smc"; }
  double control(const StepInput& in) override;
  void hold(const StepInput& in, double applied) override;
  std::vector<std::string> log_names() const override { return {"phi_hat", "omega_hat", "s", "eta"}; }
  void log_values(double* out) const override;
  bool has_sliding_variable() const override { return true; }
  double sliding_variable() const override { return s_; }
  double sliding_band() const override { return reach_band_; }
  std::vector<double> state_estimate() const override;

  // The gain that dominates the worst case of ṡ over the box along a driving cycle (a sizing rule
  // for the reproduction): |ṡ + β η sign s| < β η must hold for all α, β in the box.
  static double worst_case_gain(const MotorDesign& design, double lambda, double margin);

 private:
  MotorDesign design_;
  double lambda_, eta_, reach_band_;
  LuenbergerObserver observer_;
  double s_ = 0;
};

}  // namespace sliver::runtime
