// Eigen support for sliver::Interval: NumTraits and the mixed double/Interval scalar rules, so that
// Eigen::Matrix<Interval, ...> products, interval-matrix x point-vector products and transposes work.
// Plus hull / midpoint / radius of interval matrices and the pieces the interval SMC law of paper 000
// needs: the |[x~]| matrix, the pseudo-inverse of an interval column, interval quadratic forms.
// All interval results are enclosures, valid inside an UpwardRounding scope.
#pragma once

#include <Eigen/Core>
#include <type_traits>

#include "numerics/interval.hpp"

namespace Eigen {

template <>
struct NumTraits<sliver::Interval> : GenericNumTraits<sliver::Interval> {
  using Real = sliver::Interval;
  using NonInteger = sliver::Interval;
  using Nested = sliver::Interval;
  using Literal = sliver::Interval;
  enum {
    IsComplex = 0,
    IsInteger = 0,
    IsSigned = 1,
    RequireInitialization = 1,
    ReadCost = 2,
    AddCost = 4,
    MulCost = 8
  };
  static inline Real epsilon() { return Real(std::numeric_limits<double>::epsilon()); }
  static inline Real dummy_precision() { return Real(1e-12); }
  static inline int digits10() { return 15; }
  static inline Real highest() { return Real(std::numeric_limits<double>::max()); }
  static inline Real lowest() { return Real(-std::numeric_limits<double>::max()); }
};

template <typename BinaryOp>
struct ScalarBinaryOpTraits<sliver::Interval, double, BinaryOp> {
  using ReturnType = sliver::Interval;
};
template <typename BinaryOp>
struct ScalarBinaryOpTraits<double, sliver::Interval, BinaryOp> {
  using ReturnType = sliver::Interval;
};

namespace internal {
// Boost's interval has an unconstrained converting constructor, so Eigen would consider any type
// (even a matrix) promotable to an Interval scalar in "scalar * matrix" and find the products
// ambiguous. Only arithmetic types promote.
template <typename T, bool = std::is_arithmetic_v<T>>
struct interval_scalar_promotion {};
template <typename T>
struct interval_scalar_promotion<T, true> {
  using type = sliver::Interval;
};
template <typename T>
struct promote_scalar_arg_unsupported<sliver::Interval, T, sliver::Interval, true, true>
    : interval_scalar_promotion<T> {};
}  // namespace internal

}  // namespace Eigen

namespace sliver {

using IntervalVector = Eigen::Matrix<Interval, Eigen::Dynamic, 1>;
using IntervalMatrix = Eigen::Matrix<Interval, Eigen::Dynamic, Eigen::Dynamic>;

template <typename Derived>
Eigen::Matrix<double, Derived::RowsAtCompileTime, Derived::ColsAtCompileTime> midpoint(
    const Eigen::MatrixBase<Derived>& m) {
  return m.unaryExpr([](const Interval& x) { return sliver::midpoint(x); });
}

template <typename Derived>
Eigen::Matrix<double, Derived::RowsAtCompileTime, Derived::ColsAtCompileTime> radius_upper(
    const Eigen::MatrixBase<Derived>& m) {
  return m.unaryExpr([](const Interval& x) { return sliver::radius_upper(x); });
}

// Entrywise hull of two interval matrices of equal size.
template <typename A, typename B>
Eigen::Matrix<Interval, A::RowsAtCompileTime, A::ColsAtCompileTime> hull(const Eigen::MatrixBase<A>& a,
                                                                          const Eigen::MatrixBase<B>& b) {
  return a.binaryExpr(b, [](const Interval& x, const Interval& y) { return sliver::hull(x, y); });
}

// Point matrix as a (degenerate) interval matrix.
template <typename Derived>
Eigen::Matrix<Interval, Derived::RowsAtCompileTime, Derived::ColsAtCompileTime> to_interval(
    const Eigen::MatrixBase<Derived>& m) {
  return m.template cast<Interval>();
}

// The n x n matrix |[x~]| of paper 000: entry (i, j) = [x~_i] * definite_sign([x~_j]).
IntervalMatrix signed_abs_matrix(const IntervalVector& x);

// Pseudo-inverse M+ = (M^T M)^-1 M^T of an interval n x 1 column: a 1 x n row enclosing the
// pseudo-inverses of all point columns in M. Entries are unbounded if 0 may lie in M^T M.
Eigen::Matrix<Interval, 1, Eigen::Dynamic> pseudo_inverse_column(const IntervalVector& m);

// x^T P x for interval x and point or interval P (each entry summed once, outward rounded).
Interval quadratic_form(const IntervalVector& x, const IntervalMatrix& p);

}  // namespace sliver
