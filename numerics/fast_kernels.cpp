// Rigorous fast elementary-function enclosures (see fast_kernels.hpp for the contract).
//
// Conventions inside this file:
//  * All kernel arithmetic runs with the SSE rounding mode upward. A lower bound v is carried as
//    its negation nlo = -v, so that every rounding step is an upward one: -(a + b) <= nlo_a + nlo_b
//    rounded up, and so on. No operation ever rounds "the wrong way"; there is no down mode at all.
//  * Iv {nlo, up} is the interval [-nlo, up]. Dd {h, l} is the real set h + l (h a double, l an Iv):
//    a double-double whose low part is an enclosure, so the exactness of Fast2Sum and of the FMA
//    remainders is never assumed, only bracketed.
//  * Constants and tables are enclosures computed once with MPFR (256 bits, directed rounding).
//  * A kernel that cannot prove a tight result (argument outside its domain) returns NaN and the
//    public wrapper answers with the MPFR kernel instead, after leaving the upward-rounding scope.
#include "numerics/fast_kernels.hpp"

#include <mpfr.h>

#include <cfenv>
#include <cmath>
#include <algorithm>
#include <cstdint>
#include <limits>

#include "numerics/mpfr_kernels.hpp"
#include "numerics/rounding.hpp"

#if defined(__x86_64__) || defined(__i386__)
#include <xmmintrin.h>
#define SLIVER_FAST_KERNELS_X86 1
#else
#define SLIVER_FAST_KERNELS_X86 0
#endif

#ifdef __FAST_MATH__
#error "sliver's interval kernels must not be compiled with -ffast-math"
#endif

