#include "numerics/affine_dense.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "numerics/rounding.hpp"
#include "numerics/tape_evaluate.hpp"

namespace sliver {

namespace {

// Rounding-error bookkeeping (the CPU rounds upward): a op b is an upper value, -((-a) op b) a lower
// value of the exact result, their difference (rounded up) bounds the error of keeping the upper one.
class ErrorSum {
 public:
  double add(double a, double b) { return note(a + b, -((-a) - b)); }
  double sub(double a, double b) { return note(a - b, -((-a) + b)); }
  double mul(double a, double b) { return note(a * b, -((-a) * b)); }
  double total() const { return error_; }
  // An overflow makes hi infinite (and hi - lo infinite or NaN), so one test at the end of an
  // operation catches it; no branch per coefficient (the loops vectorise).
  bool ok() const { return std::isfinite(error_); }

 private:
  double note(double hi, double lo) {
    error_ += hi - lo;
    return hi;
  }
  double error_ = 0.0;
};

constexpr NoiseIndex kErrorX = DenseAffine::kMaxSymbols + 1;
constexpr NoiseIndex kErrorY = DenseAffine::kMaxSymbols + 2;
constexpr NoiseIndex kErrorZ = DenseAffine::kMaxSymbols + 3;
constexpr NoiseIndex kFirstFresh = DenseAffine::kMaxSymbols + 4;

}  // namespace

struct DenseAffineOps {
  static DenseAffine empty() {
    DenseAffine z;
    z.state_ = DenseAffine::State::empty;
    z.center_ = std::numeric_limits<double>::quiet_NaN();
    return z;
  }

  static DenseAffine interval_form(double lo, double hi) {
    DenseAffine z;
    z.state_ = DenseAffine::State::interval;
    z.lower_ = lo;
    z.upper_ = hi;
    return z;
  }

  // Sum of |c_i| for i < n, rounded up.
  static double radius(const DenseAffine& x) {
    double r = 0.0;
    for (std::size_t i = 0; i < x.n_; ++i) r += std::abs(x.c_[i]);
    return r;
  }

  // z = x + s * y (s = +1 or -1, exact).
  static DenseAffine add(const DenseAffine& x, const DenseAffine& y, bool subtract) {
    if (x.is_empty() || y.is_empty()) return empty();
    if (!x.is_bounded() || !y.is_bounded())
      return DenseAffine::from_interval(subtract ? x.to_interval() - y.to_interval() : x.to_interval() + y.to_interval());
    ErrorSum err;
    DenseAffine z;
    z.n_ = std::max(x.n_, y.n_);
    if (subtract) {
      z.center_ = err.sub(x.center_, y.center_);
      for (std::size_t i = 0; i < z.n_; ++i) z.c_[i] = err.sub(x.c_[i], y.c_[i]);
    } else {
      z.center_ = err.add(x.center_, y.center_);
      for (std::size_t i = 0; i < z.n_; ++i) z.c_[i] = err.add(x.c_[i], y.c_[i]);
    }
    z.error_ = err.total() + x.error_ + y.error_;
    if (!err.ok() || !std::isfinite(z.error_))
      return DenseAffine::from_interval(subtract ? x.to_interval() - y.to_interval() : x.to_interval() + y.to_interval());
    return z;
  }

