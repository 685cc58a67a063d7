// sliver::Affine — affine arithmetic: x = x0 + sum_i x_i * eps_i with every noise symbol eps_i in
// [-1, 1], double center x0 and coefficients x_i, terms stored sorted by noise index.
//
// Soundness invariant: an Affine is a function of the shared noise symbols; for every operation op and
// every assignment of the symbols in [-1, 1] (one value per symbol, shared by all forms), the exact
// real op(x(eps), y(eps)) equals z(eps, eps_new) for some value of the operation's fresh symbol(s).
// Hence to_interval() (outward rounded) encloses every value the form can represent, and shared symbols
// keep correlations: x - x is exactly 0, x * (1 - x) over [0, 1] encloses [0, 0.25].
// How it holds:
//  * Coefficients are computed with the CPU rounding upward (callers hold sliver::UpwardRounding,
//    numerics/rounding.hpp). Each rounded c = a op b is computed as hi = a op b and lo = -((-a) op b);
//    hi - lo (rounded up) bounds its error, and all errors of one operation, plus its linearisation
//    error, go into ONE fresh noise term.
//  * Nonlinear functions use a linearisation f(x) ~ alpha * x + zeta +- delta over the input range
//    [a, b] (Chebyshev: alpha is the secant slope). alpha is any double; zeta and delta come from an
//    interval enclosure of f(x) - alpha * x over [a, b] (endpoints and every stationary point, with the
//    Interval functions of numerics/interval.hpp), so they hold for every real x in [a, b].
//  * Where linearising is impossible or no better than the interval result (tan; sin/cos over more
//    than 6 radians; min/max/sign with overlapping ranges; division by a form whose range contains 0;
//    a domain cut such as sqrt of [-1, 4]; any linearisation whose delta is not below the radius of
//    the interval result), the result is the Interval function of to_interval() as a fresh symbol.
//  * States: bounded (all numbers finite), unbounded (only an interval with an infinite bound is known;
//    operations fall back to interval arithmetic and may become bounded again, e.g. exp([-inf, 0])),
//    empty (IEEE 1788 set semantics: log of [-2, -1]; propagates through every operation).
//    If any coefficient computation overflows, the result is the interval fallback.
//
// Noise symbols: fresh indices come from a THREAD-LOCAL counter. An evaluation should open an
// AffineNoiseScope (first fresh index after its input symbols) so results are deterministic.
// Forms from different threads or from different scopes must never be combined: they may reuse the
// same index for unrelated symbols (a result would then be unsound). Input variables get explicit
// indices below the scope's start: Affine::from_interval(range, index).
// Term cap: when a result has more than max_affine_terms() terms (thread-local, default 64), its
// smallest-magnitude terms are merged into one fresh symbol (sum of magnitudes rounded up).
#pragma once

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <span>

#include "numerics/interval.hpp"

namespace sliver {

// Identifies a noise symbol eps_i in [-1, 1].
using NoiseIndex = std::uint64_t;

// One term x_i * eps_i of an affine form.
struct AffineTerm {
  NoiseIndex index;
  double coefficient;
};

namespace detail {
struct AffineOps;

// A vector of terms that keeps up to kInline terms inside the form (no heap allocation for small
// forms). Only what affine.cpp needs; AffineTerm is trivially copyable.
class AffineTermBuffer {
 public:
  static constexpr std::uint32_t kInline = 8;

  AffineTermBuffer() noexcept {}
  AffineTermBuffer(const AffineTermBuffer& other) { copy_from(other); }
  AffineTermBuffer(AffineTermBuffer&& other) noexcept { steal(other); }
  AffineTermBuffer& operator=(const AffineTermBuffer& other) {
    if (this != &other) copy_from(other);
    return *this;
  }
  AffineTermBuffer& operator=(AffineTermBuffer&& other) noexcept {
    if (this != &other) {
      release();
      steal(other);
    }
    return *this;
  }
  ~AffineTermBuffer() { release(); }

  std::size_t size() const { return size_; }
  bool empty() const { return size_ == 0; }
  AffineTerm* data() { return on_heap() ? heap_ : inline_; }
  const AffineTerm* data() const { return on_heap() ? heap_ : inline_; }
  AffineTerm* begin() { return data(); }
  AffineTerm* end() { return data() + size_; }
  const AffineTerm* begin() const { return data(); }
  const AffineTerm* end() const { return data() + size_; }
  AffineTerm& operator[](std::size_t i) { return data()[i]; }
  const AffineTerm& operator[](std::size_t i) const { return data()[i]; }
  const AffineTerm& back() const { return data()[size_ - 1]; }