namespace sliver::fast_kernels {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// ---------------------------------------------------------------------------------------------
// Tables (built once with MPFR; every entry is an enclosure of the real constant it stands for).
// ---------------------------------------------------------------------------------------------

struct Coef {
  double up;   // upper bound of the coefficient
  double nlo;  // minus a lower bound
};

struct ExpEntry {
  double th;      // 2^(j/128) rounded to nearest
  double tl_up;   // upper bound of (2^(j/128) - th) * (1 + q) over |q| <= 0.0031
  double tl_nlo;  // minus a lower bound of the same
  double pad;
};

struct LogEntry {
  double c;       // 8-bit approximation of 1/m on the index's subinterval (1, 0.5 at the ends)
  double fh;      // -log(c) (minus ln 2 on the upper half) rounded to a multiple of 2^-42
  double fl_up;   // upper bound of the rest
  double fl_nlo;  // minus a lower bound of the rest
};

struct DdEntry {
  double h;
  double l_up;
  double l_nlo;
  double pad;
};

// Reduced ranges the polynomial remainders are proven on (checked at run time before use).
constexpr double kExpRmax = 0.003;       // |x - n ln2/128| <= ln2/256 (1 + 2^-30) < 0.003
constexpr double kLogRmax = 0.0079;      // |m c - 1| < 2^-7 by the table construction
constexpr double kTrigRmax = 0.79;       // |x - k pi/2| <= pi/4 (1 + 2^-20) < 0.79
constexpr double kSinhRmax = 0.25;       // tanh via sinh/cosh below this
constexpr int kLogSplit = 53;            // mantissas >= 1 + 53/128 are treated as m/2, exponent + 1
constexpr double kCosLowerOnRange = 0.6875;  // cos(0.79) = 0.7038... >= 11/16

struct Tables {
  // exp: x = n ln2/128 + r, n = 128 k + j.
  double exp_inv_l;        // 128/ln2, any approximation
  double exp_l1;           // ln2/128 rounded to nearest
  Coef exp_l2;             // ln2/128 - exp_l1
  ExpEntry exp_t[128];
  Coef exp_pos[6];         // (e^r - 1)/r = sum c_i r^(i-1) for r = +s
  Coef exp_neg[6];         // the same for r = -s, in powers of s
  // log: x = 2^e m, log x = E ln2 + F_i + log1p(m c_i - 1).
  double ln2_hi;           // ln 2 to 42 bits, so E * ln2_hi is exact
  Coef ln2_lo;             // ln 2 - ln2_hi
  LogEntry log_t[128];
  Coef log_pos[8];         // (log1p(r) - r)/r^2 for r = +s, in powers of s
  Coef log_neg[8];
  // trig: x = k pi/2 + r, pi/2 = c1 + c2 + c3.
  double two_over_pi;
  double pio2_1, pio2_2;
  Coef pio2_3;
  Coef sin_c[9];           // (sin s - s)/s^3 in powers of z = s^2
  Coef cos_c[8];           // (cos s - 1 + z/2)/z^2 in powers of z
  double inv6_up, inv24_up;
  // atan: atan(j/32) and pi/2 - atan(j/32).
  DdEntry atan_a[33];
  DdEntry atan_b[33];
  Coef atan_c[7];          // (atan u - u)/u^3 in powers of z = u^2
  // tanh for small arguments: sinh and cosh.
  Coef sinh_c[7];          // (sinh a - a)/a^3 in powers of z
  Coef cosh_c[6];          // (cosh a - 1 - z/2)/z^2 in powers of z
};

// 256-bit MPFR scratch number.
class Mp {
 public:
  Mp() { mpfr_init2(v, 256); }
  ~Mp() { mpfr_clear(v); }
  Mp(const Mp&) = delete;
  Mp& operator=(const Mp&) = delete;
  mpfr_t v;
};

double get(const Mp& m, mpfr_rnd_t r) { return mpfr_get_d(m.v, r); }

// [num_lo, num_hi] / den * sign, as a Coef (den > 0, num_lo <= num_hi, both >= 0).
Coef quotient(double num_lo, double num_hi, const Mp& den, int sign) {
  Mp q;
  mpfr_set_d(q.v, num_lo, MPFR_RNDN);  // exact
  mpfr_div(q.v, q.v, den.v, MPFR_RNDD);
  const double lo = get(q, MPFR_RNDD);
  mpfr_set_d(q.v, num_hi, MPFR_RNDN);
  mpfr_div(q.v, q.v, den.v, MPFR_RNDU);
  const double hi = get(q, MPFR_RNDU);
  if (sign > 0) return Coef{hi, -lo};
  return Coef{-lo, hi};  // [-hi, -lo]
}

Coef inv_factorial(unsigned n, int sign, double num_lo = 1.0, double num_hi = 1.0) {
  Mp f;
  mpfr_fac_ui(f.v, n, MPFR_RNDN);  // exact for n <= 40 at 256 bits
  return quotient(num_lo, num_hi, f, sign);
}

Coef inv_integer(unsigned n, int sign, double num_lo = 1.0, double num_hi = 1.0) {
  Mp f;
  mpfr_set_ui(f.v, n, MPFR_RNDN);
  return quotient(num_lo, num_hi, f, sign);
}

// A constant enclosed by [lo, hi] (256-bit MPFR) split as h + [l]: h to nearest, l directed.
DdEntry split(const Mp& lo, const Mp& hi) {
  DdEntry e{};
  e.h = get(lo, MPFR_RNDN);
  Mp t;
  mpfr_sub_d(t.v, lo.v, e.h, MPFR_RNDD);
  e.l_nlo = -get(t, MPFR_RNDD);
  mpfr_sub_d(t.v, hi.v, e.h, MPFR_RNDU);
  e.l_up = get(t, MPFR_RNDU);
  return e;
}

Coef enclose_rest(const Mp& lo, const Mp& hi, double h) {
  Mp t;
  mpfr_sub_d(t.v, lo.v, h, MPFR_RNDD);
  const double l = get(t, MPFR_RNDD);
  mpfr_sub_d(t.v, hi.v, h, MPFR_RNDU);
  return Coef{get(t, MPFR_RNDU), -l};
}

void build_exp(Tables& t, const Mp& ln2_lo, const Mp& ln2_hi) {
  Mp a, b;
  mpfr_div_ui(a.v, ln2_lo.v, 128, MPFR_RNDD);  // exact (power of two)
  mpfr_div_ui(b.v, ln2_hi.v, 128, MPFR_RNDU);
  t.exp_l1 = get(a, MPFR_RNDN);
  t.exp_l2 = enclose_rest(a, b, t.exp_l1);
  mpfr_ui_div(a.v, 128, ln2_lo.v, MPFR_RNDN);
  t.exp_inv_l = get(a, MPFR_RNDN);
  for (int j = 0; j < 128; ++j) {
    ExpEntry& e = t.exp_t[j];
    if (j == 0) {
      e = ExpEntry{1.0, 0.0, 0.0, 0.0};
      continue;
    }
    mpfr_set_si(a.v, j, MPFR_RNDN);
    mpfr_div_ui(a.v, a.v, 128, MPFR_RNDN);  // exact
    mpfr_exp2(b.v, a.v, MPFR_RNDU);
    mpfr_exp2(a.v, a.v, MPFR_RNDD);
    e.th = get(a, MPFR_RNDN);
    const Coef rest = enclose_rest(a, b, e.th);  // |rest| <= 2^-53
    const double rest_lo = -rest.nlo, rest_hi = rest.up;
    // (1 + q) lies in [255/256, 257/256] since |q| <= e^0.003 - 1 < 0.0031.
    Mp p;
    mpfr_set_d(p.v, rest_hi, MPFR_RNDN);
    mpfr_mul_d(p.v, p.v, rest_hi >= 0 ? 257.0 / 256.0 : 255.0 / 256.0, MPFR_RNDU);
    e.tl_up = get(p, MPFR_RNDU);
    mpfr_set_d(p.v, rest_lo, MPFR_RNDN);
    mpfr_mul_d(p.v, p.v, rest_lo >= 0 ? 255.0 / 256.0 : 257.0 / 256.0, MPFR_RNDD);
    e.tl_nlo = -get(p, MPFR_RNDD);
    e.pad = 0.0;
  }
  // e^r - 1 = r (1 + r/2 + ... + r^4/120 + c6(xi) r^5), c6(xi) = e^xi/720, |xi| <= 0.003,
  // and e^0.003 < 257/256, e^-0.003 > 255/256.
  for (int sign_index = 0; sign_index < 2; ++sign_index) {
    Coef* c = sign_index == 0 ? t.exp_pos : t.exp_neg;
    for (int m = 0; m < 6; ++m) {
      const unsigned i = static_cast<unsigned>(m + 1);  // power of r
      const int sign = (sign_index == 1 && (i % 2 == 1)) ? -1 : 1;
      c[m] = m < 5 ? inv_factorial(i, sign) : inv_factorial(i, sign, 255.0 / 256.0, 257.0 / 256.0);
    }
  }
}

void build_log(Tables& t, const Mp& ln2_lo, const Mp& ln2_hi) {
  {
    mpfr_t h42;
    mpfr_init2(h42, 42);
    mpfr_set(h42, ln2_lo.v, MPFR_RNDN);
    t.ln2_hi = mpfr_get_d(h42, MPFR_RNDN);  // exact: 42 bits
    mpfr_clear(h42);
  }
  t.ln2_lo = enclose_rest(ln2_lo, ln2_hi, t.ln2_hi);
  for (int i = 0; i < 128; ++i) {
    LogEntry& e = t.log_t[i];
    const bool shifted = i >= kLogSplit;
    if (i == 0 || i == 127) {
      // c = 1 and c = 1/2: F is exactly 0 and r = m - 1 or m/2 - 1 is exact.
      e = LogEntry{i == 0 ? 1.0 : 0.5, 0.0, 0.0, 0.0};
      continue;
    }
    const double mid = 1.0 + (i + 0.5) / 128.0;  // exact
    e.c = std::nearbyint(256.0 / mid) / 256.0;  // 8 significant bits (exact division by 256)
    Mp lo, hi, l2;
    mpfr_set_d(lo.v, e.c, MPFR_RNDN);
    mpfr_log(hi.v, lo.v, MPFR_RNDD);  // hi = -(log c rounded down) >= -log c
    mpfr_neg(hi.v, hi.v, MPFR_RNDN);
    mpfr_log(lo.v, lo.v, MPFR_RNDU);
    mpfr_neg(lo.v, lo.v, MPFR_RNDN);  // lo <= -log c
    if (shifted) {
      mpfr_sub(lo.v, lo.v, ln2_hi.v, MPFR_RNDD);
      mpfr_sub(hi.v, hi.v, ln2_lo.v, MPFR_RNDU);
    }
    mpfr_mul_2si(l2.v, lo.v, 42, MPFR_RNDN);
    mpfr_rint(l2.v, l2.v, MPFR_RNDN);
    mpfr_mul_2si(l2.v, l2.v, -42, MPFR_RNDN);
    e.fh = get(l2, MPFR_RNDN);  // exact: |F| < 1, multiple of 2^-42
    const Coef rest = enclose_rest(lo, hi, e.fh);
    e.fl_up = rest.up;
    e.fl_nlo = rest.nlo;
  }
  // log1p(r) = r + r^2 Q(r), Q = sum_{n=2..8} (-1)^(n+1) r^(n-2)/n + a9(xi) r^7,
  // a9(xi) = 1/(9 (1+xi)^9) in [1/(9 (1+rho)^9), 1/(9 (1-rho)^9)], rho = kLogRmax.
  Mp rem_lo, rem_hi, p;
  mpfr_set_d(p.v, 1.0 + kLogRmax, MPFR_RNDU);  // (1 + rho) rounded up
  mpfr_pow_ui(p.v, p.v, 9, MPFR_RNDU);
  mpfr_mul_ui(p.v, p.v, 9, MPFR_RNDU);
  mpfr_ui_div(rem_lo.v, 1, p.v, MPFR_RNDD);
  mpfr_set_d(p.v, 1.0, MPFR_RNDN);
  mpfr_sub_d(p.v, p.v, kLogRmax, MPFR_RNDD);  // (1 - rho) rounded down
  mpfr_pow_ui(p.v, p.v, 9, MPFR_RNDD);
  mpfr_mul_ui(p.v, p.v, 9, MPFR_RNDD);
  mpfr_ui_div(rem_hi.v, 1, p.v, MPFR_RNDU);
  const Coef rem{get(rem_hi, MPFR_RNDU), -get(rem_lo, MPFR_RNDD)};
  for (int sign_index = 0; sign_index < 2; ++sign_index) {
    Coef* c = sign_index == 0 ? t.log_pos : t.log_neg;
    for (int m = 0; m < 8; ++m) {
      const unsigned n = static_cast<unsigned>(m + 2);  // power of r
      // a_n (sigma)^n with a_n = (-1)^(n+1)/n: for sigma = +1 alternating, for sigma = -1 all -.
      int sign = (n % 2 == 1) ? 1 : -1;
      if (sign_index == 1 && n % 2 == 1) sign = -sign;
      if (m < 7) {
        c[m] = inv_integer(n, sign);
      } else {
        c[m] = sign > 0 ? rem : Coef{rem.nlo, rem.up};  // n = 9 is odd: + for r > 0, - for r < 0
      }
    }
  }
}

void build_trig(Tables& t, const Mp& pi_lo, const Mp& pi_hi) {
  Mp a, b;
  mpfr_ui_div(a.v, 2, pi_lo.v, MPFR_RNDN);
  t.two_over_pi = get(a, MPFR_RNDN);
  mpfr_div_2ui(a.v, pi_lo.v, 1, MPFR_RNDN);  // pi/2 bounds, exact halving
  mpfr_div_2ui(b.v, pi_hi.v, 1, MPFR_RNDN);
  t.pio2_1 = get(a, MPFR_RNDN);
  mpfr_sub_d(a.v, a.v, t.pio2_1, MPFR_RNDD);
  mpfr_sub_d(b.v, b.v, t.pio2_1, MPFR_RNDU);
  t.pio2_2 = get(a, MPFR_RNDN);
  t.pio2_3 = enclose_rest(a, b, t.pio2_2);
  // sin s = s + s^3 P(z), P = sum_{m=0..7} (-1)^(m+1) z^m/(2m+3)! + a(xi) z^8,
  // a(xi) = sin^(19)(xi)/19! = -cos(xi)/19! in -[11/16, 1]/19! for |xi| <= 0.79.
  for (int m = 0; m < 9; ++m) {
    const unsigned n = static_cast<unsigned>(2 * m + 3);
    t.sin_c[m] = m < 8 ? inv_factorial(n, m % 2 == 0 ? -1 : 1) : inv_factorial(19, -1, kCosLowerOnRange, 1.0);
  }
  // cos s = 1 - z/2 + z^2 R(z), R = sum_{m=0..6} (-1)^m z^m/(2m+4)! + b(xi) z^7,
  // b(xi) = cos^(18)(xi)/18! = -cos(xi)/18! in -[11/16, 1]/18!.
  for (int m = 0; m < 8; ++m) {
    const unsigned n = static_cast<unsigned>(2 * m + 4);
    t.cos_c[m] = m < 7 ? inv_factorial(n, m % 2 == 0 ? 1 : -1) : inv_factorial(18, -1, kCosLowerOnRange, 1.0);
  }
  t.inv6_up = inv_integer(6, 1).up;
  t.inv24_up = inv_integer(24, 1).up;
}

void build_atan(Tables& t, const Mp& pi_lo, const Mp& pi_hi) {
  for (int j = 0; j <= 32; ++j) {
    Mp c, lo, hi;
    mpfr_set_si(c.v, j, MPFR_RNDN);
    mpfr_div_ui(c.v, c.v, 32, MPFR_RNDN);  // exact
    mpfr_atan(lo.v, c.v, MPFR_RNDD);
    mpfr_atan(hi.v, c.v, MPFR_RNDU);
    t.atan_a[j] = split(lo, hi);
    Mp blo, bhi;
    mpfr_div_2ui(blo.v, pi_lo.v, 1, MPFR_RNDN);
    mpfr_sub(blo.v, blo.v, hi.v, MPFR_RNDD);
    mpfr_div_2ui(bhi.v, pi_hi.v, 1, MPFR_RNDN);
    mpfr_sub(bhi.v, bhi.v, lo.v, MPFR_RNDU);
    t.atan_b[j] = split(blo, bhi);
  }
  t.atan_a[0] = DdEntry{0.0, 0.0, 0.0, 0.0};
  // atan u = u + u^3 P(z), P = sum_{m=0..5} (-1)^(m+1) z^m/(2m+3) + rest: for 0 <= u <= 1 the
  // series alternates with decreasing terms, so the rest is -theta u^15/15 with theta in [0, 1].
  for (int m = 0; m < 7; ++m) {
    const unsigned n = static_cast<unsigned>(2 * m + 3);
    t.atan_c[m] = m < 6 ? inv_integer(n, m % 2 == 0 ? -1 : 1) : inv_integer(15, -1, 0.0, 1.0);
  }
}

void build_hyperbolic(Tables& t) {
  // sinh a = a + a^3 S(z), S = sum_{m=0..5} z^m/(2m+3)! + cosh(xi)/15! z^6;
  // cosh a = 1 + z/2 + z^2 C(z), C = sum_{m=0..4} z^m/(2m+4)! + cosh(xi)/14! z^5;
  // cosh(xi) in [1, 17/16] for |xi| <= 0.25 (cosh 0.25 = 1.0314...).
  for (int m = 0; m < 7; ++m) {
    const unsigned n = static_cast<unsigned>(2 * m + 3);
    t.sinh_c[m] = m < 6 ? inv_factorial(n, 1) : inv_factorial(15, 1, 1.0, 17.0 / 16.0);
  }
  for (int m = 0; m < 6; ++m) {
    const unsigned n = static_cast<unsigned>(2 * m + 4);
    t.cosh_c[m] = m < 5 ? inv_factorial(n, 1) : inv_factorial(14, 1, 1.0, 17.0 / 16.0);
  }
}

Tables* build_tables() {
  NearestRounding nearest;  // MPFR's double conversions and std::nearbyint above assume it
  auto* t = new Tables{};
  Mp ln2_lo, ln2_hi, pi_lo, pi_hi;
  mpfr_const_log2(ln2_lo.v, MPFR_RNDD);
  mpfr_const_log2(ln2_hi.v, MPFR_RNDU);
  mpfr_const_pi(pi_lo.v, MPFR_RNDD);
  mpfr_const_pi(pi_hi.v, MPFR_RNDU);
  build_exp(*t, ln2_lo, ln2_hi);
  build_log(*t, ln2_lo, ln2_hi);
  build_trig(*t, pi_lo, pi_hi);
  build_atan(*t, pi_lo, pi_hi);
  build_hyperbolic(*t);
  return t;
}

const Tables& tables() {
  static const Tables* const t = build_tables();  // never freed: usable during static destruction
  return *t;
}

bool cpu_ok() {
#if SLIVER_FAST_KERNELS_X86
  static const bool ok = [] {
    __builtin_cpu_init();
    return __builtin_cpu_supports("fma") != 0;
  }();
  return ok;
#elif defined(__aarch64__)
  return true;  // FMA is part of the base ISA
#else
  return false;
#endif
}

// Upward rounding for this thread's SSE unit for the scope's lifetime (no change when already so).
// Only the SSE control word matters: every double operation below is an SSE instruction.
class UpwardScope {
 public:
#if SLIVER_FAST_KERNELS_X86
  UpwardScope() : saved_(_mm_getcsr()) {
    // Rounding control upward (bits 13-14 = 10), no flush-to-zero (bit 15), no denormals-are-zero
    // (bit 6): directed rounding is only an enclosure with gradual underflow.
    const unsigned want = (saved_ & ~0xE040u) | 0x4000u;
    changed_ = want != saved_;
    if (changed_) _mm_setcsr(want);
  }
  ~UpwardScope() {
    if (changed_) _mm_setcsr(saved_);
  }

