// Small dense MPFI interval matrices for the matrix-equation checker (check/riccati_replay): products,
// an interval Gauss-Jordan inverse, an interval Cholesky test of positive definiteness, a bound on the
// largest eigenvalue and a Lyapunov-inequality test of the Hurwitz property. Written for the checker
// only: it shares nothing with synthesis/ (its float steps use Eigen's LU and eigen solvers directly).
//
// Every interval result encloses the exact result for every point matrix in the interval inputs;
// the predicates return true only when they are proved for every such point matrix (the symmetric
// ones where the name says so: those read the lower triangle only). Precision: 128 bits by default.
#pragma once

#include <Eigen/Core>

#include <cstddef>
#include <vector>

#include "check/mpfi_evaluator.hpp"

namespace sliver::check {

constexpr unsigned long kRiccatiPrecision = 128;

class MpfiMatrix {
 public:
  MpfiMatrix() = default;
  MpfiMatrix(std::size_t rows, std::size_t cols);  // zeros
  std::size_t rows() const { return rows_; }
  std::size_t cols() const { return cols_; }
  Mpfi& operator()(std::size_t i, std::size_t j) { return v_[i * cols_ + j]; }
  const Mpfi& operator()(std::size_t i, std::size_t j) const { return v_[i * cols_ + j]; }

 private:
  std::size_t rows_ = 0, cols_ = 0;
  std::vector<Mpfi> v_;
};

MpfiMatrix identity_matrix(std::size_t n);
MpfiMatrix from_doubles(const Eigen::MatrixXd& m);  // exact
MpfiMatrix transpose(const MpfiMatrix& a);
MpfiMatrix add(const MpfiMatrix& a, const MpfiMatrix& b);
MpfiMatrix subtract(const MpfiMatrix& a, const MpfiMatrix& b);
MpfiMatrix multiply(const MpfiMatrix& a, const MpfiMatrix& b);
MpfiMatrix scale(const Mpfi& s, const MpfiMatrix& a);
// Midpoints rounded to the nearest double (inside each interval when its ends are doubles).
Eigen::MatrixXd midpoints(const MpfiMatrix& a);

// Interval Gauss-Jordan without pivoting; false when a pivot interval may hold 0 (then `out` is unset).
bool inverse(const MpfiMatrix& a, MpfiMatrix& out);
// Cholesky on the lower triangle: every pivot proved positive, so every symmetric member is positive
// definite.
bool positive_definite_lower(const MpfiMatrix& a);
// Some vector v with v^T P v <= 0 for every symmetric member P (read from the upper triangle): none of
// them is positive definite.
bool not_positive_definite(const MpfiMatrix& a);
// An upper bound u with u I - L positive definite for every symmetric member L, and a lower bound l
// (a Rayleigh quotient), so lambda_max(L) lies in [l, u]; false when the test fails.
bool lambda_max_enclosure(const MpfiMatrix& a, Mpfi& out);
// Every point matrix M in `m` is Hurwitz: a float Y solving Mc^T Y + Y Mc = -I at the midpoint Mc,
// then Y > 0 and -(M^T Y + Y M) > 0 proved by interval Cholesky over the whole interval matrix.
bool hurwitz(const MpfiMatrix& m);

// Upper-triangle (i <= j) vectorisation of symmetric n x n matrices: N = n (n + 1) / 2 unknowns.
std::size_t sym_size(std::size_t n);
std::size_t sym_index(std::size_t i, std::size_t j, std::size_t n);  // i <= j

// The matrix of the linear map E -> M^T E + E M on symmetric E in the vectorisation (float), used to
// solve Lyapunov equations for preconditioners.
Eigen::MatrixXd lyapunov_operator_matrix(const Eigen::MatrixXd& m);

// Interval comparisons on the ends.
bool strictly_positive(const Mpfi& x);
bool nonnegative(const Mpfi& x);
bool strictly_inside(const Mpfi& inner, const Mpfi& outer);  // inner in the interior of outer
bool inside(const Mpfi& inner, const Mpfi& outer);

}  // namespace sliver::check
