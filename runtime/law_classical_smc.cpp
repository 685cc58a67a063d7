#include "runtime/law_classical_smc.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "plants/motor_rig.hpp"

namespace sliver::runtime {

ClassicalSmcLaw::ClassicalSmcLaw(MotorDesign design, double lambda, double eta, double reach_band,
                                 LuenbergerObserver observer)
    : design_(design), lambda_(lambda), eta_(eta), reach_band_(reach_band), observer_(std::move(observer)) {}

double ClassicalSmcLaw::control(const StepInput& in) {
  const auto ref = design_.reference(in.t);
  const Eigen::Vector2d x = observer_.estimate().head<2>();
  s_ = lambda_ * (x(0) - ref.xd(0)) + (x(1) - ref.xd(1));
  const double u_eq =
      (lambda_ * ref.xd(1) + ref.xd_dot(1) - (lambda_ + design_.alpha_nominal) * x(1)) / design_.beta_nominal;
  return u_eq - eta_ * plants::sign_of(s_);
}

void ClassicalSmcLaw::hold(const StepInput& in, double applied) {
  observer_.advance(in.y[0], applied, in.sample_time);
}

void ClassicalSmcLaw::log_values(double* out) const {
  out[0] = observer_.estimate()(0);
  out[1] = observer_.estimate()(1);
  out[2] = s_;
  out[3] = eta_;
}

std::vector<double> ClassicalSmcLaw::state_estimate() const {
  return {observer_.estimate()(0), observer_.estimate()(1)};
}

double ClassicalSmcLaw::worst_case_gain(const MotorDesign& d, double lambda, double margin) {
  // ṡ = (λ + α) ω − (β/β_n)(λ + α_n) ω + (β/β_n − 1)(λ ω_d + dω_d/dt) + β d̃ − β η sign s, with
  // ω ≈ ω_d ∈ [0, Ω], dω_d/dt ∈ [−Ωπ/P, Ωπ/P], |d̃| ≤ T_S,nom + T_S,hi.
  const double omega_max = d.cycle.peak_rate;
  const double accel_max = d.cycle.peak_rate * std::numbers::pi / d.cycle.period;
  double worst = 0;
  for (double a : {d.alpha_lo, d.alpha_hi})
    for (double b : {d.beta_lo, d.beta_hi}) {
      const double ratio = b / d.beta_nominal;
      const double model = std::abs(lambda + a - ratio * (lambda + d.alpha_nominal)) * omega_max;
      const double scale = std::abs(ratio - 1.0) * (lambda * omega_max + accel_max);
      const double friction = b * (d.friction_compensation + d.friction_hi);
      worst = std::max(worst, (model + scale + friction + margin) / b);
    }
  return worst;
}

}  // namespace sliver::runtime