 private:
  unsigned saved_;
  bool changed_;
#else
  UpwardScope() : saved_(std::fegetround()) {
    if (saved_ != FE_UPWARD) std::fesetround(FE_UPWARD);
  }
  ~UpwardScope() {
    if (saved_ != FE_UPWARD) std::fesetround(saved_);
  }

 private:
  int saved_;
#endif
 public:
  UpwardScope(const UpwardScope&) = delete;
  UpwardScope& operator=(const UpwardScope&) = delete;
};

struct TrigPoint {
  double lower, upper;
  std::int64_t k;  // x = k pi/2 + r
  bool r_positive;  // r > 0 proven
  bool r_negative;  // r < 0 proven
};

}  // namespace

// =============================================================================================
// Kernels: compiled for FMA; they assume upward rounding (the wrappers below establish it).
// =============================================================================================
#if SLIVER_FAST_KERNELS_X86
#pragma GCC push_options
#pragma GCC target("fma")
#endif

namespace {

#define SLIVER_INLINE [[gnu::always_inline]] inline

// Hides a value from the optimizer, so that no algebraic rewrite (valid only when rounding to
// nearest) can move a negation across a rounded operation.
SLIVER_INLINE double opaque(double v) {
#if SLIVER_FAST_KERNELS_X86
  __asm__("" : "+x"(v));
#elif defined(__aarch64__)
  __asm__("" : "+w"(v));
#else
  __asm__("" : "+m"(v));
#endif
  return v;
}

// Negation of a computed (rounded) value: -v exactly, with no chance for the compiler to fold the
// sign into the operation that produced v (which would change its rounding).
SLIVER_INLINE double neg(double v) { return -opaque(v); }

SLIVER_INLINE double fma_up(double a, double b, double c) { return __builtin_fma(a, b, c); }
SLIVER_INLINE double abs_of(double v) { return __builtin_fabs(v); }
SLIVER_INLINE double max_of(double a, double b) { return a > b ? a : b; }
SLIVER_INLINE std::uint64_t bits_of(double v) { return __builtin_bit_cast(std::uint64_t, v); }
SLIVER_INLINE double from_bits(std::uint64_t b) { return __builtin_bit_cast(double, b); }

// [-nlo, up].
struct Iv {
  double nlo;
  double up;
};

SLIVER_INLINE Iv iv_point(double v) { return Iv{-v, v}; }
SLIVER_INLINE Iv iv_zero() { return Iv{0.0, 0.0}; }
SLIVER_INLINE Iv iv_of(const Coef& c) { return Iv{c.nlo, c.up}; }
SLIVER_INLINE Iv operator+(const Iv& a, const Iv& b) { return Iv{a.nlo + b.nlo, a.up + b.up}; }
SLIVER_INLINE Iv operator-(const Iv& a, const Iv& b) { return Iv{a.nlo + b.up, a.up + b.nlo}; }
SLIVER_INLINE Iv operator-(const Iv& a) { return Iv{a.up, a.nlo}; }
SLIVER_INLINE Iv iv_add_point(const Iv& a, double p) { return Iv{a.nlo - p, a.up + p}; }

// p * a for a double p.
SLIVER_INLINE Iv mul_point(double p, const Iv& a) {
  if (p >= 0) return Iv{p * a.nlo, p * a.up};
  const double q = neg(p);
  return Iv{q * a.up, q * a.nlo};
}

// a * b for b >= 0 (b's lower bound -b.nlo >= 0).
SLIVER_INLINE Iv mul_nonneg(const Iv& a, const Iv& b) {
  const double b_lo = neg(b.nlo);
  const double up = a.up * (a.up >= 0 ? b.up : b_lo);
  const double nlo = a.nlo * (a.nlo <= 0 ? b_lo : b.up);
  return Iv{nlo, up};
}

// a / b for b > 0 (b's lower bound -b.nlo > 0).
SLIVER_INLINE Iv div_pos(const Iv& a, const Iv& b) {
  const double b_lo = neg(b.nlo);
  const double up = a.up / (a.up >= 0 ? b_lo : b.up);
  const double nlo = a.nlo / (a.nlo <= 0 ? b.up : b_lo);
  return Iv{nlo, up};
}

// h + l.
struct Dd {
  double h;
  Iv l;
};

SLIVER_INLINE Dd dd_point(double v) { return Dd{v, iv_zero()}; }
SLIVER_INLINE Dd operator-(const Dd& a) { return Dd{neg(a.h), -a.l}; }

// a + b = s + e: s rounded, e enclosed. With |A| >= |B|, s - A is exact in any rounding to a
// neighbour (Sterbenz-type lemma), and then e = B - (s - A); both steps are bracketed anyway.
SLIVER_INLINE Dd two_sum(double a, double b) {
  const bool a_big = abs_of(a) >= abs_of(b);
  const double big = a_big ? a : b, small = a_big ? b : a;
  const double s = big + small;
  const double z_up = s - big;   // >= s - big
  const double z_nlo = big - s;  // >= -(s - big)
  return Dd{s, Iv{z_up - small, small + z_nlo}};
}

SLIVER_INLINE Dd operator+(const Dd& a, const Dd& b) {
  const Dd s = two_sum(a.h, b.h);
  return Dd{s.h, s.l + a.l + b.l};
}

// a / b for b > 0: q = a.h / b.h rounded, then (a - q b) / b enclosed; a.h - q b.h is the FMA
// remainder (exact in theory, bracketed here).
SLIVER_INLINE Dd dd_div(const Dd& a, const Dd& b) {
  const double q = a.h / b.h;
  const Iv rho{fma_up(q, b.h, neg(a.h)), fma_up(neg(q), b.h, a.h)};
  const Iv num = rho + a.l - mul_point(q, b.l);
  const Iv den = iv_add_point(b.l, b.h);
  return Dd{q, div_pos(num, den)};
}

// Lower bound > 0 for h + l?
SLIVER_INLINE bool dd_positive(const Dd& a) { return (a.l.nlo - a.h) < 0; }

SLIVER_INLINE Bounds dd_bounds(const Dd& a) {
  const double up = a.h + a.l.up;
  const double nlo = a.l.nlo - a.h;
  return Bounds{neg(nlo), up};
}

// Horner at a point s >= 0 with interval coefficients: the upper chain only needs upper bounds and
// the lower chain (carried negated) only lower bounds, since s * y is nondecreasing in y.
template <int N>
SLIVER_INLINE double horner_up(const Coef* c, double s) {
  double y = c[N - 1].up;
  for (int i = N - 2; i >= 0; --i) y = fma_up(s, y, c[i].up);
  return y;
}
template <int N>
SLIVER_INLINE double horner_nlo(const Coef* c, double s) {
  double y = c[N - 1].nlo;
  for (int i = N - 2; i >= 0; --i) y = fma_up(s, y, c[i].nlo);
  return y;
}

// Horner over an interval z >= 0: each step picks the end of z that maximizes (minimizes) z * y.
template <int N>
SLIVER_INLINE Iv horner_iv(const Coef* c, const Iv& z) {
  const double zu = z.up, zl = neg(z.nlo);
  double yu = c[N - 1].up, yn = c[N - 1].nlo;
  for (int i = N - 2; i >= 0; --i) {
    yu = fma_up(yu >= 0 ? zu : zl, yu, c[i].up);
    yn = fma_up(yn <= 0 ? zl : zu, yn, c[i].nlo);
  }
  return Iv{yn, yu};
}

// s^2 for s >= 0.
SLIVER_INLINE Iv square_of(double s) { return Iv{neg(s) * s, s * s}; }

// ------------------------------------------------------------------------------------ exp ---
// x = n ln2/128 + r, n = 128 k + j, |r| <= 0.003:
// e^x = 2^k (th + tl)(1 + q), q = e^r - 1 = r Y(r), = 2^k (th + [th q + tl (1 + q)]).
// Domain: 0 < |x| <= 708 (so 2^k th is normal). The upper bound uses r's upper bound, the lower
// bound r's lower bound (e^r is increasing).
struct ExpParts {
  double th;
  double scale;  // 2^k
  Iv s;          // th q + tl (1 + q)
  bool ok;
};

template <bool kLower, bool kUpper>
SLIVER_INLINE ExpParts exp_parts(const Tables& T, double x) {
  const double y = x * T.exp_inv_l;
  const double kd = opaque(opaque(opaque(y - 0.5) + 0x1.8p52) - 0x1.8p52);  // ceil(y - 1/2)
  const std::int64_t n = static_cast<std::int64_t>(kd);
  const int j = static_cast<int>(n & 127);
  const std::int64_t k = n >> 7;
  const ExpEntry& E = T.exp_t[j];
  ExpParts p{E.th, from_bits(static_cast<std::uint64_t>(k + 1023) << 52), Iv{0.0, 0.0}, true};
  if constexpr (kUpper) {
    // r <= (x - n l1) - n l2: the first step rounded up, the second with l2's bound chosen by n's sign.
    const double t1 = fma_up(-kd, T.exp_l1, x);
    const double r = fma_up(-kd, kd >= 0 ? -T.exp_l2.nlo : T.exp_l2.up, t1);
    const double s = abs_of(r);
    const Coef* c = r >= 0 ? T.exp_pos : T.exp_neg;
    const double q = s * horner_up<6>(c, s);
    p.s.up = fma_up(E.th, q, E.tl_up);
    p.ok = p.ok && s <= kExpRmax;
  }
  if constexpr (kLower) {
    // -r <= (n l1 - x) + n l2, rounded up.
    const double nt1 = fma_up(kd, T.exp_l1, -x);
    const double nr = fma_up(kd, kd >= 0 ? T.exp_l2.up : -T.exp_l2.nlo, nt1);
    const double r = neg(nr);
    const double s = abs_of(r);
    const Coef* c = r >= 0 ? T.exp_pos : T.exp_neg;
    const double nq = s * horner_nlo<6>(c, s);  // >= -q
    p.s.nlo = fma_up(E.th, nq, E.tl_nlo);
    p.ok = p.ok && s <= kExpRmax;
  }
  return p;
}

SLIVER_INLINE bool exp_domain(double x) { return abs_of(x) <= 708.0 && x != 0; }

double exp_upper(const Tables& T, double x) {
  if (x == 0) return 1.0;
  if (!exp_domain(x)) return kNaN;
  const ExpParts p = exp_parts<false, true>(T, x);
  if (!p.ok) return kNaN;
  return (p.th + p.s.up) * p.scale;  // scaling by 2^k is exact here (normal result)
}

double exp_lower(const Tables& T, double x) {
  if (x == 0) return 1.0;
  if (!exp_domain(x)) return kNaN;
  const ExpParts p = exp_parts<true, false>(T, x);
  if (!p.ok) return kNaN;
  return neg((p.s.nlo - p.th) * p.scale);
}

// e^x as a Dd (2^k th exact), for |x| <= 708.
SLIVER_INLINE bool exp_dd(const Tables& T, double x, Dd& out) {
  if (x == 0) {
    out = dd_point(1.0);
    return true;
  }
  if (!exp_domain(x)) return false;
  const ExpParts p = exp_parts<true, true>(T, x);
  out = Dd{p.th * p.scale, Iv{p.s.nlo * p.scale, p.s.up * p.scale}};
  return p.ok;
}

// ------------------------------------------------------------------------------------ log ---
// x = 2^e m, m in [1, 2); index i = top 7 fraction bits; c = c_i, r = m c - 1 (|r| < 2^-7, exact
// in theory: c has 8 bits); log x = E ln2 + F_i + log1p(r), E = e (+1 on the upper half).
// H = E ln2_hi + fh is exact (both multiples of 2^-42, |H| < 2^10); the rest is small.
SLIVER_INLINE bool log_domain(double x) { return x >= 0x1p-1022 && x <= 0x1.fffffffffffffp1023; }

struct LogSetup {
  double m;
  const LogEntry* e;
  double E;
};

SLIVER_INLINE LogSetup log_setup(const Tables& T, double x) {
  const std::uint64_t b = bits_of(x);
  const int expo = static_cast<int>(b >> 52) - 1023;
  const int i = static_cast<int>((b >> 45) & 127);
  const double m = from_bits((b & 0x000fffffffffffffULL) | 0x3ff0000000000000ULL);
  return LogSetup{m, &T.log_t[i], static_cast<double>(expo + (i >= kLogSplit ? 1 : 0))};
}

double log_upper(const Tables& T, double x) {
  if (!log_domain(x)) return kNaN;
  const LogSetup L = log_setup(T, x);
  const double r = fma_up(L.m, L.e->c, -1.0);
  const double s = abs_of(r);
  if (!(s <= kLogRmax)) return kNaN;
  const Coef* c = r >= 0 ? T.log_pos : T.log_neg;
  const double Q = horner_up<8>(c, s);
  const double z = Q >= 0 ? s * s : neg(neg(s) * s);  // s^2 rounded so that z Q is maximal
  const double C = fma_up(L.E, L.E >= 0 ? T.ln2_lo.up : -T.ln2_lo.nlo, L.e->fl_up);
  const double corr = fma_up(z, Q, C);
  const double S = r + corr;
  const double H = fma_up(L.E, T.ln2_hi, L.e->fh);
  return H + S;
}

double log_lower(const Tables& T, double x) {
  if (!log_domain(x)) return kNaN;
  const LogSetup L = log_setup(T, x);
  const double nr = fma_up(-L.m, L.e->c, 1.0);  // >= -(m c - 1)
  const double r = neg(nr);
  const double s = abs_of(r);
  if (!(s <= kLogRmax)) return kNaN;
  const Coef* c = r >= 0 ? T.log_pos : T.log_neg;
  const double nQ = horner_nlo<8>(c, s);            // >= -Q
  const double z = nQ >= 0 ? s * s : neg(neg(s) * s);  // maximizes z (-Q)
  // -(E ln2_lo + fl) <= E (-ln2_lo bound chosen by E's sign) + fl_nlo
  const double nC = fma_up(L.E, L.E >= 0 ? T.ln2_lo.nlo : -T.ln2_lo.up, L.e->fl_nlo);
  const double ncorr = fma_up(z, nQ, nC);
  const double nS = nr + ncorr;
  const double nH = fma_up(-L.E, T.ln2_hi, -L.e->fh);
  return neg(nH + nS);
}

// ------------------------------------------------------------------------------------ trig ---
// x = k pi/2 + r with r = rh + d (rh a double, d a tiny enclosure), |r| <= 0.79.
// t1 = x - k c1 (exact in theory: a multiple of 2^-53 below 1 in magnitude), k c2 = ph + pe (FMA
// product error), t1 - ph = s + e (Fast2Sum), d = e + (t1 - t1_up) - pe - k c3.
struct Reduced {
  double rh;
  Iv d;
  std::int64_t k;
};

SLIVER_INLINE bool reduce_half_pi(const Tables& T, double x, Reduced& out) {
  const double ax = abs_of(x);
  if (ax <= 0.78) {
    out = Reduced{x, iv_zero(), 0};
    return true;
  }
  if (!(ax <= 0x1p40)) return false;
  const double y = x * T.two_over_pi;
  const double kd = opaque(opaque(opaque(y - 0.5) + 0x1.8p52) - 0x1.8p52);
  const Iv t1{fma_up(kd, T.pio2_1, -x), fma_up(-kd, T.pio2_1, x)};
  const double ph = kd * T.pio2_2;
  const Iv pe{fma_up(-kd, T.pio2_2, ph), fma_up(kd, T.pio2_2, -ph)};
  const Dd a = two_sum(t1.up, neg(ph));
  const Iv dt1{t1.up + t1.nlo, 0.0};  // t1 - t1.up in [-(t1.up + t1.nlo), 0]
  const Iv kc3 = mul_point(kd, iv_of(T.pio2_3));
  out = Reduced{a.h, a.l + dt1 - pe - kc3, static_cast<std::int64_t>(kd)};
  return true;
}

// cos(xi) over |xi| in [xmin, xmax] (0 <= xmin, xmax <= 0.79): [1 - xmax^2/2, 1 - xmin^2/2 + xmax^4/24].
SLIVER_INLINE Iv cos_between(const Tables& T, double xmin, double xmax) {
  const double xmax2 = xmax * xmax;
  const double nxmin2 = neg(xmin) * xmin;  // >= -xmin^2
  const double up = fma_up(xmax2 * xmax2, T.inv24_up, fma_up(0.5, nxmin2, 1.0));
  const double nlo = fma_up(0.5, xmax2, -1.0);
  return Iv{nlo, up};
}

// sin(xi) over xi in [xmin, xmax] (0 <= xmin, xmax <= 0.79): [xmin (1 - xmin^2/6), xmax].
SLIVER_INLINE Iv sin_between(const Tables& T, double xmin, double xmax) {
  const double c_n = fma_up(xmin * xmin, T.inv6_up, -1.0);  // >= -(1 - xmin^2/6)
  return Iv{xmin * c_n, xmax};
}

// sin(s + d) for s > 0, |d| <= 2^-10 s, s + |d| <= 0.79, as s + [s^3 P(z) + d cos(xi)].
SLIVER_INLINE Dd sin_reduced(const Tables& T, double s, const Iv& d, double xmin, double xmax) {
  const Iv z = square_of(s);
  const Iv P = horner_iv<9>(T.sin_c, z);
  const Iv s3 = mul_point(s, z);
  const Iv corr = mul_nonneg(P, s3);
  const Iv t = mul_nonneg(d, cos_between(T, xmin, xmax));
  return Dd{s, corr + t};
}

// cos(s + d), same conditions, as w + [e_w - zl/2 + z^2 R(z) - d sin(xi)] where s^2 = zh + zl and
// w + e_w = 1 - zh/2.
SLIVER_INLINE Dd cos_reduced(const Tables& T, double s, const Iv& d, double xmin, double xmax) {
  const double zh = s * s;
  const Iv zl{fma_up(neg(s), s, zh), fma_up(s, s, neg(zh))};
  const Iv z = iv_add_point(zl, zh);
  const Iv half{(-0.5) * zh, 0.5 * zh};  // zh/2 (exact in theory)
  const double w = 1.0 - half.up;
  const Iv one_minus_w{w - 1.0, 1.0 - w};
  const Iv e_w = one_minus_w - half;
  const Iv R = horner_iv<8>(T.cos_c, z);
  const Iv z2 = mul_nonneg(z, z);
  const Iv zzR = mul_nonneg(R, z2);
  const Iv t = mul_nonneg(-d, sin_between(T, xmin, xmax));
  return Dd{w, e_w + mul_point(-0.5, zl) + zzR + t};
}

// The reduced argument made ready: sigma = sign(rh), s = |rh|, d' = sigma d, and the range of
// |xi| for the mean-value terms. false when the reduction cannot give a tight result.
struct TrigArg {
  double s;
  Iv d;
  double xmin, xmax;
  bool negative;
};

SLIVER_INLINE bool trig_arg(const Reduced& R, TrigArg& a) {
  a.negative = R.rh < 0;
  a.s = abs_of(R.rh);
  a.d = a.negative ? -R.d : R.d;
  const double dm = max_of(a.d.nlo, a.d.up);  // >= |d|
  if (!(a.s > 0 && dm <= a.s * 0x1p-10)) return false;
  a.xmax = a.s + dm;
  a.xmin = neg(dm - a.s);  // <= s - dm, and > 0
  return a.xmax <= kTrigRmax;
}

SLIVER_INLINE double next_toward_zero(double v) {  // v != 0 finite
  return from_bits(bits_of(v) - 1);
}
SLIVER_INLINE double next_away_from_zero(double v) {  // v finite, not the largest
  return from_bits(bits_of(v) + 1);
}

// Enclosure of sin (is_cos false) or cos at x with the quadrant information.
bool trig_point(const Tables& T, bool is_cos, double x, TrigPoint& p) {
  const double ax = abs_of(x);
  if (ax < 0x1p-27) {
    // sin x in (x - x^3/6, x) and cos x in (1 - x^2/2, 1], with x^3/6 < ulp(x)/2, x^2/2 < 2^-54.
    p.k = 0;
    p.r_positive = x > 0;
    p.r_negative = x < 0;
    if (is_cos) {
      p.lower = x == 0 ? 1.0 : 0x1.fffffffffffffp-1;
      p.upper = 1.0;
    } else if (x == 0) {
      p.lower = p.upper = 0.0;
    } else if (x > 0) {
      p.lower = next_toward_zero(x);
      p.upper = x;
    } else {
      p.lower = x;
      p.upper = next_toward_zero(x);
    }
    return true;
  }
  Reduced R;
  TrigArg a;
  if (!reduce_half_pi(T, x, R) || !trig_arg(R, a)) return false;
  // sin(x + is_cos pi/2) = sin(r + q pi/2): q = 0: sin r, 1: cos r, 2: -sin r, 3: -cos r.
  const unsigned q = static_cast<unsigned>(R.k + (is_cos ? 1 : 0)) & 3u;
  const bool use_cos = (q & 1u) != 0;
  bool negate = (q & 2u) != 0;
  Dd v;
  if (use_cos) {
    v = cos_reduced(T, a.s, a.d, a.xmin, a.xmax);
  } else {
    v = sin_reduced(T, a.s, a.d, a.xmin, a.xmax);
    negate = negate != a.negative;  // sin(-u) = -sin(u)
  }
  const Bounds b = dd_bounds(negate ? -v : v);
  p.lower = b.lower;
  p.upper = b.upper;
  p.k = R.k;
  p.r_positive = !a.negative;  // |d| < s: r has rh's sign
  p.r_negative = a.negative;
  return true;
}

// tan x = tan r (k even) or -cot r (k odd), as a quotient of the two reduced Dd values.
bool tan_point(const Tables& T, double x, TrigPoint& p) {
  const double ax = abs_of(x);
  if (ax < 0x1p-27) {
    // tan x in (x, x + x^3/2) and x^3/2 < ulp(x) there.
    p.k = 0;
    p.r_positive = x > 0;
    p.r_negative = x < 0;
    if (x == 0) {
      p.lower = p.upper = 0.0;
    } else if (x > 0) {
      p.lower = x;
      p.upper = next_away_from_zero(x);
    } else {
      p.lower = next_away_from_zero(x);
      p.upper = x;
    }
    return true;
  }
  Reduced R;
  TrigArg a;
  if (!reduce_half_pi(T, x, R) || !trig_arg(R, a)) return false;
  const Dd sv = sin_reduced(T, a.s, a.d, a.xmin, a.xmax);  // sin(|r|), > 0
  const Dd cv = cos_reduced(T, a.s, a.d, a.xmin, a.xmax);  // cos(|r|), > 0.69
  const bool odd = (R.k & 1) != 0;
  const Dd& num = odd ? cv : sv;
  const Dd& den = odd ? sv : cv;
  if (!dd_positive(den)) return false;
  const Dd v = dd_div(num, den);
  // tan(r) = sigma tan|r|; -cot(r) = -sigma cot|r|.
  const bool negate = odd != a.negative;
  const Bounds b = dd_bounds(negate ? -v : v);
  p.lower = b.lower;
  p.upper = b.upper;
  p.k = R.k;
  p.r_positive = !a.negative;
  p.r_negative = a.negative;
  return true;
}

// ------------------------------------------------------------------------------------ atan ---
// atan(u) = u + u^3 P(u^2) for 0 <= u <= 1, as a Dd.
SLIVER_INLINE Dd atan_small(const Tables& T, double u) {
  const Iv z = square_of(u);
  const Iv P = horner_iv<7>(T.atan_c, z);
  return Dd{u, mul_nonneg(P, mul_point(u, z))};
}

// atan at a point t with |t| <= 1.
SLIVER_INLINE Dd atan_point(const Tables& T, double t) {
  if (t >= 0) return atan_small(T, t);
  return -atan_small(T, -t);
}

SLIVER_INLINE double dd_up(const Dd& v) { return v.h + v.l.up; }
SLIVER_INLINE double dd_nlo(const Dd& v) { return v.l.nlo - v.h; }

// atan(a) for a >= 2^-27 finite.
bool atan_positive(const Tables& T, double a, Bounds& out) {
  if (a < 3.0 / 64.0) {
    out = dd_bounds(atan_small(T, a));
    return true;
  }
  Iv t;
  const DdEntry* base;
  bool reflect;
  if (a <= 1.0) {
    // atan a = atan c + atan((a - c)/(1 + a c)), c = j/32, j >= 2.
    const double jd = static_cast<double>(static_cast<int>(a * 32.0 + 0.5));
    const double c = jd * (1.0 / 32.0);
    const Iv num{c - a, a - c};
    const Iv den{fma_up(-a, c, -1.0), fma_up(a, c, 1.0)};
    t = div_pos(num, den);
    base = &T.atan_a[static_cast<int>(jd)];
    reflect = false;
  } else {
    // atan a = pi/2 - atan(1/a) = (pi/2 - atan c) - atan((1 - c a)/(a + c)), c = j/32.
    const int j = static_cast<int>(32.0 / a + 0.5);
    const double c = j * (1.0 / 32.0);
    if (j == 0) {
      const double inv_up = 1.0 / a;
      const double inv_nlo = (-1.0) / a;
      t = Iv{inv_nlo, inv_up};
    } else {
      const Iv num{fma_up(c, a, -1.0), fma_up(-c, a, 1.0)};
      const Iv den{(-a) - c, a + c};
      t = div_pos(num, den);
    }
    base = &T.atan_b[j];
    reflect = true;
  }
  const double t_up = t.up, t_lo = neg(t.nlo);
  if (!(abs_of(t_up) <= 0.0625 && abs_of(t_lo) <= 0.0625)) return false;
  const Dd at_up = atan_point(T, t_up);  // atan is increasing: upper bound at t's upper end
  const Dd at_lo = atan_point(T, t_lo);
  if (!reflect) {
    const double up = base->h + (base->l_up + dd_up(at_up));
    const double nlo = (base->l_nlo + dd_nlo(at_lo)) - base->h;
    out = Bounds{neg(nlo), up};
  } else {
    // base - atan(t): upper uses atan's lower bound, lower its upper bound.
    const double up = base->h + (base->l_up + dd_nlo(at_lo));
    const double nlo = (base->l_nlo + dd_up(at_up)) - base->h;
    out = Bounds{neg(nlo), up};
  }
  return true;
}

bool atan_kernel(const Tables& T, double x, Bounds& out) {
  const double a = abs_of(x);
  if (!(a <= 0x1.fffffffffffffp1023)) return false;
  if (a < 0x1p-27) {
    // atan x in (x - x^3/3, x) for x > 0, and x^3/3 < ulp(x)/2.
    if (x == 0) {
      out = Bounds{0.0, 0.0};
    } else if (x > 0) {
      out = Bounds{next_toward_zero(x), x};
    } else {
      out = Bounds{x, next_toward_zero(x)};
    }
    return true;
  }
  Bounds b;
  if (!atan_positive(T, a, b)) return false;
  out = x > 0 ? b : Bounds{neg(b.upper), neg(b.lower)};
  return true;
}

// ------------------------------------------------------------------------------ tanh, sigmoid ---
bool tanh_kernel(const Tables& T, double x, Bounds& out) {
  const double a = abs_of(x);
  if (!(a <= 0x1.fffffffffffffp1023)) return false;
  Bounds b;
  if (a < 0x1p-27) {
    // tanh a in (a - a^3/3, a) (tanh a - a + a^3/3 has derivative a^2 - tanh^2 a >= 0).
    if (x == 0) {
      out = Bounds{0.0, 0.0};
      return true;
    }
    b = Bounds{next_toward_zero(a), a};
  } else if (a >= 20.0) {
    // tanh a in (1 - 2 e^-2a, 1), and 2 e^-40 < 2^-54.
    b = Bounds{0x1.fffffffffffffp-1, 1.0};
  } else if (a <= kSinhRmax) {
    // tanh = sinh/cosh with both Taylor series (remainder coefficients enclose cosh(xi)).
    const Iv z = square_of(a);
    const Dd sh{a, mul_nonneg(horner_iv<7>(T.sinh_c, z), mul_point(a, z))};
    const double zh = a * a;
    const Iv zl{fma_up(-a, a, zh), fma_up(a, a, neg(zh))};
    const Iv zz = iv_add_point(zl, zh);
    const Iv half{(-0.5) * zh, 0.5 * zh};
    const double w = 1.0 + half.up;
    const Iv one_minus_w{w - 1.0, 1.0 - w};
    const Iv e_w = one_minus_w + half;  // (1 + zh/2) - w
    const Iv zzC = mul_nonneg(horner_iv<6>(T.cosh_c, zz), mul_nonneg(zz, zz));
    const Dd ch{w, e_w + mul_point(0.5, zl) + zzC};
    b = dd_bounds(dd_div(sh, ch));
  } else {
    // tanh a = (1 - e^-2a)/(1 + e^-2a).
    Dd e;
    if (!exp_dd(T, -2.0 * a, e)) return false;
    const Dd num = dd_point(1.0) + (-e);
    const Dd den = dd_point(1.0) + e;
    b = dd_bounds(dd_div(num, den));
  }
  out = x > 0 ? b : Bounds{neg(b.upper), neg(b.lower)};
  return true;
}

bool sigmoid_kernel(const Tables& T, double x, Bounds& out) {
  if (x > 708.0) {
    // 1/(1 + e^-x) in (1 - e^-x, 1) and e^-708 < 2^-54.
    out = Bounds{0x1.fffffffffffffp-1, 1.0};
    return true;
  }
  if (!(x >= -708.0)) return false;
  Dd e;
  if (!exp_dd(T, -x, e)) return false;
  const Dd den = dd_point(1.0) + e;
  out = dd_bounds(dd_div(dd_point(1.0), den));
  return true;
}

// ------------------------------------------------------------------------------ dispatch ---
// NaN bounds mean "not proven here": the caller asks MPFR.
[[gnu::noinline]] Bounds kernel_enclose(const Tables& T, Function f, double x) {
  Bounds b{kNaN, kNaN};
  TrigPoint p;
  switch (f) {
    case Function::exp: b = Bounds{exp_lower(T, x), exp_upper(T, x)}; break;
    case Function::log: b = Bounds{log_lower(T, x), log_upper(T, x)}; break;
    case Function::sin:
    case Function::cos:
      if (trig_point(T, f == Function::cos, x, p)) b = Bounds{p.lower, p.upper};
      break;
    case Function::tan:
      if (tan_point(T, x, p)) b = Bounds{p.lower, p.upper};
      break;
    case Function::atan:
      if (!atan_kernel(T, x, b)) b = Bounds{kNaN, kNaN};
      break;
    case Function::tanh:
      if (!tanh_kernel(T, x, b)) b = Bounds{kNaN, kNaN};
      break;
    case Function::sigmoid:
      if (!sigmoid_kernel(T, x, b)) b = Bounds{kNaN, kNaN};
      break;
    case Function::expm1:
    case Function::log1p: break;
  }
  return b;
}

[[gnu::noinline]] double kernel_lower(const Tables& T, Function f, double x) {
  if (f == Function::exp) return exp_lower(T, x);
  if (f == Function::log) return log_lower(T, x);
  return kernel_enclose(T, f, x).lower;
}

[[gnu::noinline]] double kernel_upper(const Tables& T, Function f, double x) {
  if (f == Function::exp) return exp_upper(T, x);
  if (f == Function::log) return log_upper(T, x);
  return kernel_enclose(T, f, x).upper;
}

[[gnu::noinline]] Bounds kernel_increasing(const Tables& T, Function f, double a, double b) {
  if (f == Function::exp) return Bounds{exp_lower(T, a), exp_upper(T, b)};
  if (f == Function::log) return Bounds{log_lower(T, a), log_upper(T, b)};
  return Bounds{kernel_enclose(T, f, a).lower, kernel_enclose(T, f, b).upper};
}

// Both endpoints of a sin/cos/tan range; kind 0 sin, 1 cos, 2 tan.
[[gnu::noinline]] bool kernel_trig_pair(const Tables& T, int kind, double a, double b, TrigPoint& pa,
                                        TrigPoint& pb) {
  if (kind == 2) return tan_point(T, a, pa) && tan_point(T, b, pb);
  return trig_point(T, kind == 1, a, pa) && trig_point(T, kind == 1, b, pb);
}

#undef SLIVER_INLINE

}  // namespace