  static DenseAffine multiply(const DenseAffine& x, const DenseAffine& y) {
    if (x.is_empty() || y.is_empty()) return empty();
    if (!x.is_bounded() || !y.is_bounded()) return DenseAffine::from_interval(x.to_interval() * y.to_interval());
    // (x0 + Lx + ex)(y0 + Ly + ey) = x0 y0 + y0 Lx + x0 Ly + Lx Ly + (x0 + Lx) ey + (y0 + Ly) ex + ex ey.
    // Lx Ly = sum_ij x_i y_j eps_i eps_j: the diagonal lies in D/2 +- A/2 (D = sum x_i y_i,
    // A = sum |x_i y_i|), the rest in +-(Rx Ry - A); together D/2 +- (Rx Ry - A/2).
    ErrorSum err;
    DenseAffine z;
    if (x.n_ == 0 || y.n_ == 0) {
      // One factor has no input symbol (a coefficient of an expanded polynomial, typically): half the
      // products in such an F. The general formula with the zero coefficients and the zero diagonal
      // substituted, evaluated in the same order, so the result is bit for bit the general one.
      const bool y_constant = y.n_ == 0;
      const DenseAffine& f = y_constant ? x : y;
      const double k = y_constant ? y.center_ : x.center_;
      const double zero = f.center_ * 0.0;  // the general formula's (other center) * 0, with its sign
      z.n_ = f.n_;
      for (std::size_t i = 0; i < z.n_; ++i) z.c_[i] = err.mul(k, f.c_[i]) + zero;
      const double rx = y_constant ? radius(x) : 0.0, ry = y_constant ? 0.0 : radius(y);
      const double quadratic = std::max(rx * ry - 0.0, 0.0);
      const double cross = (std::abs(x.center_) + rx) * y.error_ + (std::abs(y.center_) + ry) * x.error_ +
                           x.error_ * y.error_;
      z.center_ = err.add(err.mul(x.center_, y.center_), 0.0);
      z.error_ = err.total() + quadratic + cross;
      if (!err.ok() || !std::isfinite(z.error_)) return DenseAffine::from_interval(x.to_interval() * y.to_interval());
      return z;
    }
    z.n_ = std::max(x.n_, y.n_);
    double diagonal = 0.0, diagonal_abs = 0.0;  // D (error in err), A rounded down
    for (std::size_t i = 0; i < z.n_; ++i) {
      const double a = x.c_[i], b = y.c_[i];
      z.c_[i] = err.add(err.mul(y.center_, a), err.mul(x.center_, b));
      diagonal = err.add(diagonal, err.mul(a, b));
      diagonal_abs = -((-diagonal_abs) - (-((-std::abs(a)) * std::abs(b))));
    }
    const double rx = radius(x), ry = radius(y);
    const double quadratic = std::max(rx * ry - (-((-diagonal_abs) * 0.5)), 0.0);
    const double cross = (std::abs(x.center_) + rx) * y.error_ + (std::abs(y.center_) + ry) * x.error_ +
                         x.error_ * y.error_;
    z.center_ = err.add(err.mul(x.center_, y.center_), err.mul(diagonal, 0.5));
    z.error_ = err.total() + quadratic + cross;
    if (!err.ok() || !std::isfinite(z.error_)) return DenseAffine::from_interval(x.to_interval() * y.to_interval());
    return z;
  }

  static DenseAffine square(const DenseAffine& x) {
    if (x.is_empty()) return x;
    if (!x.is_bounded()) return DenseAffine::from_interval(sqr(x.to_interval()));
    // (x0 + L + e)^2 = x0^2 + 2 x0 L + 2 x0 e + (L + e)^2, (L + e)^2 in [0, (R + e)^2] = h +- h.
    ErrorSum err;
    DenseAffine z;
    z.n_ = x.n_;
    const double twice = 2.0 * x.center_;  // exact (overflow is caught below)
    for (std::size_t i = 0; i < z.n_; ++i) z.c_[i] = err.mul(twice, x.c_[i]);
    const double s = radius(x) + x.error_;
    const double half_square = (s * s) * 0.5;
    z.center_ = err.add(err.mul(x.center_, x.center_), half_square);
    z.error_ = err.total() + half_square + std::abs(twice) * x.error_;
    if (!err.ok() || !std::isfinite(twice) || !std::isfinite(z.error_))
      return DenseAffine::from_interval(sqr(x.to_interval()));
    return z;
  }

