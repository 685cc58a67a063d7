// Continuous-time algebraic Riccati equations with verified enclosures.
//
//  * CARE (LQR):  A^T X + X A - X B R^-1 B^T X + Q = 0, the stabilizing solution (A - B R^-1 B^T X
//    Hurwitz), gain K = R^-1 B^T X for the law u = -K x (the LQR cost integral of x^T Q x + u^T R u).
//  * The DNN-observer condition of paper 001 (eq. 17):  P A + A^T P + P R P + Q = 0 with R >= 0,
//    Q > 0 (note the plus sign), feasible when it has a positive definite solution.
// Both are the equation  A^T X + X A - X G X + Q = 0  (G = B R^-1 B^T, resp. G = -R) with the
// Hamiltonian  H = [[A, -G], [-Q, -A^T]]: the float solution spans the stable invariant subspace of H
// (for the CARE first from the matrix sign function of H; otherwise, and when that does not settle
// on a stabilizing solution, the complex Schur form reordered by Givens swaps, X = U21 U11^-1),
// refined by Newton's method (Kleinman's iteration in correction form, each step a Lyapunov solve).
// Verification: interval Krawczyk on the residual map with the Lyapunov machinery for the Frechet
// derivative E -> (A - G X)^T E + E (A - G X) (synthesis/lyapunov_operator.hpp), which proves a
// unique solution inside the enclosure; then a verified Lyapunov certificate proves A - G X Hurwitz
// for every X in the enclosure ("stabilizing": proved), so the enclosed solution is the stabilizing
// one, hence symmetric, and positive definiteness is decided on the enclosure's symmetric members.
// Interval data: every claim holds for all point data (A, B, Q, R) in the input intervals (symmetric
// Q, R). All functions are safe to call in any rounding mode.
// Scaling: the data are scaled by powers of two (power_scaling.hpp) before anything is computed, so
// the float tolerances are relative to balanced data (Q = 1e12 I, R = 1e-10 or A = -1e200 are solved).
// Negative answers are proofs: NoStabilizingSolution only for a proved reason (structural.hpp), an
// infeasible DNN condition only with a proof; a failed float method without such a proof is an
// UndecidedAnswer (undecided.hpp) / an unknown feasibility with the reason.
#pragma once

#include <Eigen/Core>
#include <stdexcept>
#include <string>
#include <type_traits>

#include "numerics/eigen_interval.hpp"
#include "synthesis/certainty.hpp"
#include "synthesis/lyapunov.hpp"