#if SLIVER_FAST_KERNELS_X86
#pragma GCC pop_options
#endif

// =============================================================================================
// Public wrappers (generic code): CPU check, rounding scope, MPFR fallback outside the scope.
// =============================================================================================

namespace {

bool is_nan(double v) { return v != v; }

// Is there an integer m in [lo, hi] with m = residue (mod 4)?
bool has_residue(std::int64_t lo, std::int64_t hi, std::int64_t residue) {
  if (lo > hi) return false;
  const std::int64_t shift = ((residue - lo) % 4 + 4) % 4;
  return lo + shift <= hi;
}

}  // namespace

bool fast_path_available() { return cpu_ok(); }

Bounds try_enclose(Function f, double x) {
  if (!cpu_ok()) return Bounds{kNaN, kNaN};
  const Tables& T = tables();
  UpwardScope up;
  return kernel_enclose(T, f, x);
}

Bounds enclose(Function f, double x) {
  Bounds b{kNaN, kNaN};
  if (cpu_ok()) {
    const Tables& T = tables();
    UpwardScope up;
    b = kernel_enclose(T, f, x);
  }
  if (is_nan(b.lower)) b.lower = mpfr_kernels::lower(f, x);
  if (is_nan(b.upper)) b.upper = mpfr_kernels::upper(f, x);
  return b;
}

