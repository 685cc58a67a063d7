// Verify specs (issue 3 §4: states, params, drift, diffusion, P, q, exclude, constraints) of the
// motor-rig closed loops of paper 000, for `sliver verify` / `sliver pave`.
//  * State feedback (regulation, x_d = 0): dx = (A(α) − B(β)kᵀ)x dt + G_p dw over [α] × [β],
//    V = ½xᵀPx; the box around the origin where the Itô term dominates is excluded.
//  * ISMC (tracking-error coordinates e = x − x_d over one driving cycle, t ∈ [0, P]): the drift with
//    u = u_FF − kᵀx + u_S, u_S the point form (Δx_c = 0, both x̃_i nonzero) of the three-case rule in
//    closed form: with m = (Pe)_2, Y = e2 + ω_d, N = −(Pe)_1 e2 − qᵀ|e| − T, r the linear part,
//      m < 0: u_S = max(H⁺/β_lo, H⁺/β_hi) − r + 2ε,  H⁺ = N/m + dω_d/dt − min(α_lo Y, α_hi Y),
//      m > 0: u_S = min(H⁻/β_lo, H⁻/β_hi) − r − 2ε,  H⁻ = N/m + dω_d/dt − max(α_lo Y, α_hi Y),
//    restricted (constraint) to |m| ≥ w_m, the boundary layer width the control-error box [Δx_c]
//    gives (inside it the runtime law sets u_S = 0). Friction mismatch is not in the spec.
#pragma once

#include <Eigen/Dense>
#include <nlohmann/json.hpp>

#include "runtime/motor_design.hpp"

namespace sliver::runtime {

struct MotorSpecOptions {
  Eigen::Vector2d state_half_width{1.0, 10.0};    // regulation box (rad, rad/s)
  Eigen::Vector2d exclude_half_width{0.01, 0.1};  // excluded box around 0
  Eigen::Vector2d error_half_width{0.5, 5.0};     // tracking-error box of the ISMC spec
};

nlohmann::json state_feedback_spec(const MotorDesign& design, const Eigen::Vector2d& k, const Eigen::Matrix2d& P,
                                   const Eigen::Vector2d& q, double process_noise, const MotorSpecOptions& options);

nlohmann::json ismc_spec(const MotorDesign& design, const Eigen::Vector2d& k, const Eigen::Vector3d& S,
                         const Eigen::Matrix2d& P, const Eigen::Vector2d& q, double epsilon,
                         const Eigen::Vector2d& delta_xc, double process_noise, const MotorSpecOptions& options);

}  // namespace sliver::runtime
