// Krawczyk existence test for the symmetric matrix equation
//     F(P) = At^T P + P At + P S P + Q = 0      (At, S, Q interval n x n; S = 0: a Lyapunov equation)
// on the upper-triangle vectorisation of P (N = n (n + 1) / 2 unknowns), written for the checker
// (check/riccati_replay) and sharing nothing with synthesis/. With x~ the midpoint of the claimed
// enclosure X, J the float Jacobian at x~ and the midpoint data, R ~ J^-1 (float), and J(X) an interval
// enclosure of the Jacobian E -> At^T E + E At + E S P + P S E over X and the data,
//     K = x~ - R F(x~) + (I - R J(X)) (X - x~)
// inside the interior of X proves that, for every point data (At, S, Q) in the intervals with S and Q
// symmetric, X holds exactly one symmetric solution. Evaluated in MPFI (128 bits).
#pragma once

#include <string>

#include "check/riccati_interval_matrix.hpp"

namespace sliver::check {

// x: the claimed enclosure, read from its upper triangle (the caller checks that it is symmetric).
// s empty (0 x 0): S = 0. On failure `why` names the first entry of K not strictly inside X.
bool krawczyk_symmetric_equation(const MpfiMatrix& at, const MpfiMatrix& s, const MpfiMatrix& q, const MpfiMatrix& x,
                                 std::string& why);

}  // namespace sliver::check