double lower(Function f, double x) {
  double v = kNaN;
  if (cpu_ok()) {
    const Tables& T = tables();
    UpwardScope up;
    v = kernel_lower(T, f, x);
  }
  return is_nan(v) ? mpfr_kernels::lower(f, x) : v;
}

double upper(Function f, double x) {
  double v = kNaN;
  if (cpu_ok()) {
    const Tables& T = tables();
    UpwardScope up;
    v = kernel_upper(T, f, x);
  }
  return is_nan(v) ? mpfr_kernels::upper(f, x) : v;
}

Bounds increasing_range(Function f, double a, double b) {
  Bounds r{kNaN, kNaN};
  if (cpu_ok()) {
    const Tables& T = tables();
    UpwardScope up;
    r = kernel_increasing(T, f, a, b);
  }
  if (is_nan(r.lower)) r.lower = mpfr_kernels::lower(f, a);
  if (is_nan(r.upper)) r.upper = mpfr_kernels::upper(f, b);
  return r;
}

Bounds periodic_range(Function f, double a, double b) {
  const bool is_cos = f == Function::cos;
  double lo, hi;
  TrigPoint pa{}, pb{};
  bool fast = false;
  if (cpu_ok()) {
    const Tables& T = tables();
    UpwardScope up;
    fast = kernel_trig_pair(T, is_cos ? 1 : 0, a, b, pa, pb);
  }
  if (fast) {
    lo = std::min(pa.lower, pb.lower);
    hi = std::max(pa.upper, pb.upper);
    if (a != b) {
      // Extrema lie at m pi/2: sin has maxima at m = 1 (mod 4), minima at m = 3; cos at 0 and 2.
      // m pi/2 >= a iff m > k_a, or m = k_a and r_a <= 0; m pi/2 <= b iff m < k_b, or m = k_b and
      // r_b >= 0 (|r| < pi/2). Unproven signs count as possible.
      const std::int64_t lo_m = pa.k + (pa.r_positive ? 1 : 0);
      const std::int64_t hi_m = pb.k - (pb.r_negative ? 1 : 0);
      if (has_residue(lo_m, hi_m, is_cos ? 0 : 1)) hi = 1.0;
      if (has_residue(lo_m, hi_m, is_cos ? 2 : 3)) lo = -1.0;
    }
  } else {
    lo = std::min(mpfr_kernels::lower(f, a), mpfr_kernels::lower(f, b));
    hi = std::max(mpfr_kernels::upper(f, a), mpfr_kernels::upper(f, b));
    if (a != b) {
      if (mpfr_kernels::may_contain_pi_multiple(a, b, is_cos ? 0.0 : 0.5, 2.0)) hi = 1.0;
      if (mpfr_kernels::may_contain_pi_multiple(a, b, is_cos ? 1.0 : -0.5, 2.0)) lo = -1.0;
    }
  }
  return Bounds{std::max(lo, -1.0), std::min(hi, 1.0)};
}

Bounds tan_range(double a, double b) {
  constexpr double inf = std::numeric_limits<double>::infinity();
  TrigPoint pa{}, pb{};
  bool fast = false;
  if (cpu_ok()) {
    const Tables& T = tables();
    UpwardScope up;
    fast = kernel_trig_pair(T, 2, a, b, pa, pb);
  }
  if (fast) {
    // Poles at odd m: m pi/2 in [a, b] is possible exactly for m in [lo_m, hi_m] (see above).
    const std::int64_t lo_m = pa.k + (pa.r_positive ? 1 : 0);
    const std::int64_t hi_m = pb.k - (pb.r_negative ? 1 : 0);
    if (has_residue(lo_m, hi_m, 1) || has_residue(lo_m, hi_m, 3)) return Bounds{-inf, inf};
    return Bounds{pa.lower, pb.upper};
  }
  if (mpfr_kernels::may_contain_pi_multiple(a, b, 0.5, 1.0)) return Bounds{-inf, inf};
  return Bounds{mpfr_kernels::lower(Function::tan, a), mpfr_kernels::upper(Function::tan, b)};
}

}  // namespace sliver::fast_kernels
