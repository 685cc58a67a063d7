// Proofs from exact zero patterns: negative answers (no stabilizing solution, no unique Lyapunov
// solution, not Hurwitz) that a floating-point test can only suggest, established here for every
// point matrix in the interval data.
//
// Why structure: uncontrollable modes, eigenvalues exactly on the imaginary axis and eigenvalue sums
// exactly 0 are non-generic; an arbitrarily small perturbation removes them, so no enclosure of
// nondegenerate data can prove them. An entry whose interval is exactly [0, 0] is 0 in every member,
// so the block-triangular form obtained by permuting states along the strongly connected components
// of the zero pattern is shared by all members, and each diagonal block keeps its eigenvalues.
// Each function returns a one-line reason when the property is proved and nullopt otherwise (nullopt
// proves nothing). Safe in any rounding mode.
#pragma once

#include <optional>
#include <string>

#include "numerics/eigen_interval.hpp"

namespace sliver {

// Some eigenvalue of every A in the box has Re >= 0: a diagonal block (strongly connected component)
// with a trace that is >= 0, or that the Lyapunov inertia test proves to have an eigenvalue in Re > 0.
std::optional<std::string> prove_not_hurwitz(const IntervalMatrix& A);

// No K makes A - B K Hurwitz: the states that no input reaches through the zero pattern of (A, B)
// evolve on their own (dx_S/dt = A_SS x_S for every u) and A_SS is proved not Hurwitz.
std::optional<std::string> prove_not_stabilizable(const IntervalMatrix& A, const IntervalMatrix& B);

// The Hamiltonian [[A, -G], [-Q, -A^T]] has an eigenvalue on the imaginary axis for every G: the
// states U that the zero pattern of A never lets reach the support of Q form a block A_UU with
// A x = [0; A_UU v] and Q x = 0 for x = [0; v], so every eigenvalue of A_UU is one of H; a diagonal
// block of A_UU that is an exactly skew-symmetric point matrix (e.g. [[0]] or [[0, w], [-w, 0]]), or a
// 2x2 point block with trace exactly 0 and determinant proved > 0, has only imaginary eigenvalues.
std::optional<std::string> prove_imaginary_hamiltonian_mode(const IntervalMatrix& A, const IntervalMatrix& Q);

// The Lyapunov operator P -> A^T P + P A is singular: two diagonal blocks A_ii and A_jj (i = j
// allowed) that are point matrices with A_jj = -A_ii^T exactly, so their eigenvalues pair up to
// lambda + mu = 0 (e.g. diag(1, -1), a zero row, a skew-symmetric block), or a 2x2 point block with
// trace exactly 0 (its two eigenvalues sum to 0, e.g. [[0, 1], [1, 0]]).
std::optional<std::string> prove_lyapunov_singular(const IntervalMatrix& A);

}  // namespace sliver
