// Midpoint-radius ("ball") interval matrices computed with Eigen's double products, for the O(n^3)
// verification steps of synthesis/ (Rump's technique: a product of point matrices is enclosed by
// evaluating it twice with the CPU rounding upward, once on negated data).
//
// RealBall {mid, rad} is the set {X : |X - mid| <= rad} (entrywise); ComplexBall {re, im, rad} is the
// set {Z : |Z_ij - (re_ij + i im_ij)| <= rad_ij} (discs). Invariants: rad >= 0, mid finite unless the
// enclosure is meaningless (then some rad or mid is inf/NaN and every test on it fails).
// Soundness: every function marked [upward] must run inside a live sliver::UpwardRounding scope; the
// result then encloses the exact result for every choice of point matrices inside the arguments.
// Why this is sound with Eigen: with rounding upward every addition and multiplication returns a
// value >= the exact one, so any summation order Eigen's product kernels choose yields an upper bound
// of a sum of products; lower bounds are -(upper bound of the negated product). Only plain matrices
// (never expressions such as -A, from which Eigen would factor the -1 out) are passed to products.
// Eigen must not be built multithreaded (no OpenMP): worker threads would not round upward.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "numerics/eigen_interval.hpp"
#include "numerics/interval.hpp"

namespace sliver::ball {

using Eigen::MatrixXd;

struct RealBall {
  MatrixXd mid;
  MatrixXd rad;
  Eigen::Index rows() const { return mid.rows(); }
  Eigen::Index cols() const { return mid.cols(); }
};

struct ComplexBall {
  MatrixXd re;
  MatrixXd im;
  MatrixXd rad;
  Eigen::Index rows() const { return re.rows(); }
  Eigen::Index cols() const { return re.cols(); }
};

// Conversions. to_ball encloses an interval matrix (any rounding mode); to_interval_matrix [upward].
RealBall to_ball(const IntervalMatrix& m);
RealBall point(const MatrixXd& m);
ComplexBall point(const MatrixXd& re, const MatrixXd& im);
ComplexBall to_complex(const RealBall& m);
IntervalMatrix to_interval_matrix(const RealBall& m);
// Ball of the interval matrix [lo, hi] [upward].
RealBall from_bounds(const MatrixXd& lo, const MatrixXd& hi);
// Real part of a complex ball (exact: |Re z - re| <= |z - m|).
RealBall real_part(const ComplexBall& m);

RealBall transpose(const RealBall& m);
ComplexBall transpose(const ComplexBall& m);  // plain transpose, not the conjugate
RealBall negate(const RealBall& m);           // exact
ComplexBall negate(const ComplexBall& m);     // exact
RealBall scale_by_two(const RealBall& m);     // exact (up to overflow)

// [upward] Sums and differences (the rounding error of the midpoint goes into the radius).
RealBall add(const RealBall& a, const RealBall& b);
RealBall subtract(const RealBall& a, const RealBall& b);
ComplexBall add(const ComplexBall& a, const ComplexBall& b);
ComplexBall subtract(const ComplexBall& a, const ComplexBall& b);
// a - identity, identity - a.
RealBall identity_minus(const RealBall& a);
ComplexBall identity_minus(const ComplexBall& a);

// [upward] Products.
RealBall multiply(const MatrixXd& a, const MatrixXd& b);
RealBall multiply(const RealBall& a, const MatrixXd& b);
RealBall multiply(const MatrixXd& a, const RealBall& b);
RealBall multiply(const RealBall& a, const RealBall& b);
ComplexBall multiply(const ComplexBall& a, const ComplexBall& b);

// A product split into an exactly computed part and a small enclosed rest: a * b = exact + rest.
// Ozaki, Ogita, Oishi & Rump's error-free splitting (2012): rows of a and columns of b are cut into a
// leading part of k = floor((53 - ceil(log2 n))/2) bits of their row/column scale and a remainder;
// the product of the leading parts has no rounding error in any summation order, the three other
// products are about 2^-k smaller and are enclosed with directed rounding. Falls back to
// exact = 0, rest = the enclosed product when the scales risk underflow or overflow.
// Safe in any rounding mode.
struct SplitProduct {
  MatrixXd exact;
  RealBall rest;
};
SplitProduct split_product(const MatrixXd& a, const MatrixXd& b);
// [upward] The tight enclosure of the entrywise exact sum of point matrices (error-free TwoSum
// distillation in round-to-nearest, then an interval sum of the distilled parts). Safe in any mode.
RealBall exact_sum(const std::vector<MatrixXd>& terms);

// [upward] Entrywise upper bounds of |X| over the ball (|mid| + rad; modulus for complex balls).
MatrixXd magnitude(const RealBall& m);
MatrixXd magnitude(const ComplexBall& m);
// [upward] Upper bound of the product of two nonnegative matrices.
MatrixXd nonnegative_product(const MatrixXd& a, const MatrixXd& b);
// [upward] What the radius of B adds to X B W B^T X, entrywise:
// |X| rB |W| |B|^T |X| + |X| |B| |W| rB^T |X|, with x_abs >= |X| and w_mag >= |W| (|B| includes rB,
// so the second-order term rB W rB^T is covered).
MatrixXd quadratic_input_radius(const MatrixXd& x_abs, const RealBall& b, const MatrixXd& w_mag);
// [upward] Upper bounds of the infinity norm (max row sum) of a nonnegative matrix, and of the
// Frobenius norm of a nonnegative matrix.
double infinity_norm_upper(const MatrixXd& nonnegative);
double frobenius_norm_upper(const MatrixXd& nonnegative);
// [upward] A lower bound of the Frobenius norm of every matrix in the ball (0 if 0 may lie in it).
double frobenius_norm_lower(const RealBall& m);
// [upward] Does the ball `inner` lie in the interior of the ball `outer` (entrywise, strictly)?
bool strictly_inside(const ComplexBall& inner, const ComplexBall& outer);
bool strictly_inside(const RealBall& inner, const RealBall& outer);
// Are all midpoints and radii finite?
bool is_finite(const RealBall& m);
bool is_finite(const ComplexBall& m);

}  // namespace sliver::ball
