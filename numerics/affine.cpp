#include "numerics/affine.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <stdexcept>
#include <utility>
#include <vector>

namespace sliver {
namespace {

thread_local NoiseIndex tl_next_noise_index = 0;
thread_local std::size_t tl_max_terms = kDefaultMaxAffineTerms;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// Bookkeeping of one operation's rounding errors. The CPU rounds upward, so a op b is an upper
// value and -((-a) op b) a lower value of the exact result; their difference (rounded up) bounds
// the error of taking the upper value. Errors are summed rounded up.
class Ledger {
 public:
  double add(double a, double b) { return note(a + b, -((-a) - b)); }
  double sub(double a, double b) { return note(a - b, -((-a) + b)); }
  double mul(double a, double b) { return note(a * b, -((-a) * b)); }
  double div(double a, double b) { return note(a / b, -((-a) / b)); }
  // Adds a nonnegative error bound (already rounded up).
  void add_error(double e) {
    if (!(e >= 0.0) || !std::isfinite(e)) ok_ = false;
    else error_ += e;
  }
  double error() const { return error_; }
  bool ok() const { return ok_ && std::isfinite(error_); }

 private:
  double note(double hi, double lo) {
    if (!std::isfinite(hi) || !std::isfinite(lo)) {
      ok_ = false;
      return hi;
    }
    error_ += hi - lo;
    return hi;
  }
  double error_ = 0.0;
  bool ok_ = true;
};

const Interval& pi_enclosure() {
  static const Interval pi = pi_interval();
  return pi;
}

// Up to a handful of stationary-point enclosures.
using Candidates = std::vector<Interval>;

}  // namespace

NoiseIndex next_noise_index() { return tl_next_noise_index; }
NoiseIndex take_noise_index() { return tl_next_noise_index++; }

AffineNoiseScope::AffineNoiseScope(NoiseIndex first_fresh) : saved_(tl_next_noise_index) {
  tl_next_noise_index = first_fresh;
}
AffineNoiseScope::~AffineNoiseScope() { tl_next_noise_index = saved_; }

std::size_t max_affine_terms() { return tl_max_terms; }
void set_max_affine_terms(std::size_t n) { tl_max_terms = std::max<std::size_t>(n, 2); }

AffineTermLimit::AffineTermLimit(std::size_t n) : saved_(tl_max_terms) { set_max_affine_terms(n); }
AffineTermLimit::~AffineTermLimit() { tl_max_terms = saved_; }

namespace detail {

struct AffineOps {
  using Terms = Affine::Terms;

  static Affine make_empty() {
    Affine z;
    z.state_ = Affine::State::empty;
    z.center_ = kNaN;
    return z;
  }

  static Affine make_unbounded(double lo, double hi) {
    Affine z;
    z.state_ = Affine::State::unbounded;
    z.range_lower_ = lo;
    z.range_upper_ = hi;
    z.center_ = midpoint(Interval(lo, hi, true));
    return z;
  }

  static Affine make_symbol(const Interval& x, NoiseIndex symbol, bool fresh) {
    if (is_empty(x)) return make_empty();
    const double lo = x.lower(), hi = x.upper();
    if (lo == hi) return Affine(lo);
    if (!is_bounded(x)) return make_unbounded(lo, hi);
    // [m - r, m + r] contains x: r is rounded up (the CPU rounds upward) around this very m.
    const double m = midpoint(x);
    const double r = std::max(m - lo, hi - m);
    if (!std::isfinite(r)) return make_unbounded(lo, hi);
    Affine z;
    z.center_ = m;
    z.terms_.push_back({fresh ? take_noise_index() : symbol, r});
    return z;
  }

  // The interval result as a fresh symbol (the fallback of every operation).
  static Affine fallback(const Interval& r) { return make_symbol(r, 0, true); }

