// sliver::DenseAffine — affine arithmetic over a fixed set of input symbols with one accumulated error
// term: x = x0 + sum_{i < n} x_i eps_i + e * eps_x, every eps in [-1, 1], e >= 0, n <= kMaxSymbols.
//
// The input symbols eps_0 .. eps_{n-1} are shared by all forms of one evaluation (they carry the
// correlations that make affine arithmetic tighter than intervals); eps_x is private to the form:
// every rounding error, linearisation error and product of symbols goes into e, so a form never
// grows beyond n + 1 numbers and an operation costs O(n) with no allocation and no fresh-symbol
// bookkeeping. This loses only the correlations between error terms that sliver::Affine keeps.
// Soundness invariant: for every assignment of the input symbols in [-1, 1], the exact real result of
// the operation applied to the exact values of the operands lies in z0 + sum z_i eps_i + [-e, e].
// Coefficients are rounded with the CPU rounding upward (callers hold sliver::UpwardRounding) and each
// rounding error is bounded by the difference of the upper and the lower computation and added to e.
// Products, squares and sums are computed directly; every other function converts the form to a
// sliver::Affine (input symbol i -> noise index i + 1, the error terms -> their own indices), applies
// its sound linearisation and folds every non-input term of the result back into e.
// States: bounded (finite numbers), interval (only an enclosure is known, e.g. unbounded), empty.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

#include "numerics/affine.hpp"
#include "numerics/interval.hpp"
#include "numerics/tape.hpp"

namespace sliver {

class DenseAffine {
 public:
  static constexpr std::size_t kMaxSymbols = 16;
  enum class State : unsigned char { bounded, interval, empty };

  DenseAffine() = default;  // the exact constant 0
  // The exact constant c (NaN: empty; +-inf: the interval [c, c]).
  explicit DenseAffine(double c);
  // Center and error only (no input symbol): for constants and interval results.
  static DenseAffine from_interval(const Interval& x);
  // Input symbol i (< kMaxSymbols) spanning x: center midpoint(x), coefficient radius (rounded up).
  // Degenerate, unbounded or empty x: as from_interval.
  static DenseAffine input(const Interval& x, std::size_t i);
  // Folds a sliver::Affine into this shape: terms with index 1..kMaxSymbols become the input
  // coefficients 0..kMaxSymbols-1, all others go into the error.
  static DenseAffine from_affine(const Affine& a);
  // The same form as a sliver::Affine: input i as index i + 1, the error as `error_symbol`
  // (which must be above kMaxSymbols and unused in the computation).
  Affine to_affine(NoiseIndex error_symbol) const;

  Interval to_interval() const;  // outward rounded; empty interval for the empty form
  State state() const { return state_; }
  bool is_bounded() const { return state_ == State::bounded; }
  bool is_empty() const { return state_ == State::empty; }
  double center() const { return center_; }
  double error() const { return error_; }
  std::size_t size() const { return n_; }  // 1 + the highest input symbol with a coefficient slot
  double coefficient(std::size_t i) const { return i < n_ ? c_[i] : 0.0; }

 private:
  friend struct DenseAffineOps;
  double center_ = 0.0;
  double error_ = 0.0;
  double lower_ = 0.0, upper_ = 0.0;  // State::interval: the enclosure
  std::uint8_t n_ = 0;                // coefficients at and above n_ are zero
  State state_ = State::bounded;
  std::array<double, kMaxSymbols> c_{};
};

DenseAffine operator-(const DenseAffine& x);
DenseAffine operator+(const DenseAffine& x, const DenseAffine& y);
DenseAffine operator-(const DenseAffine& x, const DenseAffine& y);
DenseAffine operator*(const DenseAffine& x, const DenseAffine& y);
DenseAffine operator/(const DenseAffine& x, const DenseAffine& y);

inline Interval to_interval(const DenseAffine& x) { return x.to_interval(); }
inline bool is_empty(const DenseAffine& x) { return x.is_empty(); }

DenseAffine sqr(const DenseAffine& x);
DenseAffine pow_int(const DenseAffine& x, int n);
DenseAffine sqrt(const DenseAffine& x);
DenseAffine exp(const DenseAffine& x);
DenseAffine log(const DenseAffine& x);
DenseAffine sin(const DenseAffine& x);
DenseAffine cos(const DenseAffine& x);
DenseAffine tan(const DenseAffine& x);
DenseAffine atan(const DenseAffine& x);
DenseAffine tanh(const DenseAffine& x);
DenseAffine sigmoid(const DenseAffine& x);
DenseAffine abs(const DenseAffine& x);
DenseAffine sign(const DenseAffine& x);
DenseAffine min(const DenseAffine& x, const DenseAffine& y);
DenseAffine max(const DenseAffine& x, const DenseAffine& y);
DenseAffine pow(const DenseAffine& x, const DenseAffine& y);
DenseAffine spow(const DenseAffine& x, const DenseAffine& y);
// The tape's internal derivative ops (numerics/tape_scalar.hpp), through their Affine versions.
DenseAffine select(const DenseAffine& c, const DenseAffine& p, const DenseAffine& n);
DenseAffine jump(const DenseAffine& u);
DenseAffine abs_pow(const DenseAffine& x, const DenseAffine& a);

namespace expr {
template <>
struct ScalarTraits<DenseAffine> {
  // Constants carry no input symbol, so one made per workspace is valid for every evaluation.
  static DenseAffine constant(const ConstantInfo& c) { return DenseAffine::from_interval(c.enclosure); }
  static void check_context();
};
}  // namespace expr

}  // namespace sliver
