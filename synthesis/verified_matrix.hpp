// Verified dense linear algebra used by synthesis/: inverses, spectral bounds and positive
// definiteness of (interval) matrices, and the relative width of an enclosure.
//
// All functions are safe to call in any rounding mode: they switch to round-to-nearest for the
// floating-point heuristics (Eigen decompositions) and to upward rounding for the enclosures.
// Claims about a symmetric property (positive definite, eigenvalue bounds) concern the *symmetric*
// matrices inside an interval matrix; its non-symmetric members are ignored.
#pragma once

#include <Eigen/Core>
#include <optional>

#include "numerics/eigen_interval.hpp"
#include "synthesis/ball_matrix.hpp"
#include "synthesis/certainty.hpp"

namespace sliver {

// An enclosure of the inverses of all matrices in `a` (square), or nullopt if the preconditioned
// residual I - W a (W the float inverse of the midpoint) could not be proven to have norm < 1.
// [upward] inside: the caller must hold an UpwardRounding scope.
std::optional<ball::RealBall> verified_inverse(const ball::RealBall& a);
std::optional<IntervalMatrix> verified_inverse(const IntervalMatrix& a);

// Enclosures of the smallest and largest eigenvalue of every symmetric matrix inside `s` (square).
// Method: V from the float eigendecomposition of the midpoint, Gershgorin discs of the interval
// matrix V^T s V, and Ostrowski's theorem with a bound on ||V^T V - I||. Unbounded intervals when
// the bound cannot be established.
struct SymmetricSpectrumBounds {
  Interval lambda_min;
  Interval lambda_max;
};
SymmetricSpectrumBounds symmetric_spectrum_bounds(const IntervalMatrix& s);

// Is every symmetric matrix inside `s` positive definite? proved: yes for all of them (Gershgorin
// on V^T s V > 0, Sylvester's law of inertia); refuted: none is (a vector x with x^T S x <= 0 for
// all S in s); unknown otherwise.
Certainty positive_definite(const IntervalMatrix& s);
Certainty positive_definite(const ball::RealBall& s);  // [upward] inside

// Is every symmetric matrix inside `s` positive semidefinite? proved: the enclosure of the smallest
// eigenvalue (symmetric_spectrum_bounds) is >= 0; refuted: it is < 0; unknown otherwise (a singular
// positive semidefinite matrix is usually unknown: rounding leaves its smallest eigenvalue ~ -1e-16).
Certainty positive_semidefinite(const IntervalMatrix& s);

// max over entries of width / |midpoint|; for an entry containing 0, width / max_kl |midpoint_kl|
// (its width measured against the size of the matrix). inf if an entry is unbounded or empty.
double max_relative_width(const IntervalMatrix& m);

// (M + M^T) / 2 as a new matrix (exactly symmetric; never write m = (m + m.transpose()) * 0.5,
// which Eigen evaluates in place with aliasing).
Eigen::MatrixXd symmetrized(const Eigen::MatrixXd& m);

// The midpoint of a symmetric interval matrix, symmetrized exactly ((M + M^T)/2 in floating point
// is symmetric entry by entry).
Eigen::MatrixXd symmetric_midpoint(const IntervalMatrix& m);

// Throws std::invalid_argument "<name> is not symmetric: entries (i,j) and (j,i) differ" when some
// pair of mirrored interval entries does not intersect, "<name> has a non-finite entry" for
// NaN/inf/empty entries, and "<name> must be square" when it is not.
void require_symmetric(const IntervalMatrix& m, const char* name);
void require_finite(const IntervalMatrix& m, const char* name);
void require_square(const IntervalMatrix& m, const char* name);

}  // namespace sliver
