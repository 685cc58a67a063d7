// Interval-based sliding mode observer (ISMO) of paper 000 for the motor rig, with the parameters
// α, β appended as states (cascaded structure).
//
// State stage (n = 2, y = φ + noise):
//   dx̂/dt = Â x̂ + B̂ u + H_p e_m + P⁻¹ Cᵀ h_s sign([e_m]),  Â = A(α̂), B̂ = B(β̂), e_m = y − C x̂,
//   [e_m] = e_m + [Δy_m]. P solves ÃᵀP + PÃ + Q = 0 for Ã = A(α_nom) − H_p C (the form under which the sliding correction cancels in dV/dt; docs/runtime.md).
//   h_s is recomputed every sample by the three-case interval rule of the ISMC, applied to
//   L V < −q |[e_m]| with V = ½ eᵀPe, e = x − x̂ ∈ [e] = ([e_m], [Δx_e,2]) (the unmeasured velocity
//   error is bounded by the design interval [Δx_e,2]), [x] = x̂ + [e]:
//     [V̇_a] = [e]ᵀP((Â − H_pC)[e] + (𝔸 − Â)[x] + (𝔹 − B̂)u + [d]),  [M] = −[e_m]·sign([e_m]),
//     [c] = −[V̇_a] − q|[e_m]| − [T],  T = ½ tr(GᵀPG), G = [G_p, −H_p G_m√Ts] (G_m per sample),
//     h_s = sup([M]⁺[c]) + ε if sup[M] < 0, else 0.
//   h_s is then kept in [0, h_max] and below the one-step bound |e_m| / ((P⁻¹Cᵀ)_1 Ts) that keeps the
//   sampled injection from overshooting (a discrete-time implementability limit, docs/runtime.md).
// Parameter stage (α̇ = β̇ = 0 appended): the velocity injection ν = (H_p e_m + P⁻¹Cᵀh_s sign)_2
//   equals (α − α̂)ω + (β − β̂)u + d once the state stage slides; with ν̄ its low-pass (time constant
//   τ), [α̂, β̂] follow the normalised gradient θ̂̇_i = γ s_i² φ_i ν̄ / (ν_0² + Σ_j s_j² φ_j²),
//   φ = [ω̂, u], s = the widths of [α], [β], projected onto [α] × [β].
#pragma once

#include <Eigen/Dense>

#include "runtime/motor_design.hpp"
#include "runtime/simulator.hpp"

namespace sliver::runtime {

struct IsmoParams {
  double pole = -30.0;          // double pole of Ã = A(α_nom) − H_p C
  Eigen::Matrix2d Q = Eigen::Matrix2d::Identity();
  double q = 0.1;               // rate in L V < −q |[e_m]|
  double epsilon = 1e-3;
  double delta_y = 1.5e-3;      // [Δy_m] = [−δ, δ] (3 σ of the angle noise)
  double delta_e2 = 0.5;        // [Δx_e,2] (rad/s)
  double process_noise = 0.05;  // G_p(2,2)
  double measurement_noise = 5e-4;  // G_m per sample (rad)
  double h_max = 50.0;
  double gamma = 1.0;           // adaptation rate γ (1/s)
  double filter_time = 0.05;    // τ of the ν low-pass (s)
  double nu0 = 1.0;             // ν_0 of the normalisation (rad/s²)
  Eigen::Vector2d x0 = Eigen::Vector2d::Zero();
  double alpha0 = 1.5, beta0 = 60.0;  // initial parameter estimates (box midpoints)
};

class IsmoMonitor : public Monitor {
 public:
  IsmoMonitor(MotorDesign design, IsmoParams params);
  std::string name() const override { return "ismo"; }
  std::vector<std::string> log_names() const override {
    return {"phi_hat", "omega_hat", "alpha_hat", "beta_hat", "h_s", "e_m"};
  }
  void log_values(double* out) const override;
  std::vector<double> state_estimate() const override { return {x_(0), x_(1)}; }
  void advance(const StepInput& in, double u) override;
  const Eigen::Matrix2d& P() const { return P_; }
  const Eigen::Vector2d& Hp() const { return Hp_; }
  double alpha_hat() const { return alpha_; }
  double beta_hat() const { return beta_; }
  double last_h_s() const { return h_s_; }

 private:
  MotorDesign design_;
  IsmoParams params_;
  Eigen::Vector2d Hp_, x_;
  Eigen::Matrix2d P_;
  Eigen::Vector2d pinv_ct_;
  double alpha_, beta_, nu_filtered_ = 0, h_s_ = 0, e_m_ = 0;
};

}  // namespace sliver::runtime
