// The verify problems (verify::ItoProblem) of the motor-rig loops of paper 000, built from the same
// templated model and law code the simulator runs (plants/motor_rig.hpp, runtime/law_*.hpp) with
// expr::Expr as the scalar; the model's numbers enter as exact constants (docs/runtime.md,
// "Certificates", says what each one proves).
//  * State feedback (regulation, x_d = 0, u = −kᵀx, so the friction compensation T_S,nom sign ω_d is
//    0): dx1 = x2 dt, dx2 = (α x2 + β (u − T_S sign x2)) dt + σ_p dw, for every α, β and friction
//    T_S in [T_S]; V = ½ xᵀ P x with P common to the whole box; the region is the state box minus a
//    box around the origin (where the Itô term and the friction dominate) intersected with
//    |u| ≤ torque limit: the states where the commanded torque is not saturated.
//  * ISMC, the strip case of its certificate (the other cases are runtime/ismc_region.hpp): the true
//    tracking error x̃ = x − x_d over one driving cycle (t in [0, period]) inside |(P x̃)_2| ≤ layer
//    (2 w plus the point law's rounding, ismc_strip_bounds), where the law may set u_S = 0; u = u_FF − kᵀx̂ with x̂ = x − o, o ∈ [Δx_c],
//    and the friction mismatch δ = T_S,nom sign ω_d − T_S sign ω, T_S ∈ [T_S], both taken at their worst
//    in closed form (m · sup_o, T_S(...) = β |m| (K_o + max(−T_lo sign(m) sign ω, −T_hi sign(m) sign ω))
//    with m = (P x̃)_2, K_o = Σ|k_i| δ_i + 1e-9), restricted to |u_FF − kᵀx + T_S,nom sign ω_d| ≤ limit + K_o
//    (implied by the unsaturated torque at x̂), outside a box around x̃ = 0.
#pragma once

#include <Eigen/Dense>
#include <functional>
#include <string>

#include "plants/motor_rig.hpp"
#include "runtime/ismc_region.hpp"
#include "runtime/ismo_region.hpp"
#include "runtime/law_ismc.hpp"
#include "runtime/motor_design.hpp"
#include "verify/ito_problem.hpp"

namespace sliver::runtime {

struct MotorCertificateOptions {
  Eigen::Vector2d state_half_width{1.0, 10.0};    // regulation box (rad, rad/s)
  Eigen::Vector2d exclude_half_width{0.05, 0.5};  // excluded box around 0 (rad, rad/s)
  Eigen::Vector2d error_half_width{0.5, 5.0};     // estimate's tracking-error box of the ISMC problem
  Eigen::Vector2d ismc_exclude_half_width{0.08, 1.0};  // excluded box around x~ = 0 of the ISMC strip
  double min_width = 1e-3;
};

struct LoopProblem {
  verify::ItoProblem problem;
  std::string covers;  // one line: what a proof of `problem` says about the loop
  // Set when `problem` is only one half of the certificate (ISMC: the strip); the other half is this
  // paving, and the loop counts as certified on its certified region only when `problem` is proved.
  std::function<IsmcRegion()> region;
  // The ISMO's paving (runtime/ismo_region.hpp): certified only when it covers every box.
  std::function<IsmoRegion()> ismo_region;
};

LoopProblem state_feedback_problem(const MotorDesign& design, const plants::MotorRigParams& plant,
                                   const Eigen::Vector2d& k, const Eigen::Matrix2d& P, const Eigen::Vector2d& q,
                                   const MotorCertificateOptions& options);

LoopProblem ismc_problem(const MotorDesign& design, const plants::MotorRigParams& plant, const IsmcParams& params,
                         const MotorCertificateOptions& options);

}  // namespace sliver::runtime
