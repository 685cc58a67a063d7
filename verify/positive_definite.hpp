// Positive definiteness of a Lyapunov function, proved in interval arithmetic.
//
// A decrease proof (F < 0 on the region) makes V a Lyapunov certificate only if V is positive
// definite: V(0) = 0 and V(x) > 0 for every other x. prove_positive_definite establishes, for every
// parameter (and t) of the parameter box at once, V(0) = 0 and V > 0 on the whole state box minus the
// origin (exclude box and constraints play no part: they restrict where V decreases, not where V is
// positive). The argument, all steps rigorous:
//   1. V(0, p) encloses to exactly [0, 0] and every dV/dx_i(0, p) to [0, 0];
//   2. V is twice differentiable (no abs, sign, min, max, ...) and defined on a box B0 around 0, and
//      the interval Hessian in x over B0 x params passes an interval Cholesky factorization: V(., p)
//      is strictly convex on B0 with a critical point at 0, so V > 0 on B0 minus the origin;
//   3. unless B0 covers the state box, branch and bound proves V > 0 on the state box minus the
//      interior of B0.
// For a quadratic V = 1/2 x^T P x the Hessian is sym(P) and step 2 over the hull of the state box
// and 0 settles it: P > 0 proved. Failure is "not proved", not a proof that V is indefinite.
#pragma once

#include <cstddef>
#include <memory>
#include <string>
#include <vector>

#include "numerics/interval.hpp"
#include "verify/ito_problem.hpp"

namespace sliver::verify {

struct PositiveDefiniteOptions {
  std::size_t max_boxes = 200'000;  // budget of the branch and bound of step 3
  double min_width = 1e-3;          // sides narrower than this are not split in step 3
  int threads = 0;                  // 0: all cores
};

struct PositiveDefiniteResult {
  bool proved = false;
  std::string reason;  // why it was not proved (empty when proved)
};

// True when every symmetric matrix inside the symmetric part of `a` (n x n, row-major intervals) is
// positive definite: the interval Cholesky factorization succeeds with positive pivots. Inside
// UpwardRounding. An empty or unbounded entry gives false.
bool interval_cholesky_succeeds(const std::vector<Interval>& a, std::size_t n);

// Throws std::invalid_argument on a malformed V or P (as compile_condition does).
PositiveDefiniteResult prove_positive_definite(const ItoProblem& problem, const PositiveDefiniteOptions& options);
// The same with V's derivatives and tapes from `compiled` (compile_positive_definite) when it was made
// for the same V, variable names and constants (the ranges may differ), so that a run does not
// differentiate and compile again; otherwise (or null) compiled afresh. The same result either way.
PositiveDefiniteResult prove_positive_definite(const ItoProblem& problem, const PositiveDefiniteOptions& options,
                                               const PositiveDefiniteTapes* compiled);
// V, its gradient and Hessian in x, and -V with its gradient, compiled for prove_positive_definite.
std::shared_ptr<const PositiveDefiniteTapes> compile_positive_definite(const ItoProblem& problem);

}  // namespace sliver::verify
