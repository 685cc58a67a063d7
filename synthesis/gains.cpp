#include "synthesis/gains.hpp"

#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <boost/random/normal_distribution.hpp>
#include <random>
#include <stdexcept>

#include "numerics/rounding.hpp"

namespace sliver {

using Eigen::Index;
using Eigen::MatrixXcd;
using Eigen::MatrixXd;
using cdouble = std::complex<double>;

namespace {

// The poles ordered as: real ones, then each conjugate pair (re + i|im|, re - i|im|). Throws when
// the set is not closed under conjugation.
std::vector<cdouble> normalized_poles(const std::vector<cdouble>& poles) {
  std::vector<cdouble> reals, upper, lower;
  for (const cdouble& p : poles) {
    if (!std::isfinite(p.real()) || !std::isfinite(p.imag())) throw std::invalid_argument("poles must be finite");
    if (p.imag() == 0.0)
      reals.push_back(p);
    else if (p.imag() > 0.0)
      upper.push_back(p);
    else
      lower.push_back(p);
  }
  std::vector<cdouble> out = reals;
  std::vector<bool> used(lower.size(), false);
  for (const cdouble& p : upper) {
    bool found = false;
    for (size_t k = 0; k < lower.size() && !found; ++k)
      if (!used[k] && lower[k] == std::conj(p)) {
        used[k] = true;
        found = true;
      }
    if (!found) throw std::invalid_argument("complex poles must come in conjugate pairs");
    out.push_back(p);
    out.push_back(std::conj(p));
  }
  if (std::find(used.begin(), used.end(), false) != used.end())
    throw std::invalid_argument("complex poles must come in conjugate pairs");
  return out;
}

double max_pole_error(const std::vector<cdouble>& wanted, std::vector<cdouble> achieved) {
  double worst = 0.0;
  for (const cdouble& p : wanted) {
    size_t best = 0;
    double dist = kInf;
    for (size_t k = 0; k < achieved.size(); ++k)
      if (std::abs(achieved[k] - p) < dist) {
        dist = std::abs(achieved[k] - p);
        best = k;
      }
    if (achieved.empty()) return kInf;
    worst = std::max(worst, dist);
    achieved.erase(achieved.begin() + static_cast<std::ptrdiff_t>(best));
  }
  return worst;
}

std::vector<cdouble> eigenvalues(const MatrixXd& m) {
  const Eigen::EigenSolver<MatrixXd> es(m, false);
  std::vector<cdouble> ev(static_cast<size_t>(m.rows()));
  for (Index k = 0; k < m.rows(); ++k) ev[static_cast<size_t>(k)] = es.eigenvalues()(k);
  return ev;
}

MatrixXd ackermann(const MatrixXd& a, const MatrixXd& b, const std::vector<cdouble>& poles, double tol) {
  const Index n = a.rows();
  MatrixXd ctrb(n, n);
  ctrb.col(0) = b.col(0);
  for (Index k = 1; k < n; ++k) ctrb.col(k) = a * ctrb.col(k - 1);
  const Eigen::JacobiSVD<MatrixXd> svd(ctrb);
  const double smax = svd.singularValues()(0), smin = svd.singularValues()(n - 1);
  if (!(smin > tol * smax)) throw std::invalid_argument("(A, B) is not controllable (the controllability matrix is singular)");
  const Eigen::FullPivLU<MatrixXd> lu(ctrb);
  // Monic characteristic polynomial of the poles, coefficients c[0..n].
  std::vector<cdouble> c(static_cast<size_t>(n) + 1, 0.0);
  c[0] = 1.0;
  for (size_t k = 0; k < poles.size(); ++k) {
    for (size_t j = k + 1; j > 0; --j) c[j] = c[j] - poles[k] * c[j - 1];
  }
  // c[j] is the coefficient of s^(n-j). p(A) by Horner.
  MatrixXd pa = MatrixXd::Identity(n, n);
  for (size_t j = 1; j <= static_cast<size_t>(n); ++j) pa = pa * a + c[j].real() * MatrixXd::Identity(n, n);
  Eigen::VectorXd en = Eigen::VectorXd::Zero(n);
  en(n - 1) = 1.0;
  const Eigen::VectorXd y = lu.transpose().solve(en);  // e_n^T Ctrb^-1 = y^T
  return y.transpose() * pa;
}

// Lambda (real block form of the poles; repeated poles beyond m inputs chained as Jordan blocks).
MatrixXd pole_matrix(const std::vector<cdouble>& poles, Index m) {
  const Index n = static_cast<Index>(poles.size());
  MatrixXd lambda = MatrixXd::Zero(n, n);
  std::vector<std::pair<cdouble, Index>> seen;  // pole value, start of its latest block
  std::vector<Index> counts;
  for (Index k = 0; k < n;) {
    const cdouble p = poles[static_cast<size_t>(k)];
    const Index size = p.imag() == 0.0 ? 1 : 2;
    if (size == 1) {
      lambda(k, k) = p.real();
    } else {
      lambda(k, k) = lambda(k + 1, k + 1) = p.real();
      lambda(k, k + 1) = p.imag();
      lambda(k + 1, k) = -p.imag();
    }
    Index count = 0;
    Index previous = -1;
    for (size_t s = 0; s < seen.size(); ++s)
      if (seen[s].first == p) {
        count = ++counts[s];
        previous = seen[s].second;
        seen[s].second = k;
      }
    if (previous < 0) {
      seen.emplace_back(p, k);
      counts.push_back(1);
    } else if (count > m) {
      // Chain to the previous block of the same pole (identity coupling).
      for (Index d = 0; d < size; ++d) lambda(previous + d, k + d) = 1.0;
    }
    k += size;
  }
  return lambda;
}

// Solves A X - X Lambda = B G for block upper triangular Lambda (columns in order).
MatrixXd sylvester_columns(const MatrixXd& a, const MatrixXd& lambda, const MatrixXd& bg, bool& ok) {
  const Index n = a.rows();
  MatrixXd x = MatrixXd::Zero(n, n);
  ok = true;
  for (Index k = 0; k < n;) {
    const bool pair = k + 1 < n && lambda(k + 1, k) != 0.0;
    if (!pair) {
      Eigen::VectorXd rhs = bg.col(k);
      for (Index j = 0; j < k; ++j) rhs += x.col(j) * lambda(j, k);
      const MatrixXd shifted = a - lambda(k, k) * MatrixXd::Identity(n, n);
      const Eigen::PartialPivLU<MatrixXd> lu(shifted);
      if (!(lu.rcond() > 1e-14)) ok = false;
      x.col(k) = lu.solve(rhs);
      k += 1;
    } else {
      Eigen::VectorXd r1 = bg.col(k), r2 = bg.col(k + 1);
      for (Index j = 0; j < k; ++j) {
        r1 += x.col(j) * lambda(j, k);
        r2 += x.col(j) * lambda(j, k + 1);
      }
      const cdouble mu(lambda(k, k), lambda(k, k + 1));  // (A - (a + ib) I) (x1 + i x2) = r1 + i r2
      const MatrixXcd shifted = a.cast<cdouble>() - mu * MatrixXcd::Identity(n, n);
      const Eigen::PartialPivLU<MatrixXcd> lu(shifted);
      if (!(lu.rcond() > 1e-14)) ok = false;
      const Eigen::VectorXcd z = lu.solve((r1.cast<cdouble>() + cdouble(0, 1) * r2.cast<cdouble>()).eval());
      x.col(k) = z.real();
      x.col(k + 1) = z.imag();
      k += 2;
    }
  }
  return x;
}

MatrixXd sylvester_place(const MatrixXd& a, const MatrixXd& b, const std::vector<cdouble>& poles,
                         const PlaceOptions& options) {
  const Index n = a.rows(), m = b.cols();
  const MatrixXd lambda = pole_matrix(poles, m);
  std::mt19937 gen(options.seed);
  // Boost's distribution: the same draws with every standard library (std:: leaves the method open).
  boost::random::normal_distribution<double> normal;
  MatrixXd best_k;
  double best_cond = kInf;
  // When a requested pole is an eigenvalue of A the Sylvester equation is singular: shift A by a
  // random preliminary feedback K0 first (K = K0 + K1).
  MatrixXd k0 = MatrixXd::Zero(m, n);
  for (int attempt = 0; attempt < 2; ++attempt) {
    const MatrixXd a0 = a - b * k0;
    for (int trial = 0; trial < options.trials; ++trial) {
      MatrixXd g(m, n);
      for (Index j = 0; j < n; ++j)
        for (Index i = 0; i < m; ++i) g(i, j) = normal(gen);
      bool ok = true;
      const MatrixXd x = sylvester_columns(a0, lambda, b * g, ok);
      if (!ok || !x.allFinite()) continue;
      const Eigen::JacobiSVD<MatrixXd> svd(x);
      const double smin = svd.singularValues()(n - 1);
      if (!(smin > 0.0)) continue;
      const double cond = svd.singularValues()(0) / smin;
      if (cond < best_cond) {
        best_cond = cond;
        best_k = k0 + g * x.inverse();
      }
    }
    if (best_k.size() != 0) break;
    const double scale = a.norm() / std::max(b.norm(), 1e-300);
    for (Index j = 0; j < n; ++j)
      for (Index i = 0; i < m; ++i) k0(i, j) = scale * normal(gen);
  }
  if (best_k.size() == 0 || !(best_cond < 1.0 / options.controllability_tol))
    throw std::invalid_argument("(A, B) is not controllable: the poles could not be placed");
  return best_k;
}

}  // namespace

namespace {

// A gain that overflowed is no gain: refused rather than printed as nan.
PlaceResult finite_gain(PlaceResult r) {
  if (!r.K.allFinite())
    throw std::invalid_argument("the gain is not finite: the poles or the data are too large for double precision");
  return r;
}

}  // namespace

PlaceResult place_poles(const MatrixXd& A, const MatrixXd& B, const std::vector<cdouble>& poles,
                        const PlaceOptions& options) {
  NearestRounding nearest;
  for (const cdouble& p : poles)
    if (!std::isfinite(p.real()) || !std::isfinite(p.imag())) throw std::invalid_argument("the poles must be finite");
  const Index n = A.rows();
  if (n == 0 || A.cols() != n) throw std::invalid_argument("A must be a nonempty square matrix");
  if (B.rows() != n || B.cols() == 0)
    throw std::invalid_argument("B must have " + std::to_string(n) + " rows and at least one column");
  if (!A.allFinite() || !B.allFinite()) throw std::invalid_argument("A and B must be finite");
  if (static_cast<Index>(poles.size()) != n)
    throw std::invalid_argument("expected " + std::to_string(n) + " poles, got " + std::to_string(poles.size()));
  const std::vector<cdouble> ordered = normalized_poles(poles);
  PlaceResult result;
  const double scale = std::max({1.0, A.norm(), std::abs(ordered.front())});
  if (B.cols() == 1) {
    bool have = false;
    try {
      result.K = ackermann(A, B, ordered, options.controllability_tol);
      result.method = "ackermann";
      result.achieved = eigenvalues(A - B * result.K);
      result.max_pole_error = max_pole_error(ordered, result.achieved);
      have = true;
    } catch (const std::invalid_argument&) {
      // A nearly singular controllability matrix: leave the decision to the Sylvester method.
    }
    if (have && result.max_pole_error <= 1e-8 * scale) return finite_gain(result);
    // Ackermann's formula is numerically unstable for larger n: try the Sylvester method.
    try {
      PlaceResult alt;
      alt.K = sylvester_place(A, B, ordered, options);
      alt.method = "sylvester";
      alt.achieved = eigenvalues(A - B * alt.K);
      alt.max_pole_error = max_pole_error(ordered, alt.achieved);
      if (!have || alt.max_pole_error < result.max_pole_error) result = alt;
    } catch (const std::invalid_argument&) {
      if (!have) throw;
    }
    return finite_gain(result);
  }
  result.K = sylvester_place(A, B, ordered, options);
  result.method = "sylvester";
  result.achieved = eigenvalues(A - B * result.K);
  result.max_pole_error = max_pole_error(ordered, result.achieved);
  return finite_gain(result);
}

MatrixXd place_observer(const MatrixXd& A, const MatrixXd& C, const std::vector<cdouble>& poles,
                        const PlaceOptions& options) {
  if (C.cols() != A.rows()) throw std::invalid_argument("C must have as many columns as A");
  try {
    return place_poles(A.transpose(), C.transpose(), poles, options).K.transpose();
  } catch (const std::invalid_argument& e) {
    const std::string what = e.what();
    if (what.rfind("(A, B) is not controllable", 0) == 0)
      throw std::invalid_argument("(A, C) is not observable: the observer poles could not be placed");
    throw;
  }
}

CareResult lqr_gain(const IntervalMatrix& A, const IntervalMatrix& B, const IntervalMatrix& Q, const IntervalMatrix& R,
                    const RiccatiOptions& options) {
  return solve_care(A, B, Q, R, options);
}

LqeResult lqe_gain(const IntervalMatrix& A, const IntervalMatrix& C, const IntervalMatrix& W, const IntervalMatrix& V,
                   const RiccatiOptions& options) {
  LqeResult out;
  try {
    out.care = solve_care(A.transpose(), C.transpose(), W, V, options);
  } catch (const NoStabilizingSolution& e) {
    // The reasons speak of (A, B); here they concern the dual pair, i.e. detectability of (C, A).
    throw NoStabilizingSolution(std::string("dual CARE with (A^T, C^T): ") + e.what());
  }
  out.L = out.care.K.transpose();
  return out;
}

MatrixXd static_feedforward(const MatrixXd& A, const MatrixXd& B, const MatrixXd& C, const MatrixXd& K) {
  NearestRounding nearest;
  const Index n = A.rows(), m = B.cols();
  if (A.cols() != n || B.rows() != n || C.cols() != n || K.rows() != m || K.cols() != n)
    throw std::invalid_argument("feedforward: A, B, C, K have mismatched sizes");
  if (C.rows() != m) throw std::invalid_argument("feedforward: C must have as many rows as B has columns");
  const MatrixXd closed = A - B * K;
  const Eigen::FullPivLU<MatrixXd> lu(closed);
  if (!lu.isInvertible()) throw std::invalid_argument("feedforward: A - B K is singular");
  const MatrixXd dc = C * lu.solve(B);
  const Eigen::FullPivLU<MatrixXd> dc_lu(dc);
  if (!dc_lu.isInvertible())
    throw std::invalid_argument("feedforward: the DC gain C (A - B K)^-1 B is singular (a zero at s = 0)");
  const MatrixXd s = -dc_lu.inverse();
  if (!s.allFinite()) throw std::invalid_argument("feedforward: S is not finite (the DC gain is too small)");
  return s;
}

}  // namespace sliver
