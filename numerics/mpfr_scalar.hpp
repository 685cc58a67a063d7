// boost::multiprecision::mpfr_float as a Tape scalar: a high-precision point reference (for tests
// and for checking enclosures), not a bound (every operation rounds to nearest).
//
// Precision: values are made at mpfr_float's default precision. MpfrPrecision sets it for a scope
// (default kDefaultMpfrBits = 256 bits; Boost counts decimal digits, so the working precision is
// the smallest digit count giving at least that many bits, e.g. 257 bits for 256). In Boost 1.74 the
// default precision is process-wide, not per thread: do not change it while other threads evaluate.
// A Workspace<mpfr_float> remakes its constants when the default precision changes.
// Semantics of the functions below are those of numerics/tape_scalar.hpp (NaN outside a domain,
// spow(0, a) = 0, abs_pow(0, a < 0) = +inf, jump(0) = NaN, select at c = 0 the mean of p and n).
#pragma once

#include <mpfr.h>

#include <boost/multiprecision/mpfr.hpp>
#include <vector>

#include "numerics/tape.hpp"

namespace sliver {

using MpfrFloat = boost::multiprecision::mpfr_float;

constexpr unsigned kDefaultMpfrBits = 256;

// RAII: sets mpfr_float's default precision to at least `bits` and restores the previous one.
class MpfrPrecision {
 public:
  explicit MpfrPrecision(unsigned bits = kDefaultMpfrBits);
  ~MpfrPrecision();
  MpfrPrecision(const MpfrPrecision&) = delete;
  MpfrPrecision& operator=(const MpfrPrecision&) = delete;

 private:
  unsigned saved_digits10_;
};

namespace mpfr_scalar {

MpfrFloat sqr(const MpfrFloat& x);
MpfrFloat sign(const MpfrFloat& x);
MpfrFloat sigmoid(const MpfrFloat& x);
MpfrFloat min(const MpfrFloat& a, const MpfrFloat& b);
MpfrFloat max(const MpfrFloat& a, const MpfrFloat& b);
MpfrFloat pow(const MpfrFloat& x, const MpfrFloat& y);
MpfrFloat pow_int(const MpfrFloat& x, int n);
MpfrFloat spow(const MpfrFloat& x, const MpfrFloat& a);
MpfrFloat abs_pow(const MpfrFloat& x, const MpfrFloat& a);
MpfrFloat select(const MpfrFloat& c, const MpfrFloat& p, const MpfrFloat& n);
MpfrFloat jump(const MpfrFloat& u);

}  // namespace mpfr_scalar

namespace expr {

template <>
struct ScalarTraits<MpfrFloat> {
  // The decimal (or hex) text rounded to nearest at the current default precision; pi likewise.
  static MpfrFloat constant(const ConstantInfo& c);
  static unsigned long context_key() { return MpfrFloat::default_precision(); }
};

// Evaluates all outputs at an exact double point with `bits` of precision (an MpfrPrecision scope).
std::vector<MpfrFloat> evaluate_mpfr(const Tape& tape, const std::vector<double>& point, unsigned bits = kDefaultMpfrBits);

}  // namespace expr
}  // namespace sliver
