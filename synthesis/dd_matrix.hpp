// Double-double ball matrices: the set {hi + lo + D : |D| <= rad} (entrywise), for residuals far
// below the rounding error of a plain floating-point evaluation (a CARE residual at a float solution
// is about eps |X| and must be known to about eps^2 |X| before a Newton correction is worth adding).
//
// Products split their point operands error-free into two slices per entry on a common row/column
// scale (Ozaki, Ogita, Oishi & Rump 2012), so that every product of slices is computed exactly by
// Eigen in any summation order; the exact matrices are summed by TwoSum distillation and only the
// remainder (about 2^-2k of the product, k = floor((53 - ceil(log2 n)) / 2)) is enclosed with
// directed rounding. For point data the radius of a product is about n eps 2^-2k of |a| |b|.
// Invariants: rad >= 0; hi, lo, rad finite unless the enclosure is meaningless (then some entry is
// inf/NaN and every test on the result fails). All functions are safe to call in any rounding mode.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "synthesis/ball_matrix.hpp"

namespace sliver::ball {

struct DDMatrix {
  MatrixXd hi;
  MatrixXd lo;
  MatrixXd rad;
  Eigen::Index rows() const { return hi.rows(); }
  Eigen::Index cols() const { return hi.cols(); }
};

// hi + lo exactly (rad 0).
DDMatrix dd_point(const MatrixXd& hi, const MatrixXd& lo);
DDMatrix dd_point(const MatrixXd& hi);
DDMatrix dd_from_ball(const RealBall& m);
DDMatrix transpose(const DDMatrix& m);
DDMatrix negate(const DDMatrix& m);  // exact

// Enclosures of a * b for every matrix in the operands.
DDMatrix dd_multiply(const MatrixXd& a, const DDMatrix& b);
DDMatrix dd_multiply(const DDMatrix& a, const DDMatrix& b);
// The entrywise sum of the terms (distilled: the result's hi + lo is the sum to about eps^2).
DDMatrix dd_sum(const std::vector<DDMatrix>& terms);
// The ball {mid +- rad} containing the set (mid = hi + lo rounded, its error in the radius).
RealBall to_ball(const DDMatrix& m);
// Entrywise upper bounds of |X| over the set.
MatrixXd magnitude(const DDMatrix& m);

}  // namespace sliver::ball
