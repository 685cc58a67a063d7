// A common quadratic Lyapunov function V = x^T P x for a polytope of systems dx/dt = A_v x (the
// vertices A_v), optionally with a state-feedback gain k (closed loop A_v - B_v k) or an observer
// gain H_p (error dynamics A_v - H_p C_v), computed by an SDP solver (DSDP) and then PROVED in
// outward-rounded interval arithmetic.
//
// Claim when `proved`: for the double matrices P and gain that are returned, P is positive definite
// and, for every vertex v and every point matrix in the interval vertex enclosures,
//   M_v = F_v^T P + P F_v + Q  has  lambda_max(M_v) <= -margin < 0,   F_v = A_v, A_v - B_v k or A_v - H_p C_v.
// Since M is affine in (A, B, C) for fixed P and gain, the same holds on the convex hull of the
// vertices: for a family A(p), B(p), C(p) affine in parameters p over a box it holds for every p.
// affine_vertices() builds those vertex matrices from expressions whose affinity require_affine()
// proved. `margin` is a rigorous lower bound of min_v lambda_min(-M_v) (Gershgorin on an approximate
// eigenbasis, synthesis/verified_matrix.hpp). No unit assumptions; Q must be symmetric (it is
// meant to be positive semidefinite, which only the state-feedback variant requires).
// Not proved is never a claim that no common P exists (the solver may miss one).
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "numerics/eigen_interval.hpp"
#include "numerics/expression.hpp"

namespace sliver {

struct RobustLyapunovOptions {
  // The SDP asks for the vertex inequalities with Q replaced by (1 + q_inflation) Q +
  // q_inflation * rho I (rho = the largest |Q_ij|, 1 when Q = 0), so that the double P keeps a margin
  // the interval proof can see. Default 0.1.
  double q_inflation = 0.1;
  // Weight of the gain-size bound mu in the SDP objective for the gain variants (the objective is
  // lambda_max(P) + gain_weight * mu with Y^T P^-1 Y <= mu I for the observer, and the analogue
  // -lambda_min(X) + gain_weight * mu with W X^-1 W^T <= mu I, X = P^-1, for state feedback).
  // Larger: smaller gains and larger P. Default 1e-3.
  double gain_weight = 1e-3;
  // DSDP iteration limit and relative duality-gap tolerance. Defaults 300 and 1e-7.
  int max_iterations = 300;
  double gap_tolerance = 1e-7;
};

enum class RobustLyapunovVariant { lyapunov, state_feedback, observer };

struct RobustLyapunovProblem {
  std::vector<IntervalMatrix> a;  // A_v, n x n, one per vertex (at least one)
  std::vector<IntervalMatrix> b;  // empty, or B_v (n x m) per vertex: state feedback, u = -k x
  std::vector<IntervalMatrix> c;  // empty, or C_v (p x n) per vertex: observer gain H_p
  IntervalMatrix q;               // n x n symmetric; empty (0 x 0) means the identity
};

struct RobustLyapunovResult {
  RobustLyapunovVariant variant = RobustLyapunovVariant::lyapunov;
  bool proved = false;
  // "proved"; "no_common_p" (the solver found no feasible point); "proof_failed" (a candidate
  // came back but the interval check did not confirm it).
  std::string status;
  std::string reason;        // one line, empty when proved
  Eigen::MatrixXd p;         // exactly symmetric; empty when the solver returned nothing usable
  Eigen::MatrixXd gain;      // k (m x n) or H_p (n x p); empty for the plain variant
  double margin = 0.0;       // rigorous lower bound of min_v lambda_min(-M_v) (may be <= 0: not proved)
  double p_min_eigenvalue = 0.0;  // rigorous lower bound of lambda_min(P)
  int worst_vertex = -1;     // the vertex attaining `margin`
  std::string solver_status;  // DSDP's termination reason and solution type
  int solver_iterations = 0;
};

// Validates shapes (std::invalid_argument "A[v] must be square", "B[v] must have n rows", ...),
// solves the SDP and proves the result. Safe in any rounding mode.
RobustLyapunovResult robust_lyapunov(const RobustLyapunovProblem& problem, const RobustLyapunovOptions& options = {});

// Point matrices as degenerate interval matrices (for callers with exact double data).
std::vector<IntervalMatrix> point_vertices(const std::vector<Eigen::MatrixXd>& matrices);

// A matrix whose entries are expressions in parameters 0 .. np-1.
using ExprMatrix = std::vector<std::vector<expr::Expr>>;

// Throws std::invalid_argument "<what>: not affine in the parameters" unless e is proved affine:
// smooth, without discontinuities, and every first derivative is free of parameters (so every
// second derivative vanishes identically and e(p) = e(0) + grad . p wherever e is defined).
void require_affine(const expr::Expr& e, int num_params, const std::string& what);

// Enclosures of m at the 2^np vertices of the box (vertex v takes the lower bound of parameter i
// when bit i of v is 0, the upper bound otherwise). Entries must already be affine
// (require_affine); a non-finite enclosure throws "<name>[i][j]: not finite at a vertex".
// Safe in any rounding mode.
std::vector<IntervalMatrix> affine_vertices(const ExprMatrix& m, const std::vector<Interval>& box,
                                            const std::string& name);

}  // namespace sliver
