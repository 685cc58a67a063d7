// HOSM neurocontrol of paper 001: the super-twisting law on a signed sliding variable built from the
// DNN observer's estimate,
//   S = cᵀ (x̂ − x*(t)),   u = −(W ∫ sign S dτ + λ |S|^{1/2} sign S),
// with x̂ from DnnObserver (fed the measured y and the applied input) and x* a ReferenceTrajectory.
// The paper's S = ½‖x* − x̂‖² is never negative, so its sign cannot drive a super-twisting law;
// cᵀ(x̂ − x*) has relative degree one through the observer when cᵀ W2 φ(x̂) ≠ 0.
// The integral term is kept inside [u_lo, u_hi] (anti-windup) so that a saturated input does not
// accumulate; sign(0) = 0; the integral advances by Ts·sign S at each sample.
#pragma once

#include <memory>
#include <vector>

#include "runtime/dnn_observer.hpp"
#include "runtime/dnn_reference.hpp"
#include "runtime/simulator.hpp"

namespace sliver::runtime {

struct DnnDesign;

struct HosmNeuroParams {
  Eigen::VectorXd c;            // sliding direction
  double W = 5.0;               // integral (twisting) gain
  double lambda = 2.0;          // proportional gain of |S|^{1/2}
  double u_lo = -1e300, u_hi = 1e300;  // input range of the integral's anti-windup
  double band = 0.01;           // |S| ≤ band: the reaching-time band
  // The plant-state estimate from the observer state z: x̂_p = z_{map[p]}, or, where map[p] = −1,
  // x̂_p = ∫ z_{integrate_from} dt from 0 (a cyclic coordinate the observer does not carry).
  // Empty: x̂ = z.
  std::vector<int> map;
  int integrate_from = -1;
};

class HosmNeuroLaw : public Controller {
 public:
  HosmNeuroLaw(DnnObserver observer, std::shared_ptr<const ReferenceTrajectory> reference, HosmNeuroParams p);
  std::string name() const override { return "hosm-neuro"; }
  double control(const StepInput& in) override;
  void hold(const StepInput& in, double applied) override;
  std::vector<std::string> log_names() const override;
  void log_values(double* out) const override;
  bool has_sliding_variable() const override { return true; }
  double sliding_variable() const override { return s_; }
  double sliding_band() const override { return p_.band; }
  std::vector<double> state_estimate() const override;
  const DnnObserver& observer() const { return obs_; }
  // The design the observer came from (nominal weights, Riccati verdicts), when it was built by one.
  void set_design(std::shared_ptr<const DnnDesign> d) { design_ = std::move(d); }
  const std::shared_ptr<const DnnDesign>& design() const { return design_; }
  // x̂ in plant coordinates (see HosmNeuroParams::map).
  Eigen::VectorXd plant_estimate() const;

 private:
  DnnObserver obs_;
  std::shared_ptr<const ReferenceTrajectory> ref_;
  HosmNeuroParams p_;
  std::shared_ptr<const DnnDesign> design_;
  Eigen::VectorXd last_ref_;  // x*(t_k) of the last control call
  double integral_ = 0, s_ = 0, u_ = 0, integrated_ = 0;
};

}  // namespace sliver::runtime