  static void insert_term(Terms& t, AffineTerm term) {
    if (t.empty() || t.back().index < term.index) {
      t.push_back(term);
      return;
    }
    auto it = std::lower_bound(t.begin(), t.end(), term.index,
                               [](const AffineTerm& a, NoiseIndex k) { return a.index < k; });
    if (it != t.end() && it->index == term.index)
      throw std::logic_error("sliver::Affine: fresh noise symbol already in use (forms from different "
                             "AffineNoiseScopes or threads were mixed)");
    t.insert_at(static_cast<std::size_t>(it - t.begin()), term);
  }

  static double radius(const Terms& t) {
    double r = 0.0;  // rounded up: an upper bound
    for (const AffineTerm& term : t) r += std::abs(term.coefficient);
    return r;
  }

  // Merges the smallest-magnitude terms so that at most max_terms remain (one of them fresh).
  static void condense(Terms& t, std::size_t max_terms) {
    if (t.size() <= max_terms) return;
    const std::size_t merge = t.size() - max_terms + 1;
    thread_local std::vector<std::pair<double, std::size_t>> order;
    order.clear();
    order.reserve(t.size());
    for (std::size_t i = 0; i < t.size(); ++i) order.emplace_back(std::abs(t[i].coefficient), i);
    std::nth_element(order.begin(), order.begin() + static_cast<std::ptrdiff_t>(merge - 1), order.end());
    thread_local std::vector<char> merged;
    merged.assign(t.size(), 0);
    double sum = 0.0;  // rounded up
    for (std::size_t k = 0; k < merge; ++k) {
      sum += order[k].first;
      merged[order[k].second] = 1;
    }
    std::size_t out = 0;
    for (std::size_t i = 0; i < t.size(); ++i)
      if (!merged[i]) t[out++] = t[i];
    t.truncate(out);
    if (sum > 0.0) insert_term(t, {take_noise_index(), sum});
  }

  // Adds the operation's total error as one fresh term and applies the term cap.
  // false: something overflowed; the caller returns its interval fallback.
  static bool finish(Affine& z, const Ledger& ledger) {
    if (!ledger.ok() || !std::isfinite(z.center_)) return false;
    if (ledger.error() > 0.0) insert_term(z.terms_, {take_noise_index(), ledger.error()});
    condense(z.terms_, tl_max_terms);
    return true;
  }

  // z_i = a * x_i + b * y_i over the union of both symbol sets (zeros dropped).
  static void combine(const Terms& x, double a, const Terms& y, double b, Terms& out, Ledger& ledger) {
    out.reserve(x.size() + y.size() + 1);
    std::size_t i = 0, j = 0;
    auto push = [&out](NoiseIndex k, double c) {
      if (c != 0.0) out.push_back({k, c});
    };
    while (i < x.size() || j < y.size()) {
      if (j == y.size() || (i < x.size() && x[i].index < y[j].index)) {
        push(x[i].index, ledger.mul(a, x[i].coefficient));
        ++i;
      } else if (i == x.size() || y[j].index < x[i].index) {
        push(y[j].index, ledger.mul(b, y[j].coefficient));
        ++j;
      } else {
        push(x[i].index, ledger.add(ledger.mul(a, x[i].coefficient), ledger.mul(b, y[j].coefficient)));
        ++i;
        ++j;
      }
    }
  }

  // ---- linear operations ----

  template <typename IntervalOp>
  static Affine interval_binary(const Affine& x, const Affine& y, IntervalOp op) {
    if (x.is_empty() || y.is_empty()) return make_empty();
    return fallback(op(x.to_interval(), y.to_interval()));
  }

  // x + s * y, s = +1 or -1 (negation is exact).
  static Affine add(const Affine& x, const Affine& y, double s) {
    if (!x.is_bounded() || !y.is_bounded())
      return interval_binary(x, y, [s](const Interval& a, const Interval& b) { return s > 0 ? a + b : a - b; });
    Ledger ledger;
    Affine z;
    z.center_ = ledger.add(x.center_, s * y.center_);
    combine(x.terms_, 1.0, y.terms_, s, z.terms_, ledger);
    if (!finish(z, ledger)) return fallback(s > 0 ? x.to_interval() + y.to_interval() : x.to_interval() - y.to_interval());
    return z;
  }

