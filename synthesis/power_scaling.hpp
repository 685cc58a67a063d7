// Exact rescaling by powers of two, so that the float solvers and their tolerances work on data of
// size about 1 whatever the units of the input (1e-10, 1e12, 1e200 ...), and no norm overflows.
//
// A Riccati equation  A^T X + X A - X G X + Q = 0  becomes, with X = s Xh and the equation divided
// by a,  Ah^T Xh + Xh Ah - Xh Gh Xh + Qh = 0  with Ah = A / a, Gh = s G / a, Qh = Q / (s a): same
// solutions up to the factor s, the Hamiltonian scaled by 1/a and similar to the original, the
// relative residual unchanged. a and s are powers of two, so for data away from the underflow range
// the scaled data are exact; interval data are scaled with outward rounding in every case, so an
// enclosure for the scaled data (times s) is an enclosure for the original.
#pragma once

#include "numerics/eigen_interval.hpp"

namespace sliver {

// floor(log2(max |entry|)) over the interval bounds of m; kZeroExponent when every entry is [0, 0],
// 1024 when a bound is infinite or NaN.
constexpr int kZeroExponent = -100000;
int magnitude_exponent(const IntervalMatrix& m);

// m * 2^e, each entry rounded outward (exact unless the result leaves the normal range).
IntervalMatrix scale_by_power_of_two(const IntervalMatrix& m, int e);

// m * 2^e in floating point (exact unless the result leaves the normal range).
Eigen::MatrixXd scale_by_power_of_two(const Eigen::MatrixXd& m, int e);

// The exponents of a = 2^a_exp and s = 2^s_exp above, from the magnitude exponents of A, G, Q:
// a ~ max(|A|, sqrt(|G| |Q|)) and s ~ |Q| / a (the size of X: |Q| / |A| when the linear part
// dominates, sqrt(|Q| / |G|) when the quadratic one does; a / |G| without Q), so that Ah, Gh are at
// most about 1 and Qh about 1. Clamped to [-1000, 1000].
struct RiccatiScaling {
  int a_exp = 0;
  int s_exp = 0;
};
RiccatiScaling riccati_scaling(int a_magnitude, int g_magnitude, int q_magnitude);

}  // namespace sliver
