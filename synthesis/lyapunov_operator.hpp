// The machinery behind synthesis/lyapunov.hpp and synthesis/riccati.hpp: a float Bartels-Stewart
// solver of  M X + X M^T = C  and a verified enclosure of the correction E solving
//     M E + E M^T = R0 + E G E          (G absent: the linear Lyapunov case)
// for interval (ball) data M, R0, G, near E = 0. A Lyapunov equation A^T P + P A + Q = 0 is the case
// M = A^T, R0 = -(Q + M P~ + P~ M^T) for a float P~; the Riccati residual map is the case
// M = (A - G X~)^T, R0 = -F(X~) (see riccati.cpp).
//
// Proof: E = V Y V^T with V the (complex) eigenvectors of mid(M) (conjugate pairs made exact
// conjugates, conj(V) = V Pi), M V = V D + F exactly, and H = V^-1 F, so that the equation in Y reads
//     D Y + Y D + H Y + Y H^T = V^-1 R0 V^-T + S G^ S,   S = (Y + Pi conj(Y) Pi^T)/2,  G^ = V^T G V,
// where E = Re(V Y V^T) = V S V^T is the real correction. The Krawczyk operator with the diagonal
// preconditioner (d_i + d_j)^-1,
//     K(Y) = ( V^-1 R0 V^-T - H Y - Y H^T + <0, 2 |S| |G^| |S|> ) ./ (d_i + d_j),
// evaluated in ball arithmetic over a box [Y] (a product of complex discs) and found strictly inside
// [Y] proves a unique zero in [Y]: existence by Brouwer (K encloses the fixed-point map on [Y]), and
// uniqueness because the radius of K bounds the comparison operator of the map's differences
// (|H| . + . |H|^T and |S(D)| |G^| |S| + |S| |G^| |S(D)|, both <= the terms above) applied to rad [Y],
// so that operator has spectral radius < 1 (as in Rump's theorem on the linear case).
// V^-1 is enclosed from a float inverse W and ||I - W V|| < 1; every product is a ball product.
// Fallback: the same operator in the n^2 x n^2 Kronecker form with a float inverse as preconditioner.
#pragma once

#include <Eigen/Core>
#include <string>

#include "synthesis/ball_matrix.hpp"
#include "synthesis/lyapunov.hpp"

namespace sliver::lyapunov_detail {

// Solves M X + X M^T = C (round to nearest). Throws std::invalid_argument when M has eigenvalues
// with |lambda_i + lambda_j| <= singular_tolerance * ||M||_F.
Eigen::MatrixXd solve_mx_xmt(const Eigen::MatrixXd& M, const Eigen::MatrixXd& C, double singular_tolerance);

// A tight enclosure of  F = Q + M X + X M^T - X G X  for the point matrix X (symmetric) and all
// data in the balls, with G = B W B^T given by its factors (B == nullptr: G = W; W == nullptr: no
// quadratic term). The point parts are evaluated with error-free split products and distillation,
// so for point data the radius is far below the rounding error of a plain evaluation (keeping G
// factored avoids the rounding error of forming B R^-1 B^T). Safe in any rounding mode.
ball::RealBall riccati_residual(const ball::RealBall& M, const Eigen::MatrixXd& X, const ball::RealBall& Q,
                                const ball::RealBall* B, const ball::RealBall* W);

struct CorrectionEnclosure {
  bool verified = false;
  ball::RealBall E;     // valid when verified
  std::string failure;  // why not, when not verified
};

// Safe in any rounding mode. g == nullptr: linear equation.
CorrectionEnclosure enclose_correction(const ball::RealBall& M, const ball::RealBall& R0, const ball::RealBall* g,
                                       const LyapunovOptions& options);

// [upward] Proves every matrix in the ball Hurwitz (see prove_hurwitz in lyapunov.hpp).
Certainty prove_hurwitz(const ball::RealBall& A);

}  // namespace sliver::lyapunov_detail
