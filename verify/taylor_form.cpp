#include "verify/taylor_form.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "numerics/polynomial_form.hpp"

namespace sliver::verify {

namespace {

constexpr double kInfinity = std::numeric_limits<double>::infinity();

// sup over e in [0, r] of a e + 1/2 h e^2, rounded upward (finite a, h, r with r >= 0). Every step
// is monotone in the operand that is itself an upper bound, so upward rounding keeps it one.
double one_sided_sup(double a, double h, double r) {
  if (h >= 0) return std::max(0.0, a * r + h * r * r * 0.5);  // convex: an end of the side
  if (a <= 0) return 0.0;                                     // decreasing from e = 0
  // Concave with its vertex at e* = a / |h| > 0. When a >= |h| r (checked with |h| r rounded up,
  // so it holds exactly), e* >= r and the parabola increases on the whole side.
  if (a >= -h * r) return a * r + h * r * r * 0.5;
  return a * a / -h * 0.5;  // the vertex value a^2 / (2 |h|), an upper bound wherever e* lies
}

double binomial(int n, int k) {
  double b = 1;
  for (int i = 1; i <= k; ++i) b = b * (n - k + i) / i;  // exact: small integers
  return b;
}

}  // namespace

double parabola_sup(double a_lo, double a_hi, double h, double minus, double plus) {
  if (!std::isfinite(a_lo) || !std::isfinite(a_hi) || !std::isfinite(h) || !std::isfinite(minus) ||
      !std::isfinite(plus))
    return kInfinity;
  // d >= 0 is worst with the largest slope, d = -e <= 0 with the smallest.
  return std::max(one_sided_sup(a_hi, h, plus), one_sided_sup(-a_lo, h, minus));
}

double bernstein_sup(const Interval* coefficients, int degree, double s) {
  if (!(s >= 0) || !std::isfinite(s) || degree < 1 || degree > TaylorForm::kMaxOrder) return kInfinity;
  if (s == 0) return 0.0;
  // q(s u) = sum_k c_k u^k on u in [0, 1] with c_k = a_k s^k; its Bernstein coefficients are
  // b_j = sum_{k <= j} C(j, k) / C(degree, k) c_k, and q lies below max_j b_j (b_0 = q(0) = 0).
  std::array<Interval, TaylorForm::kMaxOrder + 1> c;
  Interval power(1.0);
  for (int k = 1; k <= degree; ++k) {
    power *= Interval(s);
    c[k] = coefficients[k - 1] * power;
  }
  double best = 0.0;
  for (int j = 1; j <= degree; ++j) {
    Interval b(0.0);
    for (int k = 1; k <= j; ++k) b += c[k] * Interval(binomial(j, k)) / Interval(binomial(degree, k));
    if (is_empty(b)) return kInfinity;
    best = std::max(best, b.upper());
  }
  return std::isnan(best) ? kInfinity : best;
}

TaylorForm::TaylorForm(const expr::Expr& f, std::size_t num_variables, TaylorFormOptions options)
    : n_(num_variables) {
  const int n = static_cast<int>(num_variables);
  const std::vector<bool> all(num_variables, true);
  // The derivatives by order, each multi-index made once: from a parent whose variables are all
  // <= the one differentiated (x0 x1 from x0, never from x1).
  struct Pending {
    Term term;
    expr::Expr derivative;
    int last = 0;  // largest variable in the multi-index
  };
  for (int order = std::min(options.max_order, kMaxOrder); order >= 2; --order) {
    terms_.clear();
    std::vector<expr::Expr> center_outputs, box_outputs;
    std::vector<Pending> level{{Term{}, f, 0}};
    bool fits = true;
    for (int k = 1; k <= order && fits && !level.empty(); ++k) {
      std::vector<Pending> next;
      for (const Pending& p : level) {
        for (int j = p.last; j < n && fits; ++j) {
          expr::Expr d = expr::differentiate(p.derivative, j);
          if (d.is_zero()) continue;
          d = expr::collect_polynomial(d, all);
          if (d.is_zero()) continue;
          Pending q{p.term, d, j};
          Term& t = q.term;
          if (t.count > 0 && t.variable[t.count - 1] == j) {
            ++t.exponent[t.count - 1];
          } else {
            t.variable[t.count] = static_cast<std::uint16_t>(j);
            t.exponent[t.count] = 1;
            ++t.count;
          }
          t.factorial *= t.exponent[t.count - 1];
          // Of order K and not constant: F has degree > K, and D^a F is taken over the box.
          t.at_center = k < order || d.is_constant_expression();
          std::vector<expr::Expr>& outputs = t.at_center ? center_outputs : box_outputs;
          t.output = static_cast<std::uint32_t>(outputs.size());
          outputs.push_back(d);
          terms_.push_back(t);
          if (terms_.size() > options.max_terms) fits = false;
          next.push_back(std::move(q));
        }
      }
      level = std::move(next);
    }
    if (!fits) continue;
    order_ = order;
    center_tape_ = expr::Tape::compile(center_outputs, n);
    box_tape_ = expr::Tape::compile(box_outputs, n);
    center_out_.resize(center_outputs.size());
    box_out_.resize(box_outputs.size());
    break;
  }
  if (order_ == 0) throw std::invalid_argument("Taylor form: too many derivatives for order 2");
  univariate_.assign(num_variables * (order_ + 1), -1);
  for (std::size_t t = 0; t < terms_.size(); ++t) {
    if (terms_[t].count == 1)
      univariate_[terms_[t].variable[0] * (order_ + 1) + terms_[t].exponent[0]] = static_cast<int>(t);
    else
      mixed_.push_back(t);
  }
  side_.resize(num_variables);
}

double TaylorForm::upper_bound(const Box& box, const std::vector<double>& center, const Interval& center_value) {
  const std::size_t n = n_;
  if (is_empty(center_value) || box.size() != n || center.size() != n) return kInfinity;
  point_.resize(n);
  for (std::size_t i = 0; i < n; ++i) point_[i] = Interval(center[i]);
  if (!center_out_.empty()) center_tape_.evaluate(point_.data(), center_out_.data(), center_ws_);
  if (!box_out_.empty()) box_tape_.evaluate(box.data(), box_out_.data(), box_ws_);
  auto coefficient = [&](const Term& t) {
    const Interval& d = t.at_center ? center_out_[t.output] : box_out_[t.output];
    return t.factorial == 1 ? d : d / Interval(t.factorial);
  };

  double bound = center_value.upper();
  const int K = order_;
  std::array<Interval, kMaxOrder> a, reflected;
  for (std::size_t i = 0; i < n; ++i) {
    const double plus = box[i].upper() - center[i];  // rounded up: >= the true extent
    const double minus = center[i] - box[i].lower();
    if (!(plus >= 0) || !(minus >= 0)) return kInfinity;
    side_[i] = Interval(-minus, plus, true);
    int degree = 0;
    for (int k = 1; k <= K; ++k) {
      const int t = univariate_[i * (K + 1) + k];
      a[k - 1] = t < 0 ? Interval(0.0) : coefficient(terms_[t]);
      if (t >= 0) degree = k;
    }
    if (degree == 0) continue;
    for (int k = 1; k <= degree; ++k) reflected[k - 1] = k % 2 == 1 ? -a[k - 1] : a[k - 1];
    // p_i(d) on [0, plus] and, with d = -e, on e in [0, minus].
    double sup = std::max(bernstein_sup(a.data(), degree, plus), bernstein_sup(reflected.data(), degree, minus));
    // Or the exact maximum of the quadratic part plus the higher powers' interval bounds.
    if (degree >= 2 && !is_empty(a[0]) && !is_empty(a[1])) {
      double other = parabola_sup(a[0].lower(), a[0].upper(), 2 * a[1].upper(), minus, plus);
      for (int k = 3; k <= degree; ++k) other += (a[k - 1] * pow_int(side_[i], k)).upper();
      if (!std::isnan(other)) sup = std::min(sup, other);
    }
    bound += sup;
  }
  for (std::size_t m : mixed_) {
    const Term& t = terms_[m];
    Interval product = coefficient(t);
    for (int v = 0; v < t.count; ++v) product *= pow_int(side_[t.variable[v]], t.exponent[v]);
    bound += product.upper();  // an even power of a side holding 0 is >= 0
  }
  return std::isnan(bound) ? kInfinity : bound;
}

TaylorStep::TaylorStep(const expr::Expr& f, std::size_t num_variables, bool eligible)
    : f_(f), num_variables_(num_variables), eligible_(eligible) {}

void TaylorStep::refine(const Box& box, const std::vector<double>& center, const Interval& center_value,
                        Interval& value) {
  if (!eligible_ || is_empty(value) || value.upper() < 0 || is_empty(center_value) || !(center_value.upper() < 0))
    return;
  if (!form_) {
    try {
      // Expanding and compiling makes decimal constants, which needs round-to-nearest.
      NearestRounding nearest;
      form_ = std::make_unique<TaylorForm>(f_, num_variables_);
    } catch (const std::invalid_argument&) {
      eligible_ = false;
      return;
    }
  }
  const double u = form_->upper_bound(box, center, center_value);
  if (u < value.upper()) value = Interval(value.lower(), std::max(value.lower(), u), true);
}

}  // namespace sliver::verify
