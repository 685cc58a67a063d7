#include "check/riccati_interval_matrix.hpp"

#include <mpfr.h>

#include <Eigen/Eigenvalues>
#include <Eigen/LU>

#include <cmath>

namespace sliver::check {

MpfiMatrix::MpfiMatrix(std::size_t rows, std::size_t cols)
    : rows_(rows), cols_(cols), v_(rows * cols, Mpfi(kRiccatiPrecision)) {
  for (auto& x : v_) mpfi_set_ui(x.get(), 0);
}

MpfiMatrix identity_matrix(std::size_t n) {
  MpfiMatrix r(n, n);
  for (std::size_t i = 0; i < n; ++i) mpfi_set_ui(r(i, i).get(), 1);
  return r;
}

MpfiMatrix from_doubles(const Eigen::MatrixXd& m) {
  MpfiMatrix r(static_cast<std::size_t>(m.rows()), static_cast<std::size_t>(m.cols()));
  for (Eigen::Index i = 0; i < m.rows(); ++i)
    for (Eigen::Index j = 0; j < m.cols(); ++j)
      mpfi_set_d(r(static_cast<std::size_t>(i), static_cast<std::size_t>(j)).get(), m(i, j));
  return r;
}

MpfiMatrix transpose(const MpfiMatrix& a) {
  MpfiMatrix r(a.cols(), a.rows());
  for (std::size_t i = 0; i < a.rows(); ++i)
    for (std::size_t j = 0; j < a.cols(); ++j) r(j, i) = a(i, j);
  return r;
}

MpfiMatrix add(const MpfiMatrix& a, const MpfiMatrix& b) {
  MpfiMatrix r(a.rows(), a.cols());
  for (std::size_t i = 0; i < a.rows(); ++i)
    for (std::size_t j = 0; j < a.cols(); ++j) mpfi_add(r(i, j).get(), a(i, j).get(), b(i, j).get());
  return r;
}

MpfiMatrix subtract(const MpfiMatrix& a, const MpfiMatrix& b) {
  MpfiMatrix r(a.rows(), a.cols());
  for (std::size_t i = 0; i < a.rows(); ++i)
    for (std::size_t j = 0; j < a.cols(); ++j) mpfi_sub(r(i, j).get(), a(i, j).get(), b(i, j).get());
  return r;
}

MpfiMatrix multiply(const MpfiMatrix& a, const MpfiMatrix& b) {
  MpfiMatrix r(a.rows(), b.cols());
  Mpfi t(kRiccatiPrecision);
  for (std::size_t i = 0; i < a.rows(); ++i)
    for (std::size_t j = 0; j < b.cols(); ++j)
      for (std::size_t k = 0; k < a.cols(); ++k) {
        mpfi_mul(t.get(), a(i, k).get(), b(k, j).get());
        mpfi_add(r(i, j).get(), r(i, j).get(), t.get());
      }
  return r;
}

MpfiMatrix scale(const Mpfi& s, const MpfiMatrix& a) {
  MpfiMatrix r(a.rows(), a.cols());
  for (std::size_t i = 0; i < a.rows(); ++i)
    for (std::size_t j = 0; j < a.cols(); ++j) mpfi_mul(r(i, j).get(), s.get(), a(i, j).get());
  return r;
}

namespace {

double mid_double(const Mpfi& x) {
  Mpfr m(kRiccatiPrecision);
  mpfi_mid(m.get(), x.get());
  return mpfr_get_d(m.get(), MPFR_RNDN);
}

bool finite(const Mpfi& x) { return mpfi_bounded_p(x.get()) && !mpfi_nan_p(x.get()); }

}  // namespace

Eigen::MatrixXd midpoints(const MpfiMatrix& a) {
  Eigen::MatrixXd r(static_cast<Eigen::Index>(a.rows()), static_cast<Eigen::Index>(a.cols()));
  for (std::size_t i = 0; i < a.rows(); ++i)
    for (std::size_t j = 0; j < a.cols(); ++j)
      r(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j)) = mid_double(a(i, j));
  return r;
}

bool strictly_positive(const Mpfi& x) { return finite(x) && mpfi_is_strictly_pos(x.get()) > 0; }

bool nonnegative(const Mpfi& x) { return finite(x) && mpfi_is_nonneg(x.get()) > 0; }

bool inside(const Mpfi& inner, const Mpfi& outer) {
  if (mpfi_nan_p(inner.get()) || mpfi_nan_p(outer.get())) return false;
  return mpfr_cmp(&outer.get()->left, &inner.get()->left) <= 0 && mpfr_cmp(&inner.get()->right, &outer.get()->right) <= 0;
}

bool strictly_inside(const Mpfi& inner, const Mpfi& outer) {
  if (!finite(inner) || !finite(outer)) return false;
  return mpfr_cmp(&outer.get()->left, &inner.get()->left) < 0 && mpfr_cmp(&inner.get()->right, &outer.get()->right) < 0;
}