  static Affine add_double(const Affine& x, double d) {
    if (!x.is_bounded() || !std::isfinite(d)) return add(x, Affine(d), 1.0);
    Ledger ledger;
    Affine z;
    z.center_ = ledger.add(x.center_, d);
    z.terms_.reserve(x.terms_.size() + 1);
    z.terms_ = x.terms_;
    if (!finish(z, ledger)) return fallback(x.to_interval() + Interval(d));
    return z;
  }

  static Affine negate(const Affine& x) {
    if (x.is_empty()) return x;
    if (x.is_unbounded()) return make_unbounded(-x.range_upper_, -x.range_lower_);
    Affine z = x;
    z.center_ = -z.center_;
    for (AffineTerm& t : z.terms_) t.coefficient = -t.coefficient;
    return z;
  }

  static Affine scale(const Affine& x, double d) {
    if (!x.is_bounded() || !std::isfinite(d)) return interval_binary(x, Affine(d), std::multiplies<>());
    if (d == 0.0) return Affine(0.0);
    Ledger ledger;
    Affine z;
    z.center_ = ledger.mul(x.center_, d);
    z.terms_.reserve(x.terms_.size() + 1);
    for (const AffineTerm& t : x.terms_) {
      const double c = ledger.mul(t.coefficient, d);
      if (c != 0.0) z.terms_.push_back({t.index, c});
    }
    if (!finish(z, ledger)) return fallback(x.to_interval() * Interval(d));
    return z;
  }

  static Affine divide_double(const Affine& x, double d) {
    if (!x.is_bounded() || !std::isfinite(d) || d == 0.0) return interval_binary(x, Affine(d), std::divides<>());
    Ledger ledger;
    Affine z;
    z.center_ = ledger.div(x.center_, d);
    z.terms_.reserve(x.terms_.size() + 1);
    for (const AffineTerm& t : x.terms_) {
      const double c = ledger.div(t.coefficient, d);
      if (c != 0.0) z.terms_.push_back({t.index, c});
    }
    if (!finish(z, ledger)) return fallback(x.to_interval() / Interval(d));
    return z;
  }

  // ---- products ----

  static Affine multiply(const Affine& x, const Affine& y) {
    if (!x.is_bounded() || !y.is_bounded()) return interval_binary(x, y, std::multiplies<>());
    if (x.terms_.empty()) return scale(y, x.center_);
    if (y.terms_.empty()) return scale(x, y.center_);
    Ledger ledger;
    Affine z;
    combine(x.terms_, y.center_, y.terms_, x.center_, z.terms_, ledger);
    // The quadratic part sum_ij x_i y_j eps_i eps_j: the diagonal x_i y_i eps_i^2 lies in
    // x_i y_i [0, 1] (center x_i y_i / 2, radius |x_i y_i| / 2); the rest is bounded by
    // Rx Ry - sum_i |x_i y_i|. Together: D/2 +- (Rx Ry - A/2), D = sum x_i y_i, A = sum |x_i y_i|.
    double diagonal = 0.0;     // D, upper value, error in the ledger
    double diagonal_abs = 0.0;  // A, rounded down
    for (std::size_t i = 0, j = 0; i < x.terms_.size() && j < y.terms_.size();) {
      if (x.terms_[i].index < y.terms_[j].index) {
        ++i;
      } else if (y.terms_[j].index < x.terms_[i].index) {
        ++j;
      } else {
        const double a = x.terms_[i].coefficient, b = y.terms_[j].coefficient;
        diagonal = ledger.add(diagonal, ledger.mul(a, b));
        const double abs_down = -((-std::abs(a)) * std::abs(b));
        diagonal_abs = -((-diagonal_abs) - abs_down);
        ++i;
        ++j;
      }
    }
    const double quadratic_radius = radius(x.terms_) * radius(y.terms_) - (-((-diagonal_abs) * 0.5));
    ledger.add_error(std::max(quadratic_radius, 0.0));
    z.center_ = ledger.add(ledger.mul(x.center_, y.center_), ledger.mul(diagonal, 0.5));
    if (!finish(z, ledger)) return fallback(x.to_interval() * y.to_interval());
    return z;
  }

