#include "synthesis/power_scaling.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "numerics/rounding.hpp"

namespace sliver {

int magnitude_exponent(const IntervalMatrix& m) {
  double top = 0.0;
  for (Eigen::Index j = 0; j < m.cols(); ++j)
    for (Eigen::Index i = 0; i < m.rows(); ++i)
      top = std::max({top, std::abs(m(i, j).lower()), std::abs(m(i, j).upper())});
  if (top == 0.0) return kZeroExponent;
  if (!std::isfinite(top)) return std::numeric_limits<double>::max_exponent;  // NaN or inf: no scaling can help
  return std::ilogb(top);
}

IntervalMatrix scale_by_power_of_two(const IntervalMatrix& m, int e) {
  UpwardRounding up;
  IntervalMatrix r = m;
  // Two factors, so that exponents beyond the range of one double still scale correctly.
  const int first = e / 2, second = e - first;
  const Interval f1(std::ldexp(1.0, first)), f2(std::ldexp(1.0, second));
  for (Eigen::Index j = 0; j < m.cols(); ++j)
    for (Eigen::Index i = 0; i < m.rows(); ++i) r(i, j) = (m(i, j) * f1) * f2;
  return r;
}

Eigen::MatrixXd scale_by_power_of_two(const Eigen::MatrixXd& m, int e) {
  NearestRounding nearest;
  const int first = e / 2, second = e - first;
  Eigen::MatrixXd r = m;
  for (Eigen::Index j = 0; j < m.cols(); ++j)
    for (Eigen::Index i = 0; i < m.rows(); ++i) r(i, j) = std::ldexp(std::ldexp(m(i, j), first), second);
  return r;
}

RiccatiScaling riccati_scaling(int a_magnitude, int g_magnitude, int q_magnitude) {
  const bool has_a = a_magnitude != kZeroExponent, has_g = g_magnitude != kZeroExponent,
             has_q = q_magnitude != kZeroExponent;
  RiccatiScaling s;
  int a = has_a ? a_magnitude : 0;
  if (has_g && has_q) a = has_a ? std::max(a_magnitude, (g_magnitude + q_magnitude) / 2) : (g_magnitude + q_magnitude) / 2;
  s.a_exp = std::clamp(a, -1000, 1000);
  // X ~ |Q| / a: |Q| / |A| where the linear part dominates, sqrt(|Q| / |G|) where the quadratic one
  // does; without Q the quadratic term is balanced against A instead.
  if (has_q)
    s.s_exp = q_magnitude - s.a_exp;
  else if (has_g)
    s.s_exp = s.a_exp - g_magnitude;
  s.s_exp = std::clamp(s.s_exp, -1000, 1000);
  return s;
}

}  // namespace sliver