namespace sliver {

// A well-formed CARE without a stabilizing solution (what() is the one-line reason).
class NoStabilizingSolution : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct RiccatiOptions {
  // Hamiltonian eigenvalues with |Re lambda| <= this times ||H||_F (of the scaled data) are near the
  // imaginary axis: a float solution is then only reported when it is verified and proved
  // stabilizing. (An eigenvalue pair that meets on the axis splits by about sqrt(eps) ||H|| in
  // floating point, so margins below ~1e-8 relative cannot be told apart from the boundary case.)
  double imaginary_axis_tolerance = 1e-8;
  // The float PBH test named in an undecided answer: a mode lambda of A with Re lambda >= -tol ||A||_F
  // looks uncontrollable when sigma_min([A - lambda I, B]) <= tol ||[A, B]||_F (a hint, not a proof).
  double stabilizability_tolerance = 1e-9;
  // sigma_min(U11) below this (U has orthonormal columns) means "the stable subspace is not a graph".
  double graph_tolerance = 1e-10;
  // Newton (Kleinman) refinement steps after the Schur solve; stops early when the residual stalls.
  int newton_steps = 3;
  LyapunovOptions lyapunov;
};

struct CareResult {
  Eigen::MatrixXd X;         // float stabilizing solution (midpoint data), exactly symmetric
  IntervalMatrix enclosure;  // proven to contain the solution when verified; entire otherwise
  bool verified;
  double max_rel_width;
  Certainty positive_definite;
  Certainty stabilizing;     // A - G X Hurwitz for all X in the enclosure (and all data)
  // Upper bound of ||A^T X + X A - X G X + Q||_F / (||Q||_F + 2 ||A||_F ||X||_F + ||G||_F ||X||_F^2).
  double residual;
  Eigen::MatrixXd K;         // R^-1 B^T X (float), u = -K x
  double hamiltonian_margin; // min |Re lambda(H)| (float)
  // Float estimate of the condition number ||L|| ||L^-1|| (spectral norm) of the closed-loop
  // Lyapunov operator L(E) = (A - G X)^T E + E (A - G X), ||L^-1|| = ||P||_2 for L(P) = -I; the
  // enclosure width is about this times the accuracy of the float solution (inf if unavailable).
  double lyapunov_condition = kInf;
};

// Throws std::invalid_argument for malformed input (sizes, non-finite entries, Q or R not
// symmetric, R not proved positive definite); NoStabilizingSolution when non-existence is proved:
// an unstable block of A that no input reaches through the exact zeros of (A, B), or an exactly
// skew-symmetric block of A invisible to Q (an imaginary Hamiltonian eigenvalue); UndecidedAnswer
// when the float method fails (eigenvalues near the imaginary axis, a stable subspace that is not a
// graph, a non-stabilizing float solution) without such a proof, or when the Hamiltonian is within
// the float tolerance of the axis and the solution cannot be verified stabilizing.
CareResult solve_care(const IntervalMatrix& A, const IntervalMatrix& B, const IntervalMatrix& Q,
                      const IntervalMatrix& R, const RiccatiOptions& options = {});
// Point data (doubles taken as exact); a template so that Eigen expressions are accepted.
CareResult solve_care_point(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, const Eigen::MatrixXd& Q,
                            const Eigen::MatrixXd& R, const RiccatiOptions& options = {});
// The floating-point solve alone (Schur or sign-function solve, Newton refinement), for speed:
// X, K and hamiltonian_margin as in solve_care; verified false, enclosure entire, the certainties
// unknown, and residual the relative residual evaluated in floating point (an estimate, not a
// bound). The same errors as solve_care, except that nothing is proved about the float solution.
CareResult solve_care_float(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, const Eigen::MatrixXd& Q,
                            const Eigen::MatrixXd& R, const RiccatiOptions& options = {});
template <typename DA, typename DB, typename DQ, typename DR>
  requires(std::is_same_v<typename DA::Scalar, double> && std::is_same_v<typename DB::Scalar, double> &&
           std::is_same_v<typename DQ::Scalar, double> && std::is_same_v<typename DR::Scalar, double>)
CareResult solve_care(const Eigen::MatrixBase<DA>& A, const Eigen::MatrixBase<DB>& B, const Eigen::MatrixBase<DQ>& Q,
                      const Eigen::MatrixBase<DR>& R, const RiccatiOptions& options = {}) {
  return solve_care_point(Eigen::MatrixXd(A), Eigen::MatrixXd(B), Eigen::MatrixXd(Q), Eigen::MatrixXd(R), options);
}

struct DnnRiccatiResult {
  // proved: a positive definite solution is enclosed (verified, stabilizing and P > 0 proved);
  // refuted: proved that none exists (A not Hurwitz, or a frequency witness that no symmetric
  // solution exists, frequency_witness.hpp); unknown: neither could be proved.
  Certainty feasible;
  std::string reason;   // one line: why feasible, why not, or what could not be proved
  double margin;        // min |Re lambda| of the Hamiltonian [[A, R], [-Q, -A^T]] (float)
  // The remaining fields are meaningful when feasible is proved.
  Eigen::MatrixXd P;    // the stabilizing solution (A + R P Hurwitz): the minimal solution
  IntervalMatrix enclosure;
  bool verified;
  double max_rel_width;
  Certainty positive_definite;
  Certainty stabilizing;  // A + R P Hurwitz for all P in the enclosure
  double residual;        // as for the CARE with G = -R
};

// What the caller knows about its data by construction (e.g. sums of congruences of positive
// definite matrices), so that the solver need not prove it on the enclosure.
struct DnnRiccatiAssumptions {
  bool q_positive_semidefinite = false;  // Q >= 0: Q is then accepted without a proof of Q > 0
  bool r_positive_semidefinite = false;  // R >= 0: needed by both infeasibility certificates
};

// P A + A^T P + P R P + Q = 0. Throws std::invalid_argument for malformed input (sizes, non-finite,
// R or Q not symmetric, R proved not positive semidefinite, Q not proved positive definite unless
// assumed semidefinite). Infeasibility is an answer, not an error, and is only stated with a proof
// (R >= 0 proved or assumed): A proved not Hurwitz (with Q > 0 proved: a positive definite P would
// make A^T P + P A = -(Q + P R P) negative definite), or a frequency witness. Otherwise, when no
// positive definite solution is proved, feasible is unknown with the reason.
DnnRiccatiResult solve_dnn_riccati(const IntervalMatrix& A, const IntervalMatrix& R, const IntervalMatrix& Q,
                                   const RiccatiOptions& options = {}, const DnnRiccatiAssumptions& assumed = {});

}  // namespace sliver