  void reserve(std::size_t n) {
    if (n <= capacity_) return;
    const std::size_t capacity = std::max<std::size_t>(n, 2 * std::size_t{capacity_});
    AffineTerm* fresh = new AffineTerm[capacity];
    std::copy_n(data(), size_, fresh);
    if (on_heap()) delete[] heap_;
    heap_ = fresh;
    capacity_ = static_cast<std::uint32_t>(capacity);
  }
  void push_back(const AffineTerm& t) {
    if (size_ == capacity_) reserve(std::size_t{size_} + 1);
    data()[size_++] = t;
  }
  // Inserts t before position `at` (0 <= at <= size()).
  void insert_at(std::size_t at, const AffineTerm& t) {
    if (size_ == capacity_) reserve(std::size_t{size_} + 1);
    AffineTerm* d = data();
    std::copy_backward(d + at, d + size_, d + size_ + 1);
    d[at] = t;
    ++size_;
  }
  // Keeps the first n <= size() terms.
  void truncate(std::size_t n) { size_ = static_cast<std::uint32_t>(std::min<std::size_t>(n, size_)); }
  void clear() { size_ = 0; }

 private:
  bool on_heap() const { return capacity_ > kInline; }
  void copy_from(const AffineTermBuffer& other) {
    size_ = 0;
    if (other.on_heap()) {
      reserve(other.size_);
      std::copy_n(other.heap_, other.size_, data());
      size_ = other.size_;
    } else {
      const std::uint32_t n = std::min(other.size_, kInline);
      std::copy_n(other.inline_, n, data());
      size_ = n;
    }
  }
  void steal(AffineTermBuffer& other) noexcept {
    if (other.on_heap()) {
      heap_ = other.heap_;
      capacity_ = other.capacity_;
      size_ = other.size_;
      other.capacity_ = kInline;
      other.size_ = 0;
    } else {
      const std::uint32_t n = std::min(other.size_, kInline);
      std::copy_n(other.inline_, n, inline_);
      capacity_ = kInline;
      size_ = n;
    }
  }
  void release() noexcept {
    if (on_heap()) delete[] heap_;
    capacity_ = kInline;
    size_ = 0;
  }

  union {
    AffineTerm inline_[kInline];
    AffineTerm* heap_;
  };
  std::uint32_t size_ = 0;
  std::uint32_t capacity_ = kInline;
};
}  // namespace detail

class Affine {
 public:
  enum class State : unsigned char { bounded, unbounded, empty };
  // Terms held inline before the form allocates (keeps small forms off the heap).
  static constexpr std::size_t kInlineTerms = detail::AffineTermBuffer::kInline;
  using Terms = detail::AffineTermBuffer;

  // The exact constant 0.
  Affine() = default;
  // The exact constant c (NaN: empty; +-inf: unbounded with range [c, c]).
  explicit Affine(double c);

  // A fresh noise symbol spanning x: center midpoint(x), one term of radius_upper(x).
  // Degenerate x: the exact constant; unbounded x: an unbounded form; empty x: the empty form.
  static Affine from_interval(const Interval& x);
  // The same with the given noise index (for input variables; must not be issued as a fresh index
  // in the same computation, i.e. below the AffineNoiseScope start).
  static Affine from_interval(const Interval& x, NoiseIndex symbol);
  static Affine empty();
  // center + sum terms[k].coefficient * eps_{terms[k].index}: indices strictly increasing, finite
  // coefficients (zeros are dropped). Throws std::invalid_argument otherwise.
  static Affine from_terms(double center, std::span<const AffineTerm> terms);

  // Sound enclosure of every value of the form (outward rounded); empty interval for the empty form.
  Interval to_interval() const;
  bool is_empty() const { return state_ == State::empty; }
  bool is_unbounded() const { return state_ == State::unbounded; }
  bool is_bounded() const { return state_ == State::bounded; }
  // Bounded with no terms (an exact double).
  bool is_constant() const { return state_ == State::bounded && terms_.empty(); }
  State state() const { return state_; }
  // Center x0 (unbounded: midpoint of the range; empty: NaN).
  double center() const;
  // Number of noise terms (0 unless bounded).
  std::size_t term_count() const { return terms_.size(); }
  // Terms sorted by strictly increasing index, no zero coefficients.
  std::span<const AffineTerm> terms() const { return {terms_.data(), terms_.size()}; }
  // The coefficient of a symbol (0 if absent).
  double coefficient(NoiseIndex symbol) const;
  // Upper bound of sum_i |x_i| (0 unless bounded).
  double radius_upper() const;
  // The same form with at most max_terms terms (smallest merged into one fresh symbol); max_terms >= 1.
  Affine condensed(std::size_t max_terms) const;

  Affine& operator+=(const Affine& y);
  Affine& operator-=(const Affine& y);
  Affine& operator*=(const Affine& y);
  Affine& operator/=(const Affine& y);
  Affine& operator+=(double y);
  Affine& operator-=(double y);
  Affine& operator*=(double y);
  Affine& operator/=(double y);

