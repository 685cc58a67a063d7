#include "synthesis/dd_matrix.hpp"

#include <cmath>
#include <limits>

#include "numerics/interval.hpp"
#include "numerics/rounding.hpp"

namespace sliver::ball {
namespace {

constexpr int kNoScale = std::numeric_limits<int>::min();

bool all_zero(const MatrixXd& m) { return (m.array() == 0.0).all(); }

// Exponent e with max |entries| < 2^e (frexp convention), kNoScale for an all-zero vector.
template <typename Vec>
int scale_exponent(const Vec& v) {
  const double mu = v.cwiseAbs().maxCoeff();
  if (mu == 0.0) return kNoScale;
  int e = 0;
  std::frexp(mu, &e);
  return e;
}

// The integer multiple of 2^unit_exponent nearest to x (in the current rounding direction; any
// direction keeps the slice bounds below).
inline double lead_part(double x, int unit_exponent) {
  return std::ldexp(std::nearbyint(std::ldexp(x, -unit_exponent)), unit_exponent);
}

// a = s1 + s2 + r exactly: with e the scale exponent of the entry's row (by_row) or column, s1 is a
// multiple of 2^(e - k) with |s1| <= 2^k of those units and s2 a multiple of 2^(e - 2k) with
// |s2| <= 2^k units; each difference is exact (a multiple of ulp(x) no larger than |x|).
void slice(const MatrixXd& a, const std::vector<int>& e, bool by_row, int k, MatrixXd& s1, MatrixXd& s2,
           MatrixXd& r) {
  s1.resize(a.rows(), a.cols());
  s2.resize(a.rows(), a.cols());
  r.resize(a.rows(), a.cols());
  for (Eigen::Index j = 0; j < a.cols(); ++j)
    for (Eigen::Index i = 0; i < a.rows(); ++i) {
      const int scale = e[by_row ? i : j];
      if (scale == kNoScale) {
        s1(i, j) = s2(i, j) = r(i, j) = 0.0;
        continue;
      }
      const double x = a(i, j);
      const double l1 = lead_part(x, scale - k);
      const double r1 = x - l1;
      const double l2 = lead_part(r1, scale - 2 * k);
      s1(i, j) = l1;
      s2(i, j) = l2;
      r(i, j) = r1 - l2;
    }
}

struct ExactProduct {
  std::vector<MatrixXd> exact;  // a * b = sum(exact) + rest
  RealBall rest;
};

// a * b as exact matrices plus an enclosed remainder of about 2^-2k |a| |b|.
ExactProduct sliced_product(const MatrixXd& a, const MatrixXd& b) {
  ExactProduct out;
  const Eigen::Index inner = a.cols();
  const auto fallback = [&]() {
    UpwardRounding up;
    out.exact.clear();
    out.rest = multiply(a, b);
    return out;
  };
  if (!a.allFinite() || !b.allFinite() || inner == 0) return fallback();
  int log2n = 0;
  while ((Eigen::Index(1) << log2n) < inner) ++log2n;
  const int k = (53 - log2n) / 2;
  std::vector<int> ea(a.rows()), eb(b.cols());
  int min_ea = std::numeric_limits<int>::max(), max_ea = kNoScale;
  int min_eb = std::numeric_limits<int>::max(), max_eb = kNoScale;
  for (Eigen::Index i = 0; i < a.rows(); ++i) {
    ea[i] = scale_exponent(a.row(i));
    if (ea[i] != kNoScale) min_ea = std::min(min_ea, ea[i]), max_ea = std::max(max_ea, ea[i]);
  }
  for (Eigen::Index j = 0; j < b.cols(); ++j) {
    eb[j] = scale_exponent(b.col(j));
    if (eb[j] != kNoScale) min_eb = std::min(min_eb, eb[j]), max_eb = std::max(max_eb, eb[j]);
  }
  if (max_ea == kNoScale || max_eb == kNoScale) {
    out.rest = point(MatrixXd::Zero(a.rows(), b.cols()));
    return out;
  }
  // The units of the slice products (down to 2^(ea + eb - 4k)) must be normal numbers and the sums
  // far from overflow; otherwise the plain enclosure.
  if (min_ea + min_eb - 4 * k < -1000 || max_ea + max_eb + log2n > 1000) return fallback();
  MatrixXd a1, a2, ar, b1, b2, br;
  {
    NearestRounding nearest;
    slice(a, ea, true, k, a1, a2, ar);
    slice(b, eb, false, k, b1, b2, br);
    // Every partial sum of a_s b_t is an integer multiple of the unit 2^(ea_i + eb_j - (s + t) k) of
    // modulus at most n 2^(2k) <= 2^53 units: representable, so each product is exact in any order.
    const MatrixXd* as[2] = {&a1, &a2};
    const MatrixXd* bs[2] = {&b1, &b2};
    for (const MatrixXd* x : as)
      for (const MatrixXd* y : bs) {
        MatrixXd p(a.rows(), b.cols());
        p.noalias() = (*x) * (*y);
        out.exact.push_back(std::move(p));
      }
  }
  // a b - (a1 + a2)(b1 + b2) = ar b + a br - ar br.
  UpwardRounding up;
  out.rest = point(MatrixXd::Zero(a.rows(), b.cols()));
  const bool ar_zero = all_zero(ar), br_zero = all_zero(br);
  if (!ar_zero) out.rest = add(out.rest, multiply(ar, b));
  if (!br_zero) out.rest = add(out.rest, multiply(a, br));
  if (!ar_zero && !br_zero) out.rest = subtract(out.rest, multiply(ar, br));
  return out;
}

// The set sum(terms) + [-rad, rad]: TwoSum distillation in round to nearest, then the interval sum
// of the distilled errors as lo.
DDMatrix distill(const std::vector<const MatrixXd*>& terms, MatrixXd rad) {
  const Eigen::Index rows = terms.front()->rows(), cols = terms.front()->cols();
  MatrixXd s = *terms.front();
  std::vector<MatrixXd> err;
  err.reserve(terms.size());
  {
    NearestRounding nearest;
    for (size_t t = 1; t < terms.size(); ++t) {
      MatrixXd e(rows, cols);
      const MatrixXd& b_term = *terms[t];
      for (Eigen::Index j = 0; j < cols; ++j)
        for (Eigen::Index i = 0; i < rows; ++i) {
          const double a = s(i, j), b = b_term(i, j);
          const double sum = a + b;
          const double bb = sum - a;
          e(i, j) = (a - (sum - bb)) + (b - bb);
          s(i, j) = sum;
        }
      err.push_back(std::move(e));
    }
  }
  UpwardRounding up;
  MatrixXd lo(rows, cols);
  for (Eigen::Index j = 0; j < cols; ++j)
    for (Eigen::Index i = 0; i < rows; ++i) {
      Interval total(0.0);
      for (const MatrixXd& e : err) total += Interval(e(i, j));
      lo(i, j) = sliver::midpoint(total);
      rad(i, j) += radius_upper(total);
    }
  if (!s.allFinite()) rad.setConstant(kInf);
  return DDMatrix{std::move(s), std::move(lo), std::move(rad)};
}

}  // namespace

DDMatrix dd_point(const MatrixXd& hi, const MatrixXd& lo) {
  return DDMatrix{hi, lo, MatrixXd::Zero(hi.rows(), hi.cols())};
}

DDMatrix dd_point(const MatrixXd& hi) { return dd_point(hi, MatrixXd::Zero(hi.rows(), hi.cols())); }

DDMatrix dd_from_ball(const RealBall& m) { return DDMatrix{m.mid, MatrixXd::Zero(m.rows(), m.cols()), m.rad}; }

DDMatrix transpose(const DDMatrix& m) { return DDMatrix{m.hi.transpose(), m.lo.transpose(), m.rad.transpose()}; }

DDMatrix negate(const DDMatrix& m) { return DDMatrix{-m.hi, -m.lo, m.rad}; }

MatrixXd magnitude(const DDMatrix& m) {
  UpwardRounding up;
  return MatrixXd(m.hi.cwiseAbs() + m.lo.cwiseAbs() + m.rad);
}

DDMatrix dd_multiply(const MatrixXd& a, const DDMatrix& b) { return dd_multiply(dd_point(a), b); }

DDMatrix dd_multiply(const DDMatrix& a, const DDMatrix& b) {
  const ExactProduct p = sliced_product(a.hi, b.hi);
  std::vector<MatrixXd> mids;
  MatrixXd rad;
  {
    UpwardRounding up;
    rad = p.rest.rad;
    mids.push_back(p.rest.mid);
    // The low parts are about eps of the high parts: their products need no splitting.
    const bool a_lo = !all_zero(a.lo), b_lo = !all_zero(b.lo);
    const auto cross = [&](const MatrixXd& x, const MatrixXd& y) {
      const RealBall c = multiply(x, y);
      mids.push_back(c.mid);
      rad += c.rad;
    };
    if (b_lo) cross(a.hi, b.lo);
    if (a_lo) cross(a.lo, b.hi);
    if (a_lo && b_lo) cross(a.lo, b.lo);
    // Radii: |a| rb + ra (|b| + rb), with |a| over the point part hi + lo.
    const bool a_rad = !all_zero(a.rad), b_rad = !all_zero(b.rad);
    if (b_rad) rad += nonnegative_product(MatrixXd(a.hi.cwiseAbs() + a.lo.cwiseAbs()), b.rad);
    if (a_rad) rad += nonnegative_product(a.rad, magnitude(b));
  }
  std::vector<const MatrixXd*> terms;
  for (const MatrixXd& e : p.exact) terms.push_back(&e);
  for (const MatrixXd& m : mids) terms.push_back(&m);
  return distill(terms, std::move(rad));
}

DDMatrix dd_sum(const std::vector<DDMatrix>& terms) {
  std::vector<const MatrixXd*> parts;
  MatrixXd rad = MatrixXd::Zero(terms.front().rows(), terms.front().cols());
  UpwardRounding up;
  for (const DDMatrix& t : terms) {
    parts.push_back(&t.hi);
    if (!all_zero(t.lo)) parts.push_back(&t.lo);
    rad += t.rad;
  }
  return distill(parts, std::move(rad));
}

RealBall to_ball(const DDMatrix& m) {
  UpwardRounding up;
  RealBall b{MatrixXd(m.rows(), m.cols()), MatrixXd(m.rows(), m.cols())};
  for (Eigen::Index j = 0; j < m.cols(); ++j)
    for (Eigen::Index i = 0; i < m.rows(); ++i) {
      const Interval s = Interval(m.hi(i, j)) + Interval(m.lo(i, j));
      b.mid(i, j) = sliver::midpoint(s);
      b.rad(i, j) = radius_upper(s) + m.rad(i, j);
    }
  return b;
}

}  // namespace sliver::ball