  static Affine square(const Affine& x) {
    if (!x.is_bounded()) return x.is_empty() ? x : fallback(sqr(x.to_interval()));
    Ledger ledger;
    Affine z;
    // (x0 + L)^2 = x0^2 + 2 x0 L + L^2 with L^2 in [0, R^2] = h +- h, h >= R^2 / 2.
    const double twice_center = ledger.mul(2.0, x.center_);
    z.terms_.reserve(x.terms_.size() + 1);
    for (const AffineTerm& t : x.terms_) {
      const double c = ledger.mul(twice_center, t.coefficient);
      if (c != 0.0) z.terms_.push_back({t.index, c});
    }
    const double r = radius(x.terms_);
    const double half_square = (r * r) * 0.5;
    ledger.add_error(half_square);
    z.center_ = ledger.add(ledger.mul(x.center_, x.center_), half_square);
    if (!finish(z, ledger)) return fallback(sqr(x.to_interval()));
    return z;
  }

  // ---- linearisation ----

  // f(x) = alpha * x + e(x) with e(x) in `residual` for every x in the range of x.
  static bool apply_linearisation(const Affine& x, double alpha, const Interval& residual, Affine& z) {
    Ledger ledger;
    const double zeta = midpoint(residual);
    const double delta = std::max(zeta - residual.lower(), residual.upper() - zeta);  // rounded up
    ledger.add_error(delta);
    z = Affine();
    z.center_ = ledger.add(ledger.mul(alpha, x.center_), zeta);
    if (alpha != 0.0) {
      z.terms_.reserve(x.terms_.size() + 1);
      for (const AffineTerm& t : x.terms_) {
        const double c = ledger.mul(alpha, t.coefficient);
        if (c != 0.0) z.terms_.push_back({t.index, c});
      }
    }
    return finish(z, ledger);
  }

