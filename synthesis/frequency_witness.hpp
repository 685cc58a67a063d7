// A certificate that the DNN-observer Riccati equation  P A + A^T P + P R P + Q = 0  (R >= 0) has no
// real symmetric solution at all, hence no positive definite one.
//
// The inequality behind it: for any real omega and complex z, put x = (j omega I - A)^-1 R z. If P
// is a symmetric solution, then x*(P A + A^T P)x = -2 Re(x* P R z) (from A x = j omega x - R z), so
//     x* Q x = 2 Re(x* P R z) - x* P R P x <= z* R z
// by the Cauchy-Schwarz inequality of the semi-inner product of R >= 0 (a frequency-domain gain
// bound: with R = B B^T, Q = C^T C it says |C (j omega - A)^-1 B| <= 1). A pair (omega, z) with
// x* Q x > z* R z, proved in interval arithmetic for every member of the data, therefore proves that
// no symmetric P exists. The candidates are found in floating point: the top eigenvector of
// M* Q M - R, M = (j omega I - A)^-1 R, at the given frequencies; x is enclosed through a verified
// inverse of the real 2n x 2n form of j omega I - A. Safe in any rounding mode.
#pragma once

#include <optional>
#include <vector>

#include "numerics/eigen_interval.hpp"

namespace sliver {

struct FrequencyWitness {
  double omega;          // the frequency
  Interval gain;         // encloses x* Q x (over all data)
  Interval reference;    // encloses z* R z; gain.lower() > reference.upper()
};

// The caller guarantees that the R it means (every symmetric member of R that it cares about) is
// positive semidefinite; without that the inequality proves nothing.
std::optional<FrequencyWitness> riccati_frequency_witness(const IntervalMatrix& A, const IntervalMatrix& R,
                                                          const IntervalMatrix& Q,
                                                          const std::vector<double>& frequencies);

}  // namespace sliver
