// Interval-based sliding mode observer (ISMO) of paper 000 for the motor rig, with the parameters
// α, β appended as states (cascaded structure).
//
// State stage (n = 2, y = φ + noise):
//   dx̂/dt = Â x̂ + B̂ u + H_p e_m + κ h_s sign([e_m]),  Â = A(α̂), B̂ = B(β̂), e_m = y − C x̂,
//   [e_m] = e_m + [Δy_m], κ = P⁻¹Cᵀ (as computed in double).
//   H_p and P are robust (ismo_robust_gains): one P ≻ 0 with (A(α) − H_p C)ᵀP + P(A(α) − H_p C) + Q ⪯ 0
//   for every α of [α], found by the SDP and proved in interval arithmetic; so the simulation and the
//   certificate (runtime/ismo_certificate.hpp) use the same H_p and P.
//   h_s is recomputed every sample by the three-case interval rule (IsmoRule), applied to
//   L V < −q |e1| with V = ½ eᵀPe, e = x − x̂ ∈ [e] = ([e_m], [Δx_e,2]) (the unmeasured velocity
//   error is bounded by the design interval [Δx_e,2]), [x2] = x̂2 + [e2]:
//     [V̇_a] = [e]ᵀP((Â − H_pC)[e] + (𝔸 − Â)[x] + (𝔹 − B̂)u + [d]),  [M] = −([e]ᵀPκ)·sign([e_m]),
//     [c] = −[V̇_a] − q|[e_m]| − [T],  T = ½ tr(GᵀPG), G = [G_p, −H_p G_m√Ts] (G_m per sample),
//     h_s = sup([M]⁺[c]) + ε if sup[M] < 0, else 0 (one output: [M] has a sign exactly when [e_m] has).
//   The applied h_s is then kept in [0, h_max] and below the one-step bound |e_m| / (|κ_1| Ts) that keeps
//   the sampled injection from overshooting (a discrete-time implementability limit, docs/runtime.md).
// Parameter stage (α̇ = β̇ = 0 appended): the velocity injection ν = (H_p e_m + κ h_s sign)_2
//   equals (α − α̂)ω + (β − β̂)u + d once the state stage slides; with ν̄ its low-pass (time constant
//   τ), [α̂, β̂] follow the normalised gradient θ̂̇_i = γ s_i² φ_i ν̄ / (ν_0² + Σ_j s_j² φ_j²),
//   φ = [ω̂, u], s = the widths of [α], [β], projected onto [α] × [β].
// Units: rad, rad/s, N·m, s.
#pragma once

#include <Eigen/Dense>

#include "numerics/interval.hpp"
#include "runtime/motor_design.hpp"
#include "runtime/simulator.hpp"

namespace sliver::runtime {

struct IsmoParams {
  Eigen::Matrix2d Q = Eigen::Matrix2d::Identity();  // Q of the robust observer synthesis
  double gain_weight = 1e-3;    // weight of the gain size in the synthesis (RobustLyapunovOptions)
  double q = 0.1;               // rate in L V < −q |e1|
  double epsilon = 1e-3;
  double delta_y = 1.5e-3;      // [Δy_m] = [−δ, δ] (3 σ of the angle noise)
  double delta_e2 = 0.5;        // [Δx_e,2] (rad/s)
  double process_noise = 0.05;  // G_p(2,2)
  double measurement_noise = 5e-4;  // G_m per sample (rad)
  double h_max = 1000.0;       // large: the one-step bound is the binding limit of h_s
  double gamma = 1.0;           // adaptation rate γ (1/s)
  double filter_time = 0.05;    // τ of the ν low-pass (s)
  double nu0 = 1.0;             // ν_0 of the normalisation (rad/s²)
  Eigen::Vector2d x0 = Eigen::Vector2d::Zero();
  double alpha0 = 1.5, beta0 = 60.0;  // initial parameter estimates (box midpoints)
};

struct IsmoGains {
  Eigen::Matrix2d P;   // exactly symmetric
  Eigen::Vector2d Hp;  // H_p
  double margin = 0;   // proved lower bound of λ_min(−((A − H_pC)ᵀP + P(A − H_pC) + Q)) over [α]
};

// The robust observer design over [α] of `design` (the family A(α) − H_p C is affine in α: the two
// vertices cover the box). Throws std::invalid_argument when the synthesis does not prove a P.
IsmoGains ismo_robust_gains(const MotorDesign& design, const Eigen::Matrix2d& Q, double gain_weight);

// The rule's inputs: the point law passes its doubles as degenerate intervals; the certificate's
// paving passes boxes (inclusion isotone: a box's result contains every point's).
struct IsmoRuleInputs {
  Interval e_m, omega_hat, alpha_hat, beta_hat, u;
  Interval sign_wd;  // sign ω_d of the friction compensation
};

struct IsmoRuleOutput {
  Interval em;       // [e_m] = e_m + [Δy_m]
  Interval m, c;     // [M], [c]
  int sign = 0;      // definite sign of [em] (0: contains 0)
  double h = 0;      // sup([c]/[M]) + ε when sup[M] < 0, else 0 (before clipping)
};

class IsmoRule {
 public:
  IsmoRule(const MotorDesign& design, const IsmoParams& params, const IsmoGains& gains);
  // Caller holds an UpwardRounding scope. ts: the sample time (enters T through G_m √Ts).
  IsmoRuleOutput operator()(const IsmoRuleInputs& in, double ts) const;
  // The clipping bound of the applied h_s as the law computes it: min(h_max, |e_m| / (|κ_1| ts)).
  double clip(double e_m, double ts) const;
  const Eigen::Vector2d& kappa() const { return kappa_; }
  const IsmoGains& gains() const { return gains_; }
  Interval p_kappa(int i) const { return i == 0 ? r0_ : r1_; }
  const MotorDesign& design() const { return design_; }
  // The diffusion G = [G_p, −H_p G_m √Ts] (rows: e1, e2) of the error.
  Eigen::Matrix2d diffusion(double ts) const;

 private:
  MotorDesign design_;
  IsmoParams params_;
  IsmoGains gains_;
  Eigen::Vector2d kappa_;  // P⁻¹Cᵀ in double
  Interval r0_, r1_;       // Pκ enclosed: eᵀPκ = r0 e1 + r1 e2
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
  const Eigen::Matrix2d& P() const { return gains_.P; }
  const Eigen::Vector2d& Hp() const { return gains_.Hp; }
  const IsmoGains& gains() const { return gains_; }
  const IsmoParams& params() const { return params_; }
  const MotorDesign& design() const { return design_; }
  double alpha_hat() const { return alpha_; }
  double beta_hat() const { return beta_; }
  double last_h_s() const { return h_s_; }

 private:
  MotorDesign design_;
  IsmoParams params_;
  IsmoGains gains_;
  IsmoRule rule_;
  Eigen::Vector2d x_;
  double alpha_, beta_, nu_filtered_ = 0, h_s_ = 0, e_m_ = 0;
};

}  // namespace sliver::runtime