  // Chebyshev linearisation of f over the range [a, b] of x. f is the Interval function; stationary
  // returns enclosures of every point of [a, b] where e(x) = f(x) - alpha x may have an interior
  // extremum (e' = 0, or e not differentiable). Extra candidates are harmless; missing ones are not.
  template <typename F, typename Stationary>
  static Affine linearise(const Affine& x, F f, Stationary stationary) {
    if (x.is_empty()) return x;
    const Interval range = x.to_interval();
    const Interval f_range = f(range);
    if (!x.is_bounded() || !is_bounded(range) || !is_bounded(f_range) || is_empty(f_range))
      return fallback(f_range);
    const double a = range.lower(), b = range.upper();
    const Interval fa = f(Interval(a)), fb = f(Interval(b));
    if (is_empty(fa) || is_empty(fb)) return fallback(f_range);
    const double alpha = a == b ? 0.0 : (midpoint(fb) - midpoint(fa)) / (b - a);
    if (!std::isfinite(alpha)) return fallback(f_range);
    const Interval slope(alpha);
    Interval residual = hull(fa - slope * Interval(a), fb - slope * Interval(b));
    for (const Interval& u : stationary(alpha, range)) {
      const Interval v = intersect(u, range);
      if (is_empty(v)) continue;
      const Interval fv = f(v);
      if (is_empty(fv)) return fallback(f_range);
      residual = hull(residual, fv - slope * v);
    }
    if (!is_bounded(residual)) return fallback(f_range);
    // Not better than the interval result: a fresh symbol of that is at least as tight.
    if (sliver::radius_upper(residual) >= sliver::radius_upper(f_range)) return fallback(f_range);
    Affine z;
    if (!apply_linearisation(x, alpha, residual, z)) return fallback(f_range);
    return z;
  }
};

}  // namespace detail

using detail::AffineOps;

// ---- members ------------------------------------------------------------------------------------

Affine::Affine(double c) : center_(c) {
  if (std::isnan(c)) *this = AffineOps::make_empty();
  else if (std::isinf(c)) *this = AffineOps::make_unbounded(c, c);
}

Affine Affine::from_interval(const Interval& x) { return AffineOps::make_symbol(x, 0, true); }
Affine Affine::from_interval(const Interval& x, NoiseIndex symbol) { return AffineOps::make_symbol(x, symbol, false); }
Affine Affine::empty() { return AffineOps::make_empty(); }

Affine Affine::from_terms(double center, std::span<const AffineTerm> terms) {
  if (!std::isfinite(center)) throw std::invalid_argument("Affine::from_terms: the center is not finite");
  Affine z;
  z.center_ = center;
  z.terms_.reserve(terms.size());
  for (std::size_t k = 0; k < terms.size(); ++k) {
    if (!std::isfinite(terms[k].coefficient) || (k > 0 && terms[k].index <= terms[k - 1].index))
      throw std::invalid_argument("Affine::from_terms: terms must have finite coefficients and increasing indices");
    if (terms[k].coefficient != 0.0) z.terms_.push_back(terms[k]);
  }
  return z;
}

Interval Affine::to_interval() const {
  switch (state_) {
    case State::empty:
      return empty_interval();
    case State::unbounded:
      return Interval(range_lower_, range_upper_, true);
    case State::bounded:
      break;
  }
  if (terms_.empty()) return Interval(center_, center_, true);
  const double r = AffineOps::radius(terms_);
  return Interval(-((-center_) + r), center_ + r, true);
}

double Affine::center() const { return center_; }

bool operator==(const Affine& x, const Affine& y) {
  if (x.state() != y.state() || x.term_count() != y.term_count()) return false;
  if (x.is_empty()) return true;
  if (x.is_unbounded()) return x.to_interval().lower() == y.to_interval().lower() &&
                               x.to_interval().upper() == y.to_interval().upper();
  if (x.center() != y.center()) return false;
  for (std::size_t i = 0; i < x.term_count(); ++i)
    if (x.terms()[i].index != y.terms()[i].index || x.terms()[i].coefficient != y.terms()[i].coefficient) return false;
  return true;
}

double Affine::coefficient(NoiseIndex symbol) const {
  auto it = std::lower_bound(terms_.begin(), terms_.end(), symbol,
                             [](const AffineTerm& a, NoiseIndex k) { return a.index < k; });
  return it != terms_.end() && it->index == symbol ? it->coefficient : 0.0;
}

double Affine::radius_upper() const { return AffineOps::radius(terms_); }

Affine Affine::condensed(std::size_t max_terms) const {
  Affine z = *this;
  AffineOps::condense(z.terms_, std::max<std::size_t>(max_terms, 1));
  return z;
}

// ---- arithmetic ---------------------------------------------------------------------------------

Affine operator-(const Affine& x) { return AffineOps::negate(x); }
Affine operator+(const Affine& x, const Affine& y) { return AffineOps::add(x, y, 1.0); }
Affine operator-(const Affine& x, const Affine& y) { return AffineOps::add(x, y, -1.0); }
Affine operator*(const Affine& x, const Affine& y) { return AffineOps::multiply(x, y); }
Affine operator+(const Affine& x, double y) { return AffineOps::add_double(x, y); }
Affine operator-(const Affine& x, double y) { return AffineOps::add_double(x, -y); }
Affine operator*(const Affine& x, double y) { return AffineOps::scale(x, y); }
Affine operator/(const Affine& x, double y) { return AffineOps::divide_double(x, y); }
Affine operator+(double x, const Affine& y) { return AffineOps::add_double(y, x); }
Affine operator-(double x, const Affine& y) { return AffineOps::add_double(AffineOps::negate(y), x); }
Affine operator*(double x, const Affine& y) { return AffineOps::scale(y, x); }

namespace {

// 1/y over a range excluding 0: e(y) = 1/y - alpha y is stationary where -1/y^2 = alpha.
Affine reciprocal(const Affine& y) {
  return AffineOps::linearise(
      y, [](const Interval& u) { return Interval(1.0) / u; },
      [](double alpha, const Interval&) {
        Candidates c;
        if (alpha < 0) {
          const Interval s = sqrt(Interval(-1.0) / Interval(alpha));
          c.push_back(s);
          c.push_back(-s);
        }
        return c;
      });
}

}  // namespace

Affine operator/(const Affine& x, const Affine& y) {
  if (x.is_empty() || y.is_empty()) return Affine::empty();
  if (y.is_constant()) return x / y.center();
  const Interval yr = y.to_interval();
  if (!y.is_bounded() || !x.is_bounded() || zero_in(yr)) return AffineOps::fallback(x.to_interval() / yr);
  return x * reciprocal(y);
}

Affine operator/(double x, const Affine& y) {
  if (y.is_empty() || std::isnan(x)) return Affine::empty();
  const Interval yr = y.to_interval();
  if (!y.is_bounded() || !std::isfinite(x) || zero_in(yr)) return AffineOps::fallback(Interval(x) / yr);
  if (y.is_constant()) return Affine(x) / y.center();
  return x * reciprocal(y);
}

// ---- elementary functions -----------------------------------------------------------------------

namespace {

// acos of a double, enclosed; empty outside [-1, 1].
Interval acos_enclosure(double c) {
  if (!(c >= -1.0 && c <= 1.0)) return empty_interval();
  if (c == 1.0) return Interval(0.0);
  if (c == -1.0) return pi_enclosure();
  const Interval one(1.0);
  const Interval v = Interval(2.0) * atan(sqrt((one - Interval(c)) / (one + Interval(c))));
  return intersect(v, Interval(0.0, pi_enclosure().upper(), true));
}

// sin (phase 0) or cos (phase pi/2, cos x = sin(x + pi/2)): e' = 0 where cos(x + phase) = alpha,
// x = +-acos(alpha) - phase + 2 k pi.
Candidates trig_stationary(double alpha, const Interval& range, bool cosine) {
  Candidates c;
  const Interval acos_alpha = acos_enclosure(alpha);
  if (is_empty(acos_alpha)) return c;
  const Interval two_pi = Interval(2.0) * pi_enclosure();
  const Interval phase = cosine ? pi_enclosure() * Interval(0.5) : Interval(0.0);
  constexpr double kTwoPiApprox = 6.283185307179586;
  // Generous bounds on k (the linearisation is only tried on short ranges of moderate magnitude).
  const double k_lo = std::floor(range.lower() / kTwoPiApprox) - 2.0;
  const double k_hi = std::ceil(range.upper() / kTwoPiApprox) + 2.0;
  for (double k = k_lo; k <= k_hi; k += 1.0) {
    const Interval base = Interval(k) * two_pi - phase;
    for (const Interval& u : {base + acos_alpha, base - acos_alpha})
      if (!is_empty(intersect(u, range))) c.push_back(u);
  }
  return c;
}

template <typename F>
Affine linearise_trig(const Affine& x, F f, bool cosine) {
  if (x.is_empty()) return x;
  const Interval range = x.to_interval();
  // Beyond a couple of radians a line is no better than [-1, 1]; also bounds the loop above.
  constexpr double kMaxWidth = 6.0, kMaxMagnitude = 1e9;
  if (!x.is_bounded() || !is_bounded(range) || !(range.upper() - range.lower() <= kMaxWidth) ||
      mag(range) > kMaxMagnitude)
    return AffineOps::fallback(f(range));
  return AffineOps::linearise(x, f, [cosine](double alpha, const Interval& r) {
    return trig_stationary(alpha, r, cosine);
  });
}

// Candidates +-t and 0.
Candidates symmetric(const Interval& t) {
  Candidates c;
  c.push_back(Interval(0.0));
  if (!is_empty(t)) {
    c.push_back(t);
    c.push_back(-t);
  }
  return c;
}

// Stationary points of sign(x)|x|^p - alpha x: p |x|^(p-1) = alpha, |x| = (alpha/p)^(1/(p-1)); and 0.
Candidates power_stationary(double alpha, double p) {
  const Interval ip(p);
  const Interval base = abs(Interval(alpha) / ip);
  const Interval exponent = Interval(1.0) / (ip - Interval(1.0));
  return symmetric(pow(base, exponent));
}

// x^p for a point p >= 0 range (x >= 0 throughout, and x > 0 where p <= 0).
Affine spow_point(const Affine& x, double p) {
  if (x.is_empty()) return x;
  const Interval range = x.to_interval();
  const Interval ip(p);
  if (!std::isfinite(p) || p == 0.0 || (p < 0.0 && zero_in(range))) return AffineOps::fallback(spow(range, ip));
  if (p == 1.0) return x;
  return AffineOps::linearise(
      x, [ip](const Interval& u) { return spow(u, ip); },
      [p](double alpha, const Interval&) { return power_stationary(alpha, p); });
}

}  // namespace

Affine sqr(const Affine& x) { return AffineOps::square(x); }

Affine sqrt(const Affine& x) {
  if (x.is_empty()) return x;
  const Interval range = x.to_interval();
  if (range.lower() < 0.0) return AffineOps::fallback(sqrt(range));  // domain cut (or empty)
  return AffineOps::linearise(
      x, [](const Interval& u) { return sqrt(u); },
      [](double alpha, const Interval&) {
        Candidates c;
        if (alpha > 0) c.push_back(Interval(1.0) / (Interval(4.0) * sqr(Interval(alpha))));  // 1/(2 sqrt x) = alpha
        return c;
      });
}

Affine exp(const Affine& x) {
  return AffineOps::linearise(
      x, [](const Interval& u) { return exp(u); },
      [](double alpha, const Interval&) {
        Candidates c;
        if (alpha > 0) c.push_back(log(Interval(alpha)));
        return c;
      });
}

Affine log(const Affine& x) {
  if (x.is_empty()) return x;
  const Interval range = x.to_interval();
  if (range.lower() <= 0.0) return AffineOps::fallback(log(range));  // domain cut: unbounded or empty
  return AffineOps::linearise(
      x, [](const Interval& u) { return log(u); },
      [](double alpha, const Interval&) {
        Candidates c;
        if (alpha > 0) c.push_back(Interval(1.0) / Interval(alpha));
        return c;
      });
}

Affine sin(const Affine& x) {
  return linearise_trig(x, [](const Interval& u) { return sin(u); }, false);
}

Affine cos(const Affine& x) {
  return linearise_trig(x, [](const Interval& u) { return cos(u); }, true);
}

Affine tan(const Affine& x) {
  if (x.is_empty()) return x;
  return AffineOps::fallback(tan(x.to_interval()));
}

Affine atan(const Affine& x) {
  // atan' = 1/(1 + x^2) = alpha at x = +-sqrt(1/alpha - 1).
  return AffineOps::linearise(
      x, [](const Interval& u) { return atan(u); },
      [](double alpha, const Interval&) {
        if (!(alpha > 0)) return Candidates{};
        return symmetric(sqrt(Interval(1.0) / Interval(alpha) - Interval(1.0)));
      });
}

Affine tanh(const Affine& x) {
  // tanh' = 1 - tanh^2 = alpha at x = +-atanh(w), w = sqrt(1 - alpha), atanh(w) = log((1+w)/(1-w))/2.
  return AffineOps::linearise(
      x, [](const Interval& u) { return tanh(u); },
      [](double alpha, const Interval& range) {
        if (!(alpha > 0)) return Candidates{};
        const Interval one(1.0);
        const Interval w = sqrt(one - Interval(alpha));
        if (is_empty(w)) return Candidates{};
        if (w.upper() >= 1.0) return Candidates{range};
        return symmetric(Interval(0.5) * log((one + w) / (one - w)));
      });
}

Affine sigmoid(const Affine& x) {
  // s' = s (1 - s) = alpha at x = +-log((1+w)/(1-w)), w = sqrt(1 - 4 alpha).
  return AffineOps::linearise(
      x, [](const Interval& u) { return sigmoid(u); },
      [](double alpha, const Interval& range) {
        if (!(alpha > 0)) return Candidates{};
        const Interval one(1.0);
        const Interval w = sqrt(one - Interval(4.0) * Interval(alpha));
        if (is_empty(w)) return Candidates{};
        if (w.upper() >= 1.0) return Candidates{range};
        return symmetric(log((one + w) / (one - w)));
      });
}

Affine abs(const Affine& x) {
  if (x.is_empty()) return x;
  const Interval range = x.to_interval();
  if (range.lower() >= 0.0) return x;
  if (range.upper() <= 0.0) return -x;
  // e(x) = |x| - alpha x is piecewise linear with its kink at 0.
  return AffineOps::linearise(
      x, [](const Interval& u) { return abs(u); },
      [](double, const Interval&) { return Candidates{Interval(0.0)}; });
}

Affine spow(const Affine& x, double a) { return spow_point(x, a); }

Affine spow(const Affine& x, const Affine& a) {
  if (x.is_empty() || a.is_empty()) return Affine::empty();
  if (a.is_constant()) return spow_point(x, a.center());
  return AffineOps::fallback(spow(x.to_interval(), a.to_interval()));
}

Affine pow_int(const Affine& x, int n) {
  if (x.is_empty()) return x;
  if (n == 0) return Affine(1.0);
  if (n == 1) return x;
  if (n == 2) return sqr(x);
  // Small powers as products keep every symbol and need no stationary points (which would cost real
  // powers); both forms are sound, the product is the one that is cheap in a branch-and-bound loop.
  if (n == 3) return sqr(x) * x;
  if (n == 4) return sqr(sqr(x));
  const Interval range = x.to_interval();
  if (n < 0 && zero_in(range)) return AffineOps::fallback(pow_int(range, n));
  return AffineOps::linearise(
      x, [n](const Interval& u) { return pow_int(u, n); },
      [n](double alpha, const Interval&) { return power_stationary(alpha, static_cast<double>(n)); });
}

Affine pow(const Affine& x, double y) {
  if (x.is_empty() || std::isnan(y)) return Affine::empty();
  const Interval range = x.to_interval();
  // IEEE 1788 pow: defined on x >= 0 (x > 0 for y <= 0); a cut domain gives the interval result.
  if (range.lower() < 0.0 || (y <= 0.0 && range.lower() <= 0.0) || y == 0.0 || !std::isfinite(y))
    return AffineOps::fallback(pow(range, Interval(y)));
  return spow_point(x, y);  // on x >= 0 the signed power is the power
}

Affine pow(const Affine& x, const Affine& y) {
  if (x.is_empty() || y.is_empty()) return Affine::empty();
  if (y.is_constant()) return pow(x, y.center());
  const Interval xr = x.to_interval();
  if (x.is_bounded() && y.is_bounded() && xr.lower() > 0.0) return exp(y * log(x));
  return AffineOps::fallback(pow(xr, y.to_interval()));
}

Affine min(const Affine& x, const Affine& y) {
  if (x.is_empty() || y.is_empty()) return Affine::empty();
  const Interval xr = x.to_interval(), yr = y.to_interval();
  if (xr.upper() <= yr.lower()) return x;
  if (yr.upper() <= xr.lower()) return y;
  return AffineOps::fallback(min(xr, yr));
}

Affine max(const Affine& x, const Affine& y) {
  if (x.is_empty() || y.is_empty()) return Affine::empty();
  const Interval xr = x.to_interval(), yr = y.to_interval();
  if (xr.upper() <= yr.lower()) return y;
  if (yr.upper() <= xr.lower()) return x;
  return AffineOps::fallback(max(xr, yr));
}

Affine sign(const Affine& x) {
  if (x.is_empty()) return x;
  return AffineOps::fallback(sign(x.to_interval()));  // degenerate results are exact constants
}

}  // namespace sliver
