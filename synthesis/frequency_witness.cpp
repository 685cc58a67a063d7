#include "synthesis/frequency_witness.hpp"

#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <cmath>
#include <complex>

#include "numerics/rounding.hpp"
#include "synthesis/verified_matrix.hpp"

namespace sliver {

namespace {

using Eigen::Index;
using Eigen::MatrixXcd;
using Eigen::MatrixXd;
using Eigen::VectorXd;
using cdouble = std::complex<double>;

// The float candidate z at omega (top eigenvector of M* Q M - R), if its eigenvalue is positive.
std::optional<Eigen::VectorXcd> candidate(const MatrixXd& a, const MatrixXd& r, const MatrixXd& q, double omega) {
  NearestRounding nearest;
  const Index n = a.rows();
  const MatrixXcd s = cdouble(0.0, omega) * MatrixXcd::Identity(n, n) - a.cast<cdouble>();
  const MatrixXcd m = Eigen::PartialPivLU<MatrixXcd>(s).solve(r.cast<cdouble>());
  if (!m.allFinite()) return std::nullopt;
  const MatrixXcd raw = m.adjoint() * q.cast<cdouble>() * m - r.cast<cdouble>();
  const MatrixXcd hermitian = (raw + raw.adjoint()) * 0.5;
  const Eigen::SelfAdjointEigenSolver<MatrixXcd> es(hermitian);
  if (es.info() != Eigen::Success || !(es.eigenvalues()(n - 1) > 0.0)) return std::nullopt;
  return Eigen::VectorXcd(es.eigenvectors().col(n - 1));
}

// sum_ij M(i, j) (u_i u_j + v_i v_j) for interval vectors u, v. [upward]
Interval quadratic_form(const IntervalMatrix& m, const IntervalVector& u, const IntervalVector& v) {
  Interval sum(0.0);
  for (Index i = 0; i < m.rows(); ++i)
    for (Index j = 0; j < m.cols(); ++j)
      sum += m(i, j) * (i == j ? sqr(u(i)) + sqr(v(i)) : u(i) * u(j) + v(i) * v(j));
  return sum;
}

}  // namespace

std::optional<FrequencyWitness> riccati_frequency_witness(const IntervalMatrix& A, const IntervalMatrix& R,
                                                          const IntervalMatrix& Q,
                                                          const std::vector<double>& frequencies) {
  const Index n = A.rows();
  if (n == 0 || A.cols() != n || R.rows() != n || R.cols() != n || Q.rows() != n || Q.cols() != n)
    return std::nullopt;
  const MatrixXd am = sliver::midpoint(A);
  const MatrixXd rm = symmetric_midpoint(R), qm = symmetric_midpoint(Q);
  if (!am.allFinite() || !rm.allFinite() || !qm.allFinite()) return std::nullopt;
  for (const double omega : frequencies) {
    if (!std::isfinite(omega)) continue;
    const auto z = candidate(am, rm, qm, omega);
    if (!z) continue;
    // The real form of (j omega I - A) x = R z: [[-A, -omega I], [omega I, -A]] [xr; xi] = [R zr; R zi].
    IntervalMatrix m2 = IntervalMatrix::Constant(2 * n, 2 * n, Interval(0.0));
    for (Index j = 0; j < n; ++j)
      for (Index i = 0; i < n; ++i) {
        m2(i, j) = -A(i, j);
        m2(n + i, n + j) = -A(i, j);
      }
    for (Index i = 0; i < n; ++i) {
      m2(i, n + i) = Interval(-omega);
      m2(n + i, i) = Interval(omega);
    }
    const auto inverse = verified_inverse(m2);
    if (!inverse) continue;
    UpwardRounding up;
    IntervalVector zr(n), zi(n), rhs(2 * n);
    for (Index i = 0; i < n; ++i) {
      zr(i) = Interval((*z)(i).real());
      zi(i) = Interval((*z)(i).imag());
    }
    for (Index i = 0; i < n; ++i) {
      Interval re(0.0), im(0.0);
      for (Index j = 0; j < n; ++j) {
        re += R(i, j) * zr(j);
        im += R(i, j) * zi(j);
      }
      rhs(i) = re;
      rhs(n + i) = im;
    }
    IntervalVector xr(n), xi(n);
    for (Index i = 0; i < 2 * n; ++i) {
      Interval s(0.0);
      for (Index j = 0; j < 2 * n; ++j) s += (*inverse)(i, j) * rhs(j);
      (i < n ? xr(i) : xi(i - n)) = s;
    }
    const Interval gain = quadratic_form(Q, xr, xi);
    const Interval reference = quadratic_form(R, zr, zi);
    if (gain.lower() > reference.upper()) return FrequencyWitness{omega, gain, reference};
  }
  return std::nullopt;
}

}  // namespace sliver