  // f applied through sliver::Affine's sound linearisations.
  template <class F>
  static DenseAffine via_affine(const DenseAffine& x, F f) {
    if (x.is_empty()) return x;
    AffineNoiseScope scope(kFirstFresh);
    return DenseAffine::from_affine(f(x.to_affine(kErrorX)));
  }
  template <class F>
  static DenseAffine via_affine(const DenseAffine& x, const DenseAffine& y, F f) {
    if (x.is_empty() || y.is_empty()) return empty();
    AffineNoiseScope scope(kFirstFresh);
    return DenseAffine::from_affine(f(x.to_affine(kErrorX), y.to_affine(kErrorY)));
  }
  template <class F>
  static DenseAffine via_affine(const DenseAffine& x, const DenseAffine& y, const DenseAffine& w, F f) {
    if (x.is_empty() || y.is_empty() || w.is_empty()) return empty();
    AffineNoiseScope scope(kFirstFresh);
    return DenseAffine::from_affine(f(x.to_affine(kErrorX), y.to_affine(kErrorY), w.to_affine(kErrorZ)));
  }
};

DenseAffine::DenseAffine(double c) : center_(c) {
  if (std::isnan(c)) *this = DenseAffineOps::empty();
  else if (std::isinf(c)) *this = DenseAffineOps::interval_form(c, c);
}

DenseAffine DenseAffine::from_interval(const Interval& x) {
  if (sliver::is_empty(x)) return DenseAffineOps::empty();
  const double lo = x.lower(), hi = x.upper();
  if (lo == hi) return DenseAffine(lo);
  if (!sliver::is_bounded(x)) return DenseAffineOps::interval_form(lo, hi);
  const double m = midpoint(x);
  const double r = std::max(m - lo, hi - m);  // rounded up: [m - r, m + r] contains x
  if (!std::isfinite(r)) return DenseAffineOps::interval_form(lo, hi);
  DenseAffine z;
  z.center_ = m;
  z.error_ = r;
  return z;
}

DenseAffine DenseAffine::input(const Interval& x, std::size_t i) {
  if (i >= kMaxSymbols) throw std::invalid_argument("DenseAffine::input: symbol index out of range");
  DenseAffine z = from_interval(x);
  if (z.is_bounded() && z.error_ > 0.0) {
    z.n_ = static_cast<std::uint8_t>(i + 1);
    z.c_[i] = z.error_;
    z.error_ = 0.0;
  }
  return z;
}

DenseAffine DenseAffine::from_affine(const Affine& a) {
  if (a.is_empty()) return DenseAffineOps::empty();
  if (!a.is_bounded()) return from_interval(a.to_interval());
  DenseAffine z;
  z.center_ = a.center();
  double error = 0.0;  // rounded up
  for (const AffineTerm& t : a.terms()) {
    if (t.index >= 1 && t.index <= kMaxSymbols) {
      const std::size_t i = static_cast<std::size_t>(t.index - 1);
      z.c_[i] = t.coefficient;
      z.n_ = std::max(z.n_, static_cast<std::uint8_t>(i + 1));
    } else {
      error += std::abs(t.coefficient);
    }
  }
  z.error_ = error;
  if (!std::isfinite(error) || !std::isfinite(z.center_)) return from_interval(a.to_interval());
  return z;
}

Affine DenseAffine::to_affine(NoiseIndex error_symbol) const {
  if (state_ == State::empty) return Affine::empty();
  if (state_ == State::interval) return Affine::from_interval(to_interval(), error_symbol);
  AffineTerm terms[kMaxSymbols + 1];
  std::size_t k = 0;
  for (std::size_t i = 0; i < n_; ++i)
    if (c_[i] != 0.0) terms[k++] = {static_cast<NoiseIndex>(i + 1), c_[i]};
  if (error_ > 0.0) terms[k++] = {error_symbol, error_};
  return Affine::from_terms(center_, {terms, k});
}

Interval DenseAffine::to_interval() const {
  switch (state_) {
    case State::empty: return empty_interval();
    case State::interval: return Interval(lower_, upper_, true);
    case State::bounded: break;
  }
  const double r = DenseAffineOps::radius(*this) + error_;
  if (r == 0.0) return Interval(center_, center_, true);
  return Interval(-((-center_) + r), center_ + r, true);
}

DenseAffine operator-(const DenseAffine& x) {
  if (x.is_empty()) return x;
  if (!x.is_bounded()) return DenseAffine::from_interval(-x.to_interval());
  return DenseAffine(0.0) - x;
}
DenseAffine operator+(const DenseAffine& x, const DenseAffine& y) { return DenseAffineOps::add(x, y, false); }
DenseAffine operator-(const DenseAffine& x, const DenseAffine& y) { return DenseAffineOps::add(x, y, true); }
DenseAffine operator*(const DenseAffine& x, const DenseAffine& y) { return DenseAffineOps::multiply(x, y); }
DenseAffine operator/(const DenseAffine& x, const DenseAffine& y) {
  return DenseAffineOps::via_affine(x, y, [](const Affine& a, const Affine& b) { return a / b; });
}

DenseAffine sqr(const DenseAffine& x) { return DenseAffineOps::square(x); }

DenseAffine pow_int(const DenseAffine& x, int n) {
  if (x.is_empty()) return x;
  if (n == 0) return DenseAffine(1.0);
  if (n == 1) return x;
  if (n == 2) return sqr(x);
  if (n == 3) return sqr(x) * x;
  if (n == 4) return sqr(sqr(x));
  return DenseAffineOps::via_affine(x, [n](const Affine& a) { return pow_int(a, n); });
}

#define SLIVER_DENSE_UNARY(name) \
  DenseAffine name(const DenseAffine& x) { \
    return DenseAffineOps::via_affine(x, [](const Affine& a) { return name(a); }); \
  }
SLIVER_DENSE_UNARY(sqrt)
SLIVER_DENSE_UNARY(exp)
SLIVER_DENSE_UNARY(log)
SLIVER_DENSE_UNARY(sin)
SLIVER_DENSE_UNARY(cos)
SLIVER_DENSE_UNARY(tan)
SLIVER_DENSE_UNARY(atan)
SLIVER_DENSE_UNARY(tanh)
SLIVER_DENSE_UNARY(sigmoid)
SLIVER_DENSE_UNARY(abs)
SLIVER_DENSE_UNARY(sign)
#undef SLIVER_DENSE_UNARY

#define SLIVER_DENSE_BINARY(name, call) \
  DenseAffine name(const DenseAffine& x, const DenseAffine& y) { \
    return DenseAffineOps::via_affine(x, y, [](const Affine& a, const Affine& b) { return call(a, b); }); \
  }
SLIVER_DENSE_BINARY(min, sliver::min)
SLIVER_DENSE_BINARY(max, sliver::max)
SLIVER_DENSE_BINARY(pow, sliver::pow)
SLIVER_DENSE_BINARY(spow, sliver::spow)
SLIVER_DENSE_BINARY(abs_pow, expr::affine_ops::abs_pow)
#undef SLIVER_DENSE_BINARY

DenseAffine select(const DenseAffine& c, const DenseAffine& p, const DenseAffine& n) {
  return DenseAffineOps::via_affine(c, p, n, [](const Affine& a, const Affine& b, const Affine& d) {
    return expr::affine_ops::select(a, b, d);
  });
}

DenseAffine jump(const DenseAffine& u) {
  return DenseAffineOps::via_affine(u, [](const Affine& a) { return expr::affine_ops::jump(a); });
}

namespace expr {

void ScalarTraits<DenseAffine>::check_context() {
  if (!rounding_is_upward()) throw std::logic_error("DenseAffine tape evaluation outside an UpwardRounding scope");
}

template void Tape::evaluate<DenseAffine>(const DenseAffine* inputs, DenseAffine* outputs,
                                          Workspace<DenseAffine>& ws) const;
template std::vector<DenseAffine> Tape::evaluate<DenseAffine>(const std::vector<DenseAffine>& inputs) const;

}  // namespace expr

}  // namespace sliver