 private:
  friend struct detail::AffineOps;
  double center_ = 0.0;
  State state_ = State::bounded;
  // Only for State::unbounded: the known range.
  double range_lower_ = 0.0;
  double range_upper_ = 0.0;
  Terms terms_;
};

// ---- noise symbols and term cap (thread-local) -------------------------------------------------

// The index the next fresh symbol gets on this thread (without taking it).
NoiseIndex next_noise_index();
// Takes a fresh index on this thread.
NoiseIndex take_noise_index();

// RAII: sets this thread's next fresh index to first_fresh and restores the previous counter on exit.
// Open one per evaluation (first_fresh = number of input symbols) for deterministic results; forms
// made inside must not be combined with forms from outside the scope.
class AffineNoiseScope {
 public:
  explicit AffineNoiseScope(NoiseIndex first_fresh);
  ~AffineNoiseScope();
  AffineNoiseScope(const AffineNoiseScope&) = delete;
  AffineNoiseScope& operator=(const AffineNoiseScope&) = delete;

 private:
  NoiseIndex saved_;
};

constexpr std::size_t kDefaultMaxAffineTerms = 64;
// The term cap of results computed on this thread (>= 2; smaller values are raised to 2).
std::size_t max_affine_terms();
void set_max_affine_terms(std::size_t n);

// RAII: sets this thread's term cap and restores the previous one.
class AffineTermLimit {
 public:
  explicit AffineTermLimit(std::size_t n);
  ~AffineTermLimit();
  AffineTermLimit(const AffineTermLimit&) = delete;
  AffineTermLimit& operator=(const AffineTermLimit&) = delete;

 private:
  std::size_t saved_;
};

// ---- arithmetic --------------------------------------------------------------------------------

Affine operator-(const Affine& x);
inline Affine operator+(const Affine& x) { return x; }
Affine operator+(const Affine& x, const Affine& y);
Affine operator-(const Affine& x, const Affine& y);
Affine operator*(const Affine& x, const Affine& y);
Affine operator/(const Affine& x, const Affine& y);
Affine operator+(const Affine& x, double y);
Affine operator-(const Affine& x, double y);
Affine operator*(const Affine& x, double y);
Affine operator/(const Affine& x, double y);
Affine operator+(double x, const Affine& y);
Affine operator-(double x, const Affine& y);
Affine operator*(double x, const Affine& y);
Affine operator/(double x, const Affine& y);

inline Affine& Affine::operator+=(const Affine& y) { return *this = *this + y; }
inline Affine& Affine::operator-=(const Affine& y) { return *this = *this - y; }
inline Affine& Affine::operator*=(const Affine& y) { return *this = *this * y; }
inline Affine& Affine::operator/=(const Affine& y) { return *this = *this / y; }
inline Affine& Affine::operator+=(double y) { return *this = *this + y; }
inline Affine& Affine::operator-=(double y) { return *this = *this - y; }
inline Affine& Affine::operator*=(double y) { return *this = *this * y; }
inline Affine& Affine::operator/=(double y) { return *this = *this / y; }

// Structural identity (same state, center and terms), not a comparison of the represented values.
bool operator==(const Affine& x, const Affine& y);

inline Interval to_interval(const Affine& x) { return x.to_interval(); }
inline bool is_empty(const Affine& x) { return x.is_empty(); }

// ---- elementary functions (same domains as the Interval functions) ------------------------------

Affine sqr(const Affine& x);
// Domain x >= 0: a range partly below 0 gives the interval result sqrt(to_interval(x)).
Affine sqrt(const Affine& x);
Affine exp(const Affine& x);
// Domain x > 0: a range reaching 0 or below gives the interval result (unbounded or empty).
Affine log(const Affine& x);
Affine sin(const Affine& x);
Affine cos(const Affine& x);
Affine tan(const Affine& x);
Affine atan(const Affine& x);
Affine tanh(const Affine& x);
// 1 / (1 + exp(-x)).
Affine sigmoid(const Affine& x);
Affine abs(const Affine& x);
// Signed power |x|^a * sign(x) (a usually a constant; a non-degenerate a gives the interval result).
Affine spow(const Affine& x, const Affine& a);
Affine spow(const Affine& x, double a);
// x^n (IEEE 1788 pown).
Affine pow_int(const Affine& x, int n);
// x^y, defined for x > 0 (and x = 0, y > 0), like Interval pow.
Affine pow(const Affine& x, const Affine& y);
Affine pow(const Affine& x, double y);
// min / max: the operand itself when the ranges are ordered, else the interval result.
Affine min(const Affine& x, const Affine& y);
Affine max(const Affine& x, const Affine& y);
// Set-valued sign: exact +-1 where the range excludes 0, else the interval result.
Affine sign(const Affine& x);

}  // namespace sliver