bool inverse(const MpfiMatrix& a, MpfiMatrix& out) {
  const std::size_t n = a.rows();
  MpfiMatrix w = a;
  MpfiMatrix inv = identity_matrix(n);
  Mpfi t(kRiccatiPrecision), f(kRiccatiPrecision);
  for (std::size_t k = 0; k < n; ++k) {
    if (!finite(w(k, k)) || mpfi_has_zero(w(k, k).get()) > 0) return false;
    const Mpfi pivot = w(k, k);
    for (std::size_t j = 0; j < n; ++j) {
      mpfi_div(w(k, j).get(), w(k, j).get(), pivot.get());
      mpfi_div(inv(k, j).get(), inv(k, j).get(), pivot.get());
    }
    for (std::size_t i = 0; i < n; ++i) {
      if (i == k) continue;
      f = w(i, k);
      for (std::size_t j = 0; j < n; ++j) {
        mpfi_mul(t.get(), f.get(), w(k, j).get());
        mpfi_sub(w(i, j).get(), w(i, j).get(), t.get());
        mpfi_mul(t.get(), f.get(), inv(k, j).get());
        mpfi_sub(inv(i, j).get(), inv(i, j).get(), t.get());
      }
    }
  }
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = 0; j < n; ++j)
      if (!finite(inv(i, j))) return false;
  out = inv;
  return true;
}

bool positive_definite_lower(const MpfiMatrix& a) {
  const std::size_t n = a.rows();
  if (n == 0 || a.cols() != n) return false;
  MpfiMatrix l(n, n);
  Mpfi t(kRiccatiPrecision), s(kRiccatiPrecision);
  for (std::size_t j = 0; j < n; ++j) {
    s = a(j, j);
    for (std::size_t k = 0; k < j; ++k) {
      mpfi_sqr(t.get(), l(j, k).get());
      mpfi_sub(s.get(), s.get(), t.get());
    }
    if (!strictly_positive(s)) return false;
    mpfi_sqrt(l(j, j).get(), s.get());
    for (std::size_t i = j + 1; i < n; ++i) {
      s = a(i, j);
      for (std::size_t k = 0; k < j; ++k) {
        mpfi_mul(t.get(), l(i, k).get(), l(j, k).get());
        mpfi_sub(s.get(), s.get(), t.get());
      }
      mpfi_div(l(i, j).get(), s.get(), l(j, j).get());
      if (!finite(l(i, j))) return false;
    }
  }
  return true;
}

namespace {

// v^T P v for the symmetric members P, from the upper triangle.
Mpfi quadratic_form_upper(const MpfiMatrix& a, const Eigen::VectorXd& v) {
  Mpfi q(kRiccatiPrecision), t(kRiccatiPrecision), c(kRiccatiPrecision);
  mpfi_set_ui(q.get(), 0);
  const std::size_t n = a.rows();
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = i; j < n; ++j) {
      mpfi_set_d(c.get(), v(static_cast<Eigen::Index>(i)));
      mpfi_mul_d(c.get(), c.get(), v(static_cast<Eigen::Index>(j)));
      if (i != j) mpfi_mul_ui(c.get(), c.get(), 2);
      mpfi_mul(t.get(), c.get(), a(i, j).get());
      mpfi_add(q.get(), q.get(), t.get());
    }
  return q;
}

Eigen::MatrixXd symmetric_midpoint(const MpfiMatrix& a) {
  const Eigen::MatrixXd m = midpoints(a);
  return (m + m.transpose()) / 2;
}

}  // namespace

bool not_positive_definite(const MpfiMatrix& a) {
  if (a.rows() == 0 || a.cols() != a.rows()) return false;
  const Eigen::MatrixXd m = symmetric_midpoint(a);
  if (!m.allFinite()) return false;
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(m);
  if (es.info() != Eigen::Success) return false;
  const Mpfi q = quadratic_form_upper(a, es.eigenvectors().col(0));
  return finite(q) && mpfi_is_nonpos(q.get()) > 0;
}

