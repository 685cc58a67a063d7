#include "synthesis/verified_matrix.hpp"

#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "numerics/rounding.hpp"

namespace sliver {

using ball::RealBall;
using Eigen::MatrixXd;

namespace {

// Gershgorin bounds of the extreme eigenvalues of the symmetric members of the ball g.
struct GershgorinBounds {
  double min_lower, min_upper, max_lower, max_upper;
};

GershgorinBounds gershgorin(const RealBall& g) {
  GershgorinBounds b{kInf, kInf, -kInf, -kInf};
  const Eigen::Index n = g.rows();
  for (Eigen::Index i = 0; i < n; ++i) {
    const double center_lo = -(g.rad(i, i) - g.mid(i, i));
    const double center_hi = g.mid(i, i) + g.rad(i, i);
    double r = 0.0;
    for (Eigen::Index j = 0; j < n; ++j)
      if (j != i) r += std::abs(g.mid(i, j)) + g.rad(i, j);
    const double disc_lo = -(r - center_lo);
    const double disc_hi = center_hi + r;
    if (std::isnan(disc_lo) || std::isnan(disc_hi)) return GershgorinBounds{-kInf, kInf, -kInf, kInf};
    b.min_lower = std::min(b.min_lower, disc_lo);
    b.min_upper = std::min(b.min_upper, center_hi);
    b.max_lower = std::max(b.max_lower, center_lo);
    b.max_upper = std::max(b.max_upper, disc_hi);
  }
  return b;
}

// Float eigenvectors of the symmetrized midpoint (round to nearest); empty on failure.
MatrixXd symmetric_eigenvectors(const MatrixXd& mid) {
  NearestRounding nearest;
  const MatrixXd sym = (mid + mid.transpose()) * 0.5;
  if (!sym.allFinite()) return MatrixXd();
  Eigen::SelfAdjointEigenSolver<MatrixXd> es(sym);
  if (es.info() != Eigen::Success) return MatrixXd();
  return es.eigenvectors();
}

}  // namespace

std::optional<RealBall> verified_inverse(const RealBall& a) {
  if (a.rows() != a.cols()) return std::nullopt;
  MatrixXd w;
  {
    NearestRounding nearest;
    if (!a.mid.allFinite()) return std::nullopt;
    w = Eigen::PartialPivLU<MatrixXd>(a.mid).inverse();
  }
  if (!w.allFinite()) return std::nullopt;
  UpwardRounding up;
  const RealBall c = ball::identity_minus(ball::multiply(w, a));
  const MatrixXd c_mag = ball::magnitude(c);
  const double alpha = ball::infinity_norm_upper(c_mag);
  if (!(alpha < 1.0)) return std::nullopt;
  // A^-1 - W = (I - W A) A^-1 = C A^-1 and ||A^-1|| <= ||W|| / (1 - alpha), so every entry of
  // A^-1 - W is at most beta = ||W|| alpha / (1 - alpha) in modulus, and |A^-1 - W| <= |C| (|W| + beta).
  const MatrixXd w_abs = w.cwiseAbs();
  const Interval beta =
      Interval(ball::infinity_norm_upper(w_abs)) * Interval(alpha) / (Interval(1.0) - Interval(alpha));
  const MatrixXd w_bound = (w_abs.array() + beta.upper()).matrix();
  MatrixXd rad = ball::nonnegative_product(c_mag, w_bound);
  if (!rad.allFinite()) return std::nullopt;
  return RealBall{w, std::move(rad)};
}

std::optional<IntervalMatrix> verified_inverse(const IntervalMatrix& a) {
  const auto inv = verified_inverse(ball::to_ball(a));
  if (!inv) return std::nullopt;
  UpwardRounding up;
  return ball::to_interval_matrix(*inv);
}

SymmetricSpectrumBounds symmetric_spectrum_bounds(const IntervalMatrix& s) {
  const SymmetricSpectrumBounds unknown{entire_interval(), entire_interval()};
  if (s.rows() != s.cols() || s.rows() == 0) return unknown;
  const RealBall sb = ball::to_ball(s);
  const MatrixXd v = symmetric_eigenvectors(sb.mid);
  if (v.size() == 0) return unknown;
  UpwardRounding up;
  const MatrixXd vt = v.transpose();
  const RealBall g = ball::multiply(vt, ball::multiply(sb, v));
  const GershgorinBounds gb = gershgorin(g);
  // Ostrowski: lambda_k(V^T S V) = theta_k lambda_k(S), theta_k in [lambda_min(V^T V), lambda_max(V^T V)].
  const RealBall f = ball::identity_minus(ball::multiply(vt, v));
  const double alpha = ball::infinity_norm_upper(ball::magnitude(f));
  if (!(alpha < 1.0)) return unknown;
  const Interval theta = hull(Interval(1.0) - Interval(alpha), Interval(1.0) + Interval(alpha));
  SymmetricSpectrumBounds r;
  r.lambda_min = Interval(gb.min_lower, gb.min_upper) / theta;
  r.lambda_max = Interval(gb.max_lower, gb.max_upper) / theta;
  return r;
}

Certainty positive_definite(const RealBall& s) {
  if (s.rows() != s.cols()) return Certainty::unknown;
  if (s.rows() == 0) return Certainty::proved;
  const MatrixXd v = symmetric_eigenvectors(s.mid);
  if (v.size() == 0) return Certainty::unknown;
  UpwardRounding up;
  const MatrixXd vt = v.transpose();
  const RealBall g = ball::multiply(vt, ball::multiply(s, v));
  const GershgorinBounds gb = gershgorin(g);
  // V^T S V > 0 forces V to be nonsingular, so S > 0 by Sylvester's law of inertia.
  if (gb.min_lower > 0.0) return Certainty::proved;
  // min_upper is an upper bound of x^T S x for a column x of V.
  if (gb.min_upper <= 0.0) return Certainty::refuted;
  return Certainty::unknown;
}

Certainty positive_definite(const IntervalMatrix& s) { return positive_definite(ball::to_ball(s)); }

Certainty positive_semidefinite(const IntervalMatrix& s) {
  if (s.rows() != s.cols()) return Certainty::unknown;
  if (s.rows() == 0) return Certainty::proved;
  const Interval l = symmetric_spectrum_bounds(s).lambda_min;
  if (l.lower() >= 0.0) return Certainty::proved;
  if (l.upper() < 0.0) return Certainty::refuted;
  return Certainty::unknown;
}

double max_relative_width(const IntervalMatrix& m) {
  UpwardRounding up;
  double scale = 0.0;
  for (Eigen::Index j = 0; j < m.cols(); ++j)
    for (Eigen::Index i = 0; i < m.rows(); ++i) {
      if (is_empty(m(i, j)) || !is_bounded(m(i, j))) return kInf;
      scale = std::max(scale, std::abs(sliver::midpoint(m(i, j))));
    }
  double worst = 0.0;
  for (Eigen::Index j = 0; j < m.cols(); ++j)
    for (Eigen::Index i = 0; i < m.rows(); ++i) {
      const Interval& x = m(i, j);
      const double w = x.upper() - x.lower();
      double rel;
      if (x.lower() > 0.0 || x.upper() < 0.0)
        rel = w / sliver::mig(x);
      else
        rel = w == 0.0 ? 0.0 : (scale > 0.0 ? w / scale : kInf);
      worst = std::max(worst, rel);
    }
  return worst;
}

MatrixXd symmetrized(const MatrixXd& m) {
  MatrixXd s(m.rows(), m.cols());
  for (Eigen::Index j = 0; j < m.cols(); ++j)
    for (Eigen::Index i = 0; i < m.rows(); ++i) s(i, j) = (m(i, j) + m(j, i)) * 0.5;
  return s;
}

MatrixXd symmetric_midpoint(const IntervalMatrix& m) {
  NearestRounding nearest;
  const MatrixXd mid = sliver::midpoint(m);
  return (mid + mid.transpose()) * 0.5;
}

void require_square(const IntervalMatrix& m, const char* name) {
  if (m.rows() != m.cols() || m.rows() == 0)
    throw std::invalid_argument(std::string(name) + " must be a nonempty square matrix (it is " +
                                std::to_string(m.rows()) + "x" + std::to_string(m.cols()) + ")");
}

void require_finite(const IntervalMatrix& m, const char* name) {
  for (Eigen::Index j = 0; j < m.cols(); ++j)
    for (Eigen::Index i = 0; i < m.rows(); ++i)
      if (is_empty(m(i, j)) || !is_bounded(m(i, j)))
        throw std::invalid_argument(std::string(name) + " has a non-finite entry at (" + std::to_string(i) +
                                    "," + std::to_string(j) + ")");
}

void require_symmetric(const IntervalMatrix& m, const char* name) {
  require_square(m, name);
  for (Eigen::Index j = 0; j < m.cols(); ++j)
    for (Eigen::Index i = j + 1; i < m.rows(); ++i)
      if (is_empty(intersect(m(i, j), m(j, i))))
        throw std::invalid_argument(std::string(name) + " is not symmetric: entries (" + std::to_string(i) + "," +
                                    std::to_string(j) + ") and (" + std::to_string(j) + "," + std::to_string(i) +
                                    ") differ");
}

}  // namespace sliver
