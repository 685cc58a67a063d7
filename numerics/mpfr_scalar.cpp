#include "numerics/mpfr_scalar.hpp"

#include <limits>

namespace sliver {

namespace {
unsigned digits10_for_bits(unsigned bits) {
  unsigned d = bits * 301u / 1000u;
  while (boost::multiprecision::detail::digits10_2_2(d) < bits) ++d;
  return d == 0 ? 1 : d;
}
MpfrFloat nan_value() {
  MpfrFloat r;
  mpfr_set_nan(r.backend().data());
  return r;
}
}  // namespace

MpfrPrecision::MpfrPrecision(unsigned bits) : saved_digits10_(MpfrFloat::default_precision()) {
  MpfrFloat::default_precision(digits10_for_bits(bits));
}
MpfrPrecision::~MpfrPrecision() { MpfrFloat::default_precision(saved_digits10_); }

namespace mpfr_scalar {

MpfrFloat sqr(const MpfrFloat& x) {
  MpfrFloat r = x * x;
  return r;
}

MpfrFloat sign(const MpfrFloat& x) {
  if (isnan(x)) return x;
  return MpfrFloat(x > 0 ? 1 : (x < 0 ? -1 : 0));
}

MpfrFloat sigmoid(const MpfrFloat& x) {
  MpfrFloat r = 1 / (1 + exp(-x));
  return r;
}

MpfrFloat min(const MpfrFloat& a, const MpfrFloat& b) {
  if (isnan(a) || isnan(b)) return nan_value();
  return a < b ? a : b;
}

MpfrFloat max(const MpfrFloat& a, const MpfrFloat& b) {
  if (isnan(a) || isnan(b)) return nan_value();
  return a > b ? a : b;
}

MpfrFloat pow(const MpfrFloat& x, const MpfrFloat& y) {
  if (x > 0) {
    MpfrFloat r = boost::multiprecision::pow(x, y);
    return r;
  }
  if (x == 0 && y > 0) return MpfrFloat(0);
  return nan_value();
}

// mpfr_pow_si(NaN or inf, 0) is 1; here NaN stays undefined, and so does an infinity (at 256 bits it
// comes from a pole such as log(0), not from overflow).
MpfrFloat pow_int(const MpfrFloat& x, int n) {
  if ((n < 0 && x == 0) || isnan(x) || (n == 0 && isinf(x))) return nan_value();
  MpfrFloat r;
  mpfr_pow_si(r.backend().data(), x.backend().data(), n, MPFR_RNDN);
  return r;
}

MpfrFloat abs_pow(const MpfrFloat& x, const MpfrFloat& a) {
  if (isnan(x) || isnan(a) || (a == 0 && isinf(x))) return nan_value();
  MpfrFloat r;
  MpfrFloat m = abs(x);
  mpfr_pow(r.backend().data(), m.backend().data(), a.backend().data(), MPFR_RNDN);  // 0^(a<0) = +inf
  return r;
}

MpfrFloat spow(const MpfrFloat& x, const MpfrFloat& a) {
  if (isnan(x) || isnan(a)) return nan_value();
  if (x == 0) return MpfrFloat(0);
  MpfrFloat r = abs_pow(x, a);
  if (x < 0) r = -r;
  return r;
}

MpfrFloat select(const MpfrFloat& c, const MpfrFloat& p, const MpfrFloat& n) {
  if (c > 0) return p;
  if (c < 0) return n;
  if (c == 0) {
    MpfrFloat r = (p + n) / 2;
    return r;
  }
  return c;  // NaN
}

MpfrFloat jump(const MpfrFloat& u) {
  if (isnan(u) || u == 0) return nan_value();
  return MpfrFloat(0);
}

}  // namespace mpfr_scalar

namespace expr {

MpfrFloat ScalarTraits<MpfrFloat>::constant(const ConstantInfo& c) {
  MpfrFloat r;
  if (c.is_pi) {
    mpfr_const_pi(r.backend().data(), MPFR_RNDN);
    if (c.text[0] == '-') mpfr_neg(r.backend().data(), r.backend().data(), MPFR_RNDN);
  } else {
    // Base 0: decimal, or hexadecimal with a 0x prefix.
    mpfr_set_str(r.backend().data(), c.text.c_str(), 0, MPFR_RNDN);
  }
  return r;
}

std::vector<MpfrFloat> evaluate_mpfr(const Tape& tape, const std::vector<double>& point, unsigned bits) {
  MpfrPrecision precision(bits);
  std::vector<MpfrFloat> in(point.size());
  for (std::size_t i = 0; i < point.size(); ++i) mpfr_set_d(in[i].backend().data(), point[i], MPFR_RNDN);  // exact
  return tape.evaluate<MpfrFloat>(in);
}

}  // namespace expr
}  // namespace sliver