bool lambda_max_enclosure(const MpfiMatrix& a, Mpfi& out) {
  const std::size_t n = a.rows();
  if (n == 0 || a.cols() != n) return false;
  const Eigen::MatrixXd m = symmetric_midpoint(a);
  if (!m.allFinite()) return false;
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(m);
  if (es.info() != Eigen::Success) return false;
  const Eigen::VectorXd v = es.eigenvectors().col(static_cast<Eigen::Index>(n) - 1);
  // Lower end: the Rayleigh quotient of v, for every symmetric member.
  Mpfi lower = quadratic_form_upper(a, v), vv(kRiccatiPrecision), t(kRiccatiPrecision);
  mpfi_set_ui(vv.get(), 0);
  for (Eigen::Index i = 0; i < v.size(); ++i) {
    mpfi_set_d(t.get(), v(i));
    mpfi_sqr(t.get(), t.get());
    mpfi_add(vv.get(), vv.get(), t.get());
  }
  mpfi_div(lower.get(), lower.get(), vv.get());
  if (!finite(lower)) return false;
  // Upper end: the float eigenvalue plus a growing margin (from about 2^-100 relative, since the data
  // may be exact and the bound feeds the equation's data) until u I - L is proved positive definite.
  const double top = es.eigenvalues()(static_cast<Eigen::Index>(n) - 1);
  const double scale = m.cwiseAbs().maxCoeff();
  Mpfr u(kRiccatiPrecision), step(kRiccatiPrecision);
  mpfr_set_d(step.get(), scale > 0 ? scale : 1.0, MPFR_RNDU);
  mpfr_mul_2si(step.get(), step.get(), -100, MPFR_RNDU);
  for (int attempt = 0; attempt < 24; ++attempt) {
    mpfr_set_d(u.get(), top, MPFR_RNDU);
    mpfr_add(u.get(), u.get(), step.get(), MPFR_RNDU);
    MpfiMatrix shifted(n, n);
    for (std::size_t i = 0; i < n; ++i)
      for (std::size_t j = 0; j <= i; ++j) {
        mpfi_neg(shifted(i, j).get(), a(i, j).get());
        if (i == j) mpfi_add_fr(shifted(i, j).get(), shifted(i, j).get(), u.get());
      }
    if (positive_definite_lower(shifted)) {
      Mpfr lo(kRiccatiPrecision);
      mpfi_get_left(lo.get(), lower.get());
      if (mpfr_cmp(lo.get(), u.get()) > 0) return false;
      mpfi_interv_fr(out.get(), lo.get(), u.get());
      return true;
    }
    mpfr_mul_2si(step.get(), step.get(), 4, MPFR_RNDU);
  }
  return false;
}

std::size_t sym_size(std::size_t n) { return n * (n + 1) / 2; }

std::size_t sym_index(std::size_t i, std::size_t j, std::size_t n) { return i * n - i * (i + 1) / 2 + j; }

Eigen::MatrixXd lyapunov_operator_matrix(const Eigen::MatrixXd& m) {
  const std::size_t n = static_cast<std::size_t>(m.rows());
  const std::size_t N = sym_size(n);
  Eigen::MatrixXd op = Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(N), static_cast<Eigen::Index>(N));
  for (std::size_t k = 0; k < n; ++k)
    for (std::size_t l = k; l < n; ++l) {
      Eigen::MatrixXd e = Eigen::MatrixXd::Zero(m.rows(), m.cols());
      e(static_cast<Eigen::Index>(k), static_cast<Eigen::Index>(l)) = 1;
      e(static_cast<Eigen::Index>(l), static_cast<Eigen::Index>(k)) = 1;
      const Eigen::MatrixXd img = m.transpose() * e + e * m;
      for (std::size_t i = 0; i < n; ++i)
        for (std::size_t j = i; j < n; ++j)
          op(static_cast<Eigen::Index>(sym_index(i, j, n)), static_cast<Eigen::Index>(sym_index(k, l, n))) =
              img(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j));
    }
  return op;
}

bool hurwitz(const MpfiMatrix& m) {
  const std::size_t n = m.rows();
  if (n == 0 || m.cols() != n) return false;
  const Eigen::MatrixXd mc = midpoints(m);
  if (!mc.allFinite()) return false;
  const std::size_t N = sym_size(n);
  Eigen::VectorXd rhs = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(N));
  for (std::size_t i = 0; i < n; ++i) rhs(static_cast<Eigen::Index>(sym_index(i, i, n))) = -1;
  const Eigen::VectorXd y = lyapunov_operator_matrix(mc).fullPivLu().solve(rhs);
  if (!y.allFinite()) return false;
  Eigen::MatrixXd yd(mc.rows(), mc.cols());
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = i; j < n; ++j)
      yd(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j)) = yd(static_cast<Eigen::Index>(j), static_cast<Eigen::Index>(i)) =
          y(static_cast<Eigen::Index>(sym_index(i, j, n)));
  const MpfiMatrix ym = from_doubles(yd);
  if (!positive_definite_lower(ym)) return false;
  const MpfiMatrix mty = multiply(transpose(m), ym);
  MpfiMatrix z(n, n);
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = 0; j <= i; ++j) {
      // (M^T Y + Y M)_ij = (M^T Y)_ij + (M^T Y)_ji since Y is symmetric.
      mpfi_add(z(i, j).get(), mty(i, j).get(), mty(j, i).get());
      mpfi_neg(z(i, j).get(), z(i, j).get());
    }
  return positive_definite_lower(z);
}

}  // namespace sliver::check
