// Interval-based sliding mode control (ISMC) of paper 000: u = u_FF + u_FB + u_S with
// u_FF = S·w, u_FB = −kᵀx̂, u_S = ηᵀ sign([x̃]), the switching amplitudes η_i recomputed at every
// sample in interval arithmetic (inside an UpwardRounding scope) by the three-case rule of paper 000:
//   [x] = x̂ + [Δx_c] (true-state enclosure), [x̃] = [x] − x_d, V = ½ x̃ᵀ P x̃,
//   [V̇_a] = [x̃]ᵀ P (𝔸[x] + 𝔹(u_FF − kᵀx̂ + [δ]) + [d] − ẋ_d)  (the slide's formula with x → [x], the
//            applied u_FB = −kᵀx̂ and disturbance enclosures: matched [δ], unmatched [d]; docs/runtime.md),
//   [M] = (𝔹ᵀ P |[x̃]|)ᵀ, [M]⁺ = ([M]ᵀ[M])⁻¹[M]ᵀ, [c] = −[V̇_a] − qᵀ abs([x̃]) − [T],
//   T = ½ tr(G_pᵀ P G_p) (the Itô trace term),
//   η_i = sup([M]⁺_i [c]) + ε if sup([M]_i) < 0;  inf([M]⁺_i [c]) − ε if inf([M]_i) > 0;  else 0.
// Guarantee (tested by brute force): whenever some η_i is not in the "else" case, every point
// x ∈ [x], (α, β) in the box, δ ∈ [δ], d ∈ [d] satisfies
// L V = x̃ᵀP(Ax + B(u_FF − kᵀx̂ + δ + u_S) + d − ẋ_d) + T
// ≤ −qᵀ|x̃| − ε Σ_i |M_i|.  Single input.
#pragma once

#include <Eigen/Dense>
#include <array>
#include <cmath>

#include "numerics/eigen_interval.hpp"
#include "plants/model_scalar.hpp"
#include "runtime/motor_design.hpp"
#include "runtime/observer_luenberger.hpp"
#include "runtime/simulator.hpp"

namespace sliver::runtime {

// One evaluation of the three-case rule (general n, single input).
struct IsmcProblem {
  IntervalMatrix A;          // 𝔸 (n × n)
  IntervalVector B;          // 𝔹 (n)
  Interval matched_disturbance{0.0};  // [δ]: d = B·δ enters with the input
  IntervalVector disturbance;  // unmatched [d] (n), or empty
  Eigen::MatrixXd P;         // n × n, symmetric positive definite
  Eigen::VectorXd k, q;      // feedback gain and rate vector (q_i > 0)
  double epsilon = 0.0;      // ε ≥ 0
  Interval ito_trace{0.0};   // [T]
  Eigen::VectorXd x_hat, delta_xc, xd, xd_dot;  // estimate, half-widths of [Δx_c], reference
  double u_ff = 0.0;
};

enum class IsmcCase { negative, positive, none };

struct IsmcAmplitudes {
  Eigen::VectorXd eta;            // η_i
  IntervalVector eta_range;       // [M]⁺_i [c] ± ε (0 in the "else" case): η_i of every point problem inside
                                  // an enclosure problem (below) lies in it
  std::vector<IsmcCase> cases;    // which of the three cases gave η_i
  Eigen::VectorXd sign_s;         // definite_sign([x̃_i])
  double u_switch = 0.0;          // ηᵀ sign([x̃])
  IntervalVector x_tilde, m;      // [x̃] and [M]
  Interval c;                     // −[V̇_a] − qᵀabs([x̃]) − [T]
  bool active() const;            // some η_i from a definite case: the guarantee holds
};

// Opens its own UpwardRounding scope.
IsmcAmplitudes ismc_amplitudes(const IsmcProblem& problem);

// The rule's inputs as intervals: [x̃], the true-state enclosure [x], the input without u_S
// ([u_FF − kᵀx̂ + δ]) and ẋ_d. ismc_amplitudes(problem) builds them from the point problem and calls the
// overload below; a certificate calls it with enclosures over a box of estimates and times. By inclusion
// isotonicity every interval the point law computes (and so [M], [c] and η) lies in the one computed
// from an enclosure that contains the point law's inputs.
struct IsmcInputs {
  IntervalVector x_tilde, x, xd_dot;
  Interval input;
};
IsmcInputs ismc_inputs(const IsmcProblem& problem);  // caller holds an UpwardRounding scope
// Uses A, B, disturbance, P, q, epsilon, ito_trace of `problem`; opens its own UpwardRounding scope.
IsmcAmplitudes ismc_amplitudes(const IsmcProblem& problem, const IsmcInputs& inputs);

struct IsmcParams {
  Eigen::Vector2d k;
  Eigen::Vector3d S;
  Eigen::Matrix2d P;
  Eigen::Vector2d q;
  double epsilon = 0.01;
  Eigen::Vector2d delta_xc{1e-3, 0.05};  // [Δx_c] = [−δ, δ]
  Eigen::Matrix2d G_p = Eigen::Matrix2d::Zero();
};

// The rig's constant part of the problem (𝔸, 𝔹, P, k, q, ε, [T]); the law fills in the rest each sample.
IsmcProblem ismc_rig_problem(const MotorDesign& design, const IsmcParams& params);

class IsmcLaw : public Controller {
 public:
  IsmcLaw(MotorDesign design, IsmcParams params, LuenbergerObserver observer);
  std::string name() const override { return "ismc"; }
  double control(const StepInput& in) override;
  void hold(const StepInput& in, double applied) override;
  std::vector<std::string> log_names() const override {
    return {"phi_hat", "omega_hat", "s1", "s2", "eta1", "eta2", "u_s"};
  }
  void log_values(double* out) const override;
  // Reaching: the tracking error lies inside the control-error box, |x̃_i| ≤ δ_i for all i.
  bool has_sliding_variable() const override { return true; }
  double sliding_variable() const override { return reach_measure_; }
  double sliding_band() const override { return 1.0; }
  std::vector<double> state_estimate() const override;
  const IsmcAmplitudes& last() const { return last_; }
  const MotorDesign& design() const { return design_; }
  const IsmcParams& params() const { return params_; }
  // The interval problem the law solves at time t for estimate x̂ (exposed for tests and the bench).
  IsmcProblem problem_at(double t, const Eigen::Vector2d& x_hat) const;

 private:
  MotorDesign design_;
  IsmcParams params_;
  LuenbergerObserver observer_;
  IsmcProblem base_;
  IsmcAmplitudes last_;
  double reach_measure_ = 0;
};

}  // namespace sliver::runtime
