// The integrator chain of plants/integrator_chain.hpp as a simulator plant: y = S (noise free),
// tracking error S, logs the perturbation d(t).
#pragma once

#include "plants/integrator_chain.hpp"
#include "runtime/simulator.hpp"

namespace sliver::runtime {

class IntegratorChainPlant : public Plant {
 public:
  explicit IntegratorChainPlant(plants::IntegratorChainParams params) : p_(params) {}
  std::string name() const override { return "integrator-chain"; }
  std::vector<std::string> state_names() const override {
    static const char* names[] = {"s", "s1", "s2", "s3"};
    return {names, names + p_.order};
  }
  std::vector<double> initial_state() const override { return {p_.x0.begin(), p_.x0.begin() + p_.order}; }
  void drift(double t, const double* x, double u, double* dx) const override {
    plants::integrator_chain_drift(p_.order, x, perturbation(t), u, dx);
  }
  int output_dim() const override { return 1; }
  void measure(double, const double* x, double* y) const override { y[0] = x[0]; }
  double tracking_error(double, const double* x) const override { return x[0]; }
  std::vector<std::string> log_names() const override { return {"d"}; }
  void log_values(double t, const double*, double* out) const override { out[0] = perturbation(t); }
  double perturbation(double t) const {
    return plants::chain_perturbation(p_.amplitude, p_.frequency, p_.bias, t);
  }
  const plants::IntegratorChainParams& params() const { return p_; }

 private:
  plants::IntegratorChainParams p_;
};

}  // namespace sliver::runtime
