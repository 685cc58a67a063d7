#include "synthesis/ball_matrix.hpp"

#include <cassert>
#include <cmath>
#include <limits>

namespace sliver::ball {
namespace {

bool all_zero(const MatrixXd& m) { return (m.array() == 0.0).all(); }

// Upper bound of the exact product a*b (rounding upward; plain matrices only, see the header).
MatrixXd upper_product(const MatrixXd& a, const MatrixXd& b) {
  MatrixXd c(a.rows(), b.cols());
  c.noalias() = a * b;
  return c;
}

// Bounds lo <= a*b <= hi of a point product.
void product_bounds(const MatrixXd& a, const MatrixXd& b, MatrixXd& lo, MatrixXd& hi) {
  hi = upper_product(a, b);
  const MatrixXd neg_a = -a;
  lo = upper_product(neg_a, b);
  lo = -lo;
}

}  // namespace

RealBall to_ball(const IntervalMatrix& m) {
  RealBall b{MatrixXd(m.rows(), m.cols()), MatrixXd(m.rows(), m.cols())};
  for (Eigen::Index j = 0; j < m.cols(); ++j)
    for (Eigen::Index i = 0; i < m.rows(); ++i) {
      b.mid(i, j) = sliver::midpoint(m(i, j));
      b.rad(i, j) = sliver::radius_upper(m(i, j));
    }
  return b;
}

RealBall point(const MatrixXd& m) { return RealBall{m, MatrixXd::Zero(m.rows(), m.cols())}; }

ComplexBall point(const MatrixXd& re, const MatrixXd& im) {
  return ComplexBall{re, im, MatrixXd::Zero(re.rows(), re.cols())};
}

ComplexBall to_complex(const RealBall& m) {
  return ComplexBall{m.mid, MatrixXd::Zero(m.rows(), m.cols()), m.rad};
}

IntervalMatrix to_interval_matrix(const RealBall& m) {
  assert(rounding_is_upward());
  IntervalMatrix r(m.rows(), m.cols());
  for (Eigen::Index j = 0; j < m.cols(); ++j)
    for (Eigen::Index i = 0; i < m.rows(); ++i) {
      const double hi = m.mid(i, j) + m.rad(i, j);
      const double lo = -(m.rad(i, j) - m.mid(i, j));
      if (std::isnan(lo) || std::isnan(hi))
        r(i, j) = entire_interval();
      else
        r(i, j) = Interval(lo, hi);
    }
  return r;
}

RealBall from_bounds(const MatrixXd& lo, const MatrixXd& hi) {
  assert(rounding_is_upward());
  MatrixXd half = (hi - lo) * 0.5;
  MatrixXd mid = lo + half;  // >= lo + (hi - lo)/2, so mid - lo >= hi - mid
  MatrixXd rad = mid - lo;
  return RealBall{std::move(mid), std::move(rad)};
}

RealBall real_part(const ComplexBall& m) { return RealBall{m.re, m.rad}; }

RealBall transpose(const RealBall& m) { return RealBall{m.mid.transpose(), m.rad.transpose()}; }
ComplexBall transpose(const ComplexBall& m) {
  return ComplexBall{m.re.transpose(), m.im.transpose(), m.rad.transpose()};
}
RealBall negate(const RealBall& m) { return RealBall{-m.mid, m.rad}; }
ComplexBall negate(const ComplexBall& m) { return ComplexBall{-m.re, -m.im, m.rad}; }
RealBall scale_by_two(const RealBall& m) { return RealBall{m.mid * 2.0, m.rad * 2.0}; }

RealBall add(const RealBall& a, const RealBall& b) {
  assert(rounding_is_upward());
  const MatrixXd hi = a.mid + b.mid;
  const MatrixXd neg_lo = (-a.mid) - b.mid;
  RealBall r = from_bounds(-neg_lo, hi);
  r.rad = r.rad + a.rad + b.rad;
  return r;
}

RealBall subtract(const RealBall& a, const RealBall& b) { return add(a, negate(b)); }

ComplexBall add(const ComplexBall& a, const ComplexBall& b) {
  const RealBall re = add(RealBall{a.re, a.rad}, RealBall{b.re, b.rad});
  const RealBall im = add(RealBall{a.im, MatrixXd::Zero(a.rows(), a.cols())},
                          RealBall{b.im, MatrixXd::Zero(b.rows(), b.cols())});
  // re.rad already holds a.rad + b.rad plus the rounding of the real parts.
  return ComplexBall{re.mid, im.mid, re.rad + im.rad};
}

ComplexBall subtract(const ComplexBall& a, const ComplexBall& b) { return add(a, negate(b)); }

RealBall identity_minus(const RealBall& a) {
  return add(point(MatrixXd::Identity(a.rows(), a.cols())), negate(a));
}

ComplexBall identity_minus(const ComplexBall& a) {
  const MatrixXd eye = MatrixXd::Identity(a.rows(), a.cols());
  return add(point(eye, MatrixXd::Zero(a.rows(), a.cols())), negate(a));
}

RealBall multiply(const MatrixXd& a, const MatrixXd& b) {
  assert(rounding_is_upward());
  MatrixXd lo, hi;
  product_bounds(a, b, lo, hi);
  return from_bounds(lo, hi);
}

RealBall multiply(const RealBall& a, const MatrixXd& b) {
  RealBall r = multiply(a.mid, b);
  if (!all_zero(a.rad)) r.rad += nonnegative_product(a.rad, b.cwiseAbs());
  return r;
}

RealBall multiply(const MatrixXd& a, const RealBall& b) {
  RealBall r = multiply(a, b.mid);
  if (!all_zero(b.rad)) r.rad += nonnegative_product(a.cwiseAbs(), b.rad);
  return r;
}

RealBall multiply(const RealBall& a, const RealBall& b) {
  RealBall r = multiply(a.mid, b.mid);
  // |(am + da)(bm + db) - am bm| <= |am| rb + ra (|bm| + rb).
  if (!all_zero(b.rad)) r.rad += nonnegative_product(a.mid.cwiseAbs(), b.rad);
  if (!all_zero(a.rad)) {
    const MatrixXd b_mag = b.mid.cwiseAbs() + b.rad;
    r.rad += nonnegative_product(a.rad, b_mag);
  }
  return r;
}

ComplexBall multiply(const ComplexBall& a, const ComplexBall& b) {
  assert(rounding_is_upward());
  const Eigen::Index k = a.cols();
  // Re = [are, aim] [bre; -bim], Im = [are, aim] [bim; bre]: two real products of inner size 2k.
  MatrixXd a_cat(a.rows(), 2 * k);
  a_cat << a.re, a.im;
  const bool b_real = all_zero(b.im);
  const bool a_real = all_zero(a.im);
  RealBall re, im;
  if (a_real && b_real) {
    re = multiply(a.re, b.re);
    im = point(MatrixXd::Zero(a.rows(), b.cols()));
  } else if (b_real) {
    re = multiply(a.re, b.re);
    im = multiply(a.im, b.re);
  } else if (a_real) {
    re = multiply(a.re, b.re);
    im = multiply(a.re, b.im);
  } else {
    MatrixXd b_re_cat(2 * k, b.cols()), b_im_cat(2 * k, b.cols());
    b_re_cat << b.re, -b.im;
    b_im_cat << b.im, b.re;
    re = multiply(a_cat, b_re_cat);
    im = multiply(a_cat, b_im_cat);
  }
  ComplexBall r{re.mid, im.mid, re.rad + im.rad};
  const bool a_point = all_zero(a.rad), b_point = all_zero(b.rad);
  if (!b_point) {
    const MatrixXd a_mod = (a.re.array().square() + a.im.array().square()).sqrt().matrix();
    r.rad += nonnegative_product(a_mod, b.rad);
  }
  if (!a_point) r.rad += nonnegative_product(a.rad, magnitude(b));
  return r;
}

MatrixXd magnitude(const RealBall& m) { return m.mid.cwiseAbs() + m.rad; }

MatrixXd magnitude(const ComplexBall& m) {
  assert(rounding_is_upward());
  return (m.re.array().square() + m.im.array().square()).sqrt().matrix() + m.rad;
}

MatrixXd nonnegative_product(const MatrixXd& a, const MatrixXd& b) {
  assert(rounding_is_upward());
  return upper_product(a, b);
}

MatrixXd quadratic_input_radius(const MatrixXd& x_abs, const RealBall& b, const MatrixXd& w_mag) {
  assert(rounding_is_upward());
  const MatrixXd b_mag = magnitude(b);
  const MatrixXd left = nonnegative_product(x_abs, b.rad);
  const MatrixXd one = nonnegative_product(nonnegative_product(left, w_mag), nonnegative_product(b_mag.transpose(), x_abs));
  const MatrixXd xb = nonnegative_product(x_abs, b_mag);
  const MatrixXd two = nonnegative_product(nonnegative_product(xb, w_mag), left.transpose());
  return one + two;
}

double infinity_norm_upper(const MatrixXd& nonnegative) {
  assert(rounding_is_upward());
  double best = 0.0;
  for (Eigen::Index i = 0; i < nonnegative.rows(); ++i) {
    double s = 0.0;
    for (Eigen::Index j = 0; j < nonnegative.cols(); ++j) s += nonnegative(i, j);
    if (std::isnan(s)) return s;
    if (s > best) best = s;
  }
  return best;
}

double frobenius_norm_upper(const MatrixXd& nonnegative) {
  assert(rounding_is_upward());
  double s = 0.0;
  for (Eigen::Index j = 0; j < nonnegative.cols(); ++j)
    for (Eigen::Index i = 0; i < nonnegative.rows(); ++i) s += nonnegative(i, j) * nonnegative(i, j);
  return std::sqrt(s);
}

double frobenius_norm_lower(const RealBall& m) {
  assert(rounding_is_upward());
  Interval s(0.0);
  for (Eigen::Index j = 0; j < m.cols(); ++j)
    for (Eigen::Index i = 0; i < m.rows(); ++i) {
      // Lower bound of |x| over the entry: max(|mid| - rad, 0).
      const double low = -(m.rad(i, j) - std::abs(m.mid(i, j)));
      if (low > 0) s += sqr(Interval(low));
    }
  return sqrt(s).lower();
}

bool strictly_inside(const ComplexBall& inner, const ComplexBall& outer) {
  assert(rounding_is_upward());
  for (Eigen::Index j = 0; j < inner.cols(); ++j)
    for (Eigen::Index i = 0; i < inner.rows(); ++i) {
      // |m_in - m_out| + r_in < r_out, with the distance rounded up.
      const double dre = std::max(inner.re(i, j) - outer.re(i, j), outer.re(i, j) - inner.re(i, j));
      const double dim = std::max(inner.im(i, j) - outer.im(i, j), outer.im(i, j) - inner.im(i, j));
      const double dist = std::sqrt(dre * dre + dim * dim);
      if (!(dist + inner.rad(i, j) < outer.rad(i, j))) return false;
    }
  return true;
}

bool strictly_inside(const RealBall& inner, const RealBall& outer) {
  assert(rounding_is_upward());
  for (Eigen::Index j = 0; j < inner.cols(); ++j)
    for (Eigen::Index i = 0; i < inner.rows(); ++i) {
      const double d = std::max(inner.mid(i, j) - outer.mid(i, j), outer.mid(i, j) - inner.mid(i, j));
      if (!(d + inner.rad(i, j) < outer.rad(i, j))) return false;
    }
  return true;
}

namespace {

// Splits x into a leading part that is an integer multiple of 2^unit_exponent and the exact rest.
inline void split_entry(double x, int unit_exponent, double& lead, double& rest) {
  lead = std::ldexp(std::nearbyint(std::ldexp(x, -unit_exponent)), unit_exponent);
  rest = x - lead;  // exact: both are multiples of ulp(x) or lead == x
}

// Exponent e with max |entries| < 2^e (frexp convention), or INT_MIN for an all-zero vector.
template <typename Vec>
int scale_exponent(const Vec& v) {
  const double mu = v.cwiseAbs().maxCoeff();
  if (mu == 0.0) return std::numeric_limits<int>::min();
  int e = 0;
  std::frexp(mu, &e);
  return e;
}

}  // namespace

SplitProduct split_product(const MatrixXd& a, const MatrixXd& b) {
  const Eigen::Index inner = a.cols();
  SplitProduct out;
  const auto fallback = [&]() {
    UpwardRounding up;
    out.exact = MatrixXd::Zero(a.rows(), b.cols());
    out.rest = multiply(a, b);
    return out;
  };
  if (!a.allFinite() || !b.allFinite() || inner == 0) return fallback();
  NearestRounding nearest;
  int log2n = 0;
  while ((Eigen::Index(1) << log2n) < inner) ++log2n;
  const int k = (53 - log2n) / 2;
  std::vector<int> ea(a.rows()), eb(b.cols());
  int min_e = std::numeric_limits<int>::max(), max_ea = std::numeric_limits<int>::min(),
      max_eb = std::numeric_limits<int>::min();
  int min_ea = std::numeric_limits<int>::max(), min_eb = std::numeric_limits<int>::max();
  for (Eigen::Index i = 0; i < a.rows(); ++i) {
    ea[i] = scale_exponent(a.row(i));
    if (ea[i] != std::numeric_limits<int>::min()) {
      min_ea = std::min(min_ea, ea[i]);
      max_ea = std::max(max_ea, ea[i]);
    }
  }
  for (Eigen::Index j = 0; j < b.cols(); ++j) {
    eb[j] = scale_exponent(b.col(j));
    if (eb[j] != std::numeric_limits<int>::min()) {
      min_eb = std::min(min_eb, eb[j]);
      max_eb = std::max(max_eb, eb[j]);
    }
  }
  if (max_ea == std::numeric_limits<int>::min() || max_eb == std::numeric_limits<int>::min()) {
    // a or b is zero: the product is exactly zero.
    out.exact = MatrixXd::Zero(a.rows(), b.cols());
    out.rest = point(MatrixXd::Zero(a.rows(), b.cols()));
    return out;
  }
  min_e = min_ea + min_eb;
  // Units 2^(e - k) must multiply to normal numbers; sums must stay far from overflow.
  if (min_e - 2 * k < -1000 || max_ea + max_eb + log2n > 1000) return fallback();
  MatrixXd a1(a.rows(), a.cols()), a2(a.rows(), a.cols()), b1(b.rows(), b.cols()), b2(b.rows(), b.cols());
  for (Eigen::Index i = 0; i < a.rows(); ++i)
    for (Eigen::Index j = 0; j < a.cols(); ++j) {
      if (ea[i] == std::numeric_limits<int>::min()) {
        a1(i, j) = 0.0;
        a2(i, j) = 0.0;
      } else {
        split_entry(a(i, j), ea[i] - k, a1(i, j), a2(i, j));
      }
    }
  for (Eigen::Index j = 0; j < b.cols(); ++j)
    for (Eigen::Index i = 0; i < b.rows(); ++i) {
      if (eb[j] == std::numeric_limits<int>::min()) {
        b1(i, j) = 0.0;
        b2(i, j) = 0.0;
      } else {
        split_entry(b(i, j), eb[j] - k, b1(i, j), b2(i, j));
      }
    }
  // Every partial sum of a1 b1 is an integer multiple of 2^(ea_i - k + eb_j - k) of modulus at most
  // n 2^(2k) units <= 2^53 units: representable, so the product is exact in any rounding mode.
  out.exact.resize(a.rows(), b.cols());
  out.exact.noalias() = a1 * b1;
  UpwardRounding up;
  out.rest = add(add(multiply(a1, b2), multiply(a2, b1)), multiply(a2, b2));
  return out;
}

RealBall exact_sum(const std::vector<MatrixXd>& terms) {
  const Eigen::Index rows = terms.front().rows(), cols = terms.front().cols();
  const size_t k = terms.size();
  // Distillation: sum_t terms[t] = s + sum_t err[t] exactly (TwoSum in round to nearest).
  MatrixXd s = terms.front();
  std::vector<MatrixXd> err(k > 1 ? k - 1 : 0, MatrixXd(rows, cols));
  {
    NearestRounding nearest;
    for (size_t t = 1; t < k; ++t)
      for (Eigen::Index j = 0; j < cols; ++j)
        for (Eigen::Index i = 0; i < rows; ++i) {
          const double a = s(i, j), b = terms[t](i, j);
          const double sum = a + b;
          const double bb = sum - a;
          err[t - 1](i, j) = (a - (sum - bb)) + (b - bb);
          s(i, j) = sum;
        }
  }
  UpwardRounding up;
  MatrixXd lo(rows, cols), hi(rows, cols);
  for (Eigen::Index j = 0; j < cols; ++j)
    for (Eigen::Index i = 0; i < rows; ++i) {
      Interval total(s(i, j));
      for (const MatrixXd& e : err) total += Interval(e(i, j));
      lo(i, j) = total.lower();
      hi(i, j) = total.upper();
    }
  RealBall r = from_bounds(lo, hi);
  if (!s.allFinite()) r.rad.setConstant(kInf);
  return r;
}

bool is_finite(const RealBall& m) { return m.mid.allFinite() && m.rad.allFinite(); }
bool is_finite(const ComplexBall& m) { return m.re.allFinite() && m.im.allFinite() && m.rad.allFinite(); }

}  // namespace sliver::ball
