// The ultimate-bound problem of the boundary-layer laws on the two-input cart pendulum (paper 003),
// built from the same templated plant and law the simulator runs (plants/cart_pendulum.hpp,
// runtime/law_boundary_layer_smc.hpp) with expr::Expr as the scalar.
// States [y, θ, φ1, φ2] (S1 = [y, θ], φ = [ẏ, θ̇] − Σ S1), so ẏ = (Σ S1)_1 + φ1, θ̇ = (Σ S1)_2 + φ2 and
// φ̇ = [ÿ, θ̈](θ, θ̇, u_L + u_NL, w) − Σ [ẏ, θ̇]; parameter w = sin 2t ∈ [−1, 1] (every time, every
// disturbance phase); V = Q2 = ½ φᵀ H2 φ (P = diag(0, H2): V does not depend on S1, so the verifier
// reports it as not positive definite in the whole state, which is expected: it bounds φ only).
// The region: the state box (|y| ≤ Y, |θ| ≤ Θ, |φ_i| ≤ Φ) intersected with Q2 ≥ level. A proof says
// Q̇2 < 0 there for every disturbance: while S1 stays in its box and φ in its box, Q2 decreases until
// Q2 < level, and {Q2 ≤ level} is never left: the ultimate bound of φ is Q2 ≤ level, i.e.
// ‖φ‖ ≤ √(2 level / λ_min(H2)).
#pragma once

#include <string>

#include "plants/cart_pendulum.hpp"
#include "runtime/law_boundary_layer_smc.hpp"
#include "runtime/motor_certificates.hpp"

namespace sliver::runtime {

struct UltimateBoundOptions {
  double y_half_width = 0.5;      // |y| ≤ (m)
  double theta_half_width = 0.75; // |θ| ≤ (rad), inside the paper's |θ| < π/4
  double phi_half_width = 3.0;    // |φ_i| ≤
  double min_width = 1e-4;
};

// Throws std::invalid_argument for a non-positive level.
LoopProblem ultimate_bound_problem(const plants::CartPendulumParams& plant, const BoundaryLayerDesign& design,
                                   const BoundaryLayerGains& gains, double level, const UltimateBoundOptions& options);

// The radius √(2 level / λ_min(H2)) of the ball of φ that contains {Q2 ≤ level}, rounded up.
double ultimate_bound_radius(const BoundaryLayerDesign& design, double level);

}  // namespace sliver::runtime
