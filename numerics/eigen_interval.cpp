#include "numerics/eigen_interval.hpp"

namespace sliver {

IntervalMatrix signed_abs_matrix(const IntervalVector& x) {
  const Eigen::Index n = x.size();
  IntervalMatrix result(n, n);
  for (Eigen::Index j = 0; j < n; ++j) {
    const double s = static_cast<double>(definite_sign(x(j)));
    for (Eigen::Index i = 0; i < n; ++i) result(i, j) = x(i) * s;
  }
  return result;
}

Eigen::Matrix<Interval, 1, Eigen::Dynamic> pseudo_inverse_column(const IntervalVector& m) {
  // M^T M = sum m_i^2; sqr keeps it nonnegative (tighter than m_i * m_i).
  Interval norm2(0.0);
  for (Eigen::Index i = 0; i < m.size(); ++i) norm2 += sqr(m(i));
  Eigen::Matrix<Interval, 1, Eigen::Dynamic> result(m.size());
  for (Eigen::Index i = 0; i < m.size(); ++i) result(i) = m(i) / norm2;
  return result;
}

Interval quadratic_form(const IntervalVector& x, const IntervalMatrix& p) {
  Interval sum(0.0);
  for (Eigen::Index i = 0; i < x.size(); ++i) {
    // Diagonal terms as p_ii * x_i^2 (sqr is tighter than x_i * x_i when 0 is in x_i).
    sum += p(i, i) * sqr(x(i));
    for (Eigen::Index j = 0; j < x.size(); ++j)
      if (j != i) sum += p(i, j) * x(i) * x(j);
  }
  return sum;
}

}  // namespace sliver
