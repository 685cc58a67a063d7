// Lyapunov equations  A^T P + P A + Q = 0  (LyapunovForm::AtP_PA, continuous-time stability of
// dx/dt = A x with V = x^T P x) and  A P + P A^T + Q = 0  (LyapunovForm::AP_PAt, the dual /
// controllability-Gramian form), with verified enclosures.
//
// What is computed:
//  * P: Bartels-Stewart on Eigen's real Schur form of the midpoint data (round to nearest).
//  * enclosure: an interval matrix proven to contain the exact solution of the equation for every
//    point matrix A in the interval matrix A and Q in Q (interval Krawczyk on the Lyapunov operator
//    in the style of Frommer & Hashemi 2012: the eigendecomposition A ~ V D V^-1 of the midpoint is
//    the preconditioner, V^-1 is enclosed, the residual is enclosed in interval arithmetic, and the
//    Krawczyk operator is proven to map a box into its interior, which also proves the solution
//    unique). For n <= LyapunovOptions::kronecker_fallback_max_n a second method (Krawczyk on the
//    n^2 x n^2 Kronecker form) takes over when the eigenvectors are too ill-conditioned (defective A).
//  * positive_definite: proved / refuted for every symmetric matrix in the enclosure, hence for the
//    exact solution of every symmetric Q in Q (the claims ignore the non-symmetric members of Q).
//  * residual: an upper bound, over all point data in the inputs, of the relative residual
//    ||A^T P + P A + Q||_F / (2 ||A||_F ||P||_F + ||Q||_F) of the float P (the same with the other form).
// The data are first scaled by powers of two to size about 1 (exact; the solution scales back by a
// power of two), so tolerances are relative and no norm overflows (A = -1e160 I is solved).
// No unique solution: std::invalid_argument with a one-line reason, as for bad input, only when it is
// proved (structural.hpp: diagonal blocks of the zero pattern with A_jj = -A_ii^T exactly). When the
// float test merely finds |lambda_i + lambda_j| <= singular_tolerance * ||A||_F and the solution
// cannot be verified either, UndecidedAnswer (undecided.hpp) with the reason.
// All functions here are safe to call in any rounding mode (they open their own rounding scopes).
#pragma once

#include <Eigen/Core>
#include <type_traits>

#include "numerics/eigen_interval.hpp"
#include "synthesis/certainty.hpp"

namespace sliver {

enum class LyapunovForm { AtP_PA, AP_PAt };

struct LyapunovResult {
  Eigen::MatrixXd P;         // float solution for the midpoint data (exactly symmetric)
  IntervalMatrix enclosure;  // proven enclosure when verified; entire intervals otherwise
  bool verified;             // the enclosure (and the existence and uniqueness of P) is proven
  double max_rel_width;      // of the enclosure (see max_relative_width in verified_matrix.hpp)
  Certainty positive_definite;
  double residual;
};

struct LyapunovOptions {
  // Eigenvalue sums |lambda_i + lambda_j| at or below this times ||A||_F mean "no unique solution".
  double singular_tolerance = 1e-10;
  // Krawczyk iterations (each an epsilon-inflation followed by one application of the operator).
  int max_krawczyk_steps = 12;
  // Largest n for which the O(n^6) Kronecker-form verification is tried as a fallback.
  int kronecker_fallback_max_n = 20;
};

LyapunovResult solve_lyapunov(const IntervalMatrix& A, const IntervalMatrix& Q, LyapunovForm form);
LyapunovResult solve_lyapunov(const IntervalMatrix& A, const IntervalMatrix& Q, LyapunovForm form,
                              const LyapunovOptions& options);
// Point data (the inputs are taken as exact doubles).
LyapunovResult solve_lyapunov_point(const Eigen::MatrixXd& A, const Eigen::MatrixXd& Q, LyapunovForm form);
// The convenience overload for Eigen::MatrixXd (and any double-valued Eigen expression such as
// MatrixXd::Identity(n, n)); a template so that mixed calls are not ambiguous.
template <typename DA, typename DQ>
  requires(std::is_same_v<typename DA::Scalar, double> && std::is_same_v<typename DQ::Scalar, double>)
LyapunovResult solve_lyapunov(const Eigen::MatrixBase<DA>& A, const Eigen::MatrixBase<DQ>& Q, LyapunovForm form) {
  return solve_lyapunov_point(Eigen::MatrixXd(A), Eigen::MatrixXd(Q), form);
}

// The float solve alone (Bartels-Stewart), for symmetric or general Q. Throws std::invalid_argument
// for bad sizes, non-finite entries or no unique solution.
Eigen::MatrixXd solve_lyapunov_float(const Eigen::MatrixXd& A, const Eigen::MatrixXd& Q, LyapunovForm form,
                                     double singular_tolerance = 1e-10);

// Is every matrix in the interval matrix A Hurwitz (all eigenvalues in Re < 0)? proved: a point
// matrix P > 0 with A^T P + P A < 0 for all A in the box (P from A_mid^T P + P A_mid = -I, after
// scaling A by a power of two); refuted: A is exactly 0, or A^T P + P A < 0 proven for all A while P
// is proven not positive definite (then, by the inertia theorem, every A in the box has an
// eigenvalue with Re > 0); unknown otherwise.
Certainty prove_hurwitz(const IntervalMatrix& A);

}  // namespace sliver
