// Small linear-algebra tools of the runtime layer for the motor-rig designs of paper 000:
// pole placement for the rig's structure A(α) = [[0, 1], [0, α]], B(β) = [0, β], C = [1, 0], a local
// Lyapunov solve, the robust P of the state feedback over the parameter box, and the Itô trace term
// T = ½ tr(Gᵀ P G) as an interval.
#pragma once

#include <Eigen/Dense>
#include <complex>
#include <vector>

#include "numerics/interval.hpp"

namespace sliver::runtime {

Eigen::Matrix2d motor_A(double alpha);
Eigen::Vector2d motor_B(double beta);

// k with eig(A(α) − B(β) kᵀ) = {p1, p2} (real poles): s² + (β k2 − α) s + β k1.
Eigen::Vector2d place_motor_feedback(double alpha, double beta, double p1, double p2);
// L with eig(A(α) − L C) = {p1, p2}: s² + (l1 − α) s + (l2 − l1 α).
Eigen::Vector2d place_motor_observer(double alpha, double p1, double p2);

// Extended-state observer of the rig (disturbance δ appended, ω̇ = α ω + β (u + δ), δ̇ = 0):
// A = [[0,1,0],[0,α,β],[0,0,0]], B = [0,β,0], C = [1,0,0]; gain L for the triple pole `pole` < 0.
Eigen::Matrix3d motor_eso_A(double alpha, double beta);
Eigen::Vector3d motor_eso_B(double beta);
Eigen::Vector3d place_motor_eso(double alpha, double beta, double pole);

// P with AᵀP + PA + Q = 0 (form "AtP+PA", the one paper 000's V̇ needs). Throws std::invalid_argument
// when the equation has no unique solution. Uses synthesis' solve_lyapunov when that layer exists;
// until then a Kronecker-product solve (n ≤ 6 here), symmetrised.
Eigen::MatrixXd lyapunov_AtP_PA(const Eigen::MatrixXd& A, const Eigen::MatrixXd& Q);

// The P ≻ 0 of synthesis' robust_lyapunov (DSDP, then proved in interval arithmetic) common to the
// closed loops A(α) − B(β)kᵀ at the four vertices of [α] × [β], with AᵢᵀP + PAᵢ + I ⪯ 0 at each (the
// family is affine in (α, β), so the vertices cover the box; the same P as `sliver synth robust-lyap`
// for that family). Throws std::invalid_argument when no common P is proved.
Eigen::Matrix2d motor_robust_lyapunov(const Eigen::Vector2d& k, double alpha_lo, double alpha_hi, double beta_lo,
                                      double beta_hi);

// Enclosure of ½ tr(Gᵀ P G) (caller holds an UpwardRounding scope).
Interval ito_trace_term(const Eigen::MatrixXd& G, const Eigen::MatrixXd& P);

// The shortest text for a vector of doubles in messages.
std::vector<double> to_std(const Eigen::VectorXd& v);

}  // namespace sliver::runtime
