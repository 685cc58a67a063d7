// Eigen support for sliver::Affine: NumTraits and the mixed double/Affine scalar rules, so that
// Eigen::Matrix<Affine, ...> products (with Affine or double matrices), scalar * matrix and transposes
// work; plus entrywise enclosures of affine matrices. Shared noise symbols keep correlations between
// entries. All results are sound inside an UpwardRounding scope (and one AffineNoiseScope).
#pragma once

#include <Eigen/Core>
#include <limits>
#include <type_traits>

#include "numerics/affine.hpp"

namespace Eigen {

template <>
struct NumTraits<sliver::Affine> : GenericNumTraits<sliver::Affine> {
  using Real = sliver::Affine;
  using NonInteger = sliver::Affine;
  using Nested = sliver::Affine;
  using Literal = sliver::Affine;
  enum {
    IsComplex = 0,
    IsInteger = 0,
    IsSigned = 1,
    RequireInitialization = 1,
    ReadCost = 8,
    AddCost = 32,
    MulCost = 64
  };
  static inline Real epsilon() { return Real(std::numeric_limits<double>::epsilon()); }
  static inline Real dummy_precision() { return Real(1e-12); }
  static inline int digits10() { return 15; }
  static inline Real highest() { return Real(std::numeric_limits<double>::max()); }
  static inline Real lowest() { return Real(-std::numeric_limits<double>::max()); }
};

template <typename BinaryOp>
struct ScalarBinaryOpTraits<sliver::Affine, double, BinaryOp> {
  using ReturnType = sliver::Affine;
};
template <typename BinaryOp>
struct ScalarBinaryOpTraits<double, sliver::Affine, BinaryOp> {
  using ReturnType = sliver::Affine;
};

namespace internal {
// Affine's only converting constructor is explicit, so no matrix type is promotable to it; the guard
// (as for Interval, numerics/eigen_interval.hpp) still pins "scalar * matrix" to arithmetic scalars
// should an implicit constructor ever be added.
template <typename T, bool = std::is_arithmetic_v<T>>
struct affine_scalar_promotion {};
template <typename T>
struct affine_scalar_promotion<T, true> {
  using type = sliver::Affine;
};
template <typename T>
struct promote_scalar_arg_unsupported<sliver::Affine, T, sliver::Affine, true, true>
    : affine_scalar_promotion<T> {};
}  // namespace internal

}  // namespace Eigen

namespace sliver {

using AffineVector = Eigen::Matrix<Affine, Eigen::Dynamic, 1>;
using AffineMatrix = Eigen::Matrix<Affine, Eigen::Dynamic, Eigen::Dynamic>;

// Entrywise to_interval of an affine matrix (each entry outward rounded).
template <typename Derived>
Eigen::Matrix<Interval, Derived::RowsAtCompileTime, Derived::ColsAtCompileTime> to_interval_matrix(
    const Eigen::MatrixBase<Derived>& m) {
  return m.unaryExpr([](const Affine& x) { return x.to_interval(); });
}

// Input vector: entry i is Affine::from_interval(x(i), first_symbol + i).
template <typename Derived>
Eigen::Matrix<Affine, Derived::RowsAtCompileTime, Derived::ColsAtCompileTime> affine_inputs(
    const Eigen::MatrixBase<Derived>& x, NoiseIndex first_symbol = 0) {
  Eigen::Matrix<Affine, Derived::RowsAtCompileTime, Derived::ColsAtCompileTime> result(x.rows(), x.cols());
  for (Eigen::Index i = 0; i < x.size(); ++i)
    result(i) = Affine::from_interval(x(i), first_symbol + static_cast<NoiseIndex>(i));
  return result;
}

}  // namespace sliver
