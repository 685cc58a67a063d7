// Point kernels (numerics/fast_kernels.hpp, numerics/point_kernels.hpp) against MPFR.
//
// For every kernel and >= 1e5 doubles over the ranges that matter (small, medium, large magnitudes,
// reduction boundaries, near 0, near overflow and underflow, specials):
//  * containment: lower <= f(x) <= upper, decided against a 256-bit MPFR enclosure of f(x) computed
//    with directed rounding (so each check is a proof, not a tolerance);
//  * tightness: the ulps between the fast kernel's bounds and the correctly rounded bounds
//    (mpfr_kernels::lower/upper), with the measured maximum asserted;
//  * coverage: the fast kernel (not the MPFR fallback) answers the ordinary ranges.
// Then the interval functions on random intervals: MPFR values at random points inside, and the
// extremum / pole detection of sin, cos and tan against a 256-bit decision.
#include <catch2/catch.hpp>
#include <mpfr.h>

#include <cfenv>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <functional>
#include <limits>
#include <random>
#include <string>
#include <vector>

#if defined(__x86_64__) || defined(__i386__)
#include <xmmintrin.h>
#endif

#include "numerics/fast_kernels.hpp"
#include "numerics/interval.hpp"
#include "numerics/mpfr_kernels.hpp"
#include "numerics/point_kernels.hpp"
#include "numerics/rounding.hpp"

using sliver::mpfr_kernels::Function;
namespace fk = sliver::fast_kernels;

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kMax = std::numeric_limits<double>::max();

// A 256-bit enclosure [lo, hi] of f(x).
class Reference {
 public:
  Reference() { mpfr_inits2(256, lo, hi, t, static_cast<mpfr_ptr>(nullptr)); }
  ~Reference() { mpfr_clears(lo, hi, t, static_cast<mpfr_ptr>(nullptr)); }
  Reference(const Reference&) = delete;
  Reference& operator=(const Reference&) = delete;

  // false when f(x) is undefined (NaN). Two directed evaluations, not one to nearest: near tiny or
  // huge arguments f(x) can lie within 2^-256 of a double (sin x = x(1 - x^2/6) for subnormal x),
  // where only directed rounding yields that double as a proven bound.
  bool compute(Function f, double x) {
    sliver::NearestRounding nearest;
    if (std::isnan(x)) return false;
    one(f, x, lo, MPFR_RNDD);
    one(f, x, hi, MPFR_RNDU);
    return !mpfr_nan_p(lo) && !mpfr_nan_p(hi);
  }
  // v <= f(x) proven?
  bool below(double v) const { return !std::isnan(v) && mpfr_cmp_d(lo, v) >= 0; }
  // v >= f(x) proven?
  bool above(double v) const { return !std::isnan(v) && mpfr_cmp_d(hi, v) <= 0; }

  mpfr_t lo, hi;

 private:
  void one(Function f, double x, mpfr_t out, mpfr_rnd_t r) {
    mpfr_set_d(out, x, MPFR_RNDN);  // exact
    const mpfr_rnd_t opp = r == MPFR_RNDD ? MPFR_RNDU : MPFR_RNDD;
    switch (f) {
      case Function::exp: mpfr_exp(out, out, r); break;
      case Function::expm1: mpfr_expm1(out, out, r); break;
      case Function::log: mpfr_log(out, out, r); break;
      case Function::log1p: mpfr_log1p(out, out, r); break;
      case Function::sin: mpfr_sin(out, out, r); break;
      case Function::cos: mpfr_cos(out, out, r); break;
      case Function::tan: mpfr_tan(out, out, r); break;
      case Function::atan: mpfr_atan(out, out, r); break;
      case Function::tanh: mpfr_tanh(out, out, r); break;
      case Function::sigmoid:
        mpfr_neg(t, out, MPFR_RNDN);
        mpfr_exp(t, t, opp);
        mpfr_add_ui(t, t, 1, opp);
        mpfr_ui_div(out, 1, t, r);
        break;
    }
  }
  mpfr_t t;
};

// The SSE control state the kernels switch (rounding, flush-to-zero, denormals-are-zero; the sticky
// exception flags excluded). glibc's fegetround reads only the x87 control word, so it cannot tell.
unsigned sse_control() {
#if defined(__x86_64__) || defined(__i386__)
  return _mm_getcsr() & ~0x3fu;
#else
  return static_cast<unsigned>(std::fegetround());
#endif
}

// Position of a double on the ordered line of doubles (-0 and +0 coincide).
std::int64_t ordinal(double v) {
  std::uint64_t b;
  std::memcpy(&b, &v, sizeof b);
  const std::int64_t mag = static_cast<std::int64_t>(b & 0x7fffffffffffffffULL);
  return (b >> 63) ? -mag : mag;
}

// Overestimation of a bound in ulps against the correctly rounded one (negative: tighter).
std::int64_t ulps_outside(double ours, double rounded, bool is_lower) {
  if (ours == rounded) return 0;
  if (std::isinf(ours) || std::isinf(rounded)) return ours == rounded ? 0 : (1LL << 40);
  return is_lower ? ordinal(rounded) - ordinal(ours) : ordinal(ours) - ordinal(rounded);
}

std::string hex(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%a", v);
  return buf;
}

const char* name_of(Function f) {
  switch (f) {
    case Function::exp: return "exp";
    case Function::expm1: return "expm1";
    case Function::log: return "log";
    case Function::log1p: return "log1p";
    case Function::sin: return "sin";
    case Function::cos: return "cos";
    case Function::tan: return "tan";
    case Function::atan: return "atan";
    case Function::tanh: return "tanh";
    case Function::sigmoid: return "sigmoid";
  }
  return "?";
}

// ------------------------------------------------------------------------------- samples ---
class Sampler {
 public:
  explicit Sampler(std::uint64_t seed) : rng_(seed) {}
  double uniform(double a, double b) { return std::uniform_real_distribution<double>(a, b)(rng_); }
  // sign * m * 2^e with e uniform in [emin, emax], m uniform in [1, 2).
  double log_uniform(int emin, int emax, bool both_signs = true) {
    const int e = std::uniform_int_distribution<int>(emin, emax)(rng_);
    const double v = std::ldexp(uniform(1.0, 2.0), e);
    return both_signs && coin() ? -v : v;
  }
  // v moved by up to `steps` doubles either way.
  double near(double v, int steps) {
    const int n = std::uniform_int_distribution<int>(-steps, steps)(rng_);
    for (int i = 0; i < std::abs(n); ++i) v = std::nextafter(v, n > 0 ? kInf : -kInf);
    return v;
  }
  long integer(long a, long b) { return std::uniform_int_distribution<long>(a, b)(rng_); }
  bool coin() { return (rng_() & 1) != 0; }
  // Any double: random bits (NaNs, infinities, subnormals included).
  double any_bits() {
    const std::uint64_t b = rng_();
    double v;
    std::memcpy(&v, &b, sizeof v);
    return v;
  }

 private:
  std::mt19937_64 rng_;
};

constexpr double kLn2 = 0.6931471805599453;
constexpr double kPi = 3.141592653589793;

// The double nearest to t pi/2 (t an exact double), via MPFR: a double product k * (pi/2) would be
// off by k * 6e-17, far from the true multiple for large k.
double times_half_pi(double t) {
  sliver::NearestRounding nearest;
  mpfr_t p;
  mpfr_init2(p, 300);
  mpfr_const_pi(p, MPFR_RNDN);
  mpfr_mul_d(p, p, t, MPFR_RNDN);
  mpfr_div_2ui(p, p, 1, MPFR_RNDN);
  const double v = mpfr_get_d(p, MPFR_RNDN);
  mpfr_clear(p);
  return v;
}

void add_specials(std::vector<double>& v) {
  for (double x : {0.0, -0.0, 1.0, -1.0, 0.5, 2.0, kInf, -kInf, kNaN, kMax, -kMax, 0x1p-1022, -0x1p-1022,
                   0x1p-1074, -0x1p-1074, 0x1.8p-1050, 0x1p-27, 0x1.fffffffffffffp-28, 0x1p-26, 1e-300, -1e-300,
                   0x1.fffffffffffffp-1, 0x1.0000000000001p0, 0.25, -0.25, 20.0, -20.0, 708.0, -708.0, 709.0,
                   709.782712893384, -745.1332191019411, 710.0, -746.0, kPi, -kPi, kPi / 2, -kPi / 2, kPi / 4,
                   0.78, 0.7800000000000001, 0x1p40, -0x1p40, 0x1.0000000000001p40, 1e22, 3.0 / 64.0, 1.0 / 64.0}) {
    v.push_back(x);
  }
  Sampler s(99);
  for (int i = 0; i < 2000; ++i) v.push_back(s.any_bits());
}

std::vector<double> exp_samples() {
  Sampler s(1);
  std::vector<double> v;
  for (int i = 0; i < 40000; ++i) v.push_back(s.uniform(-708.0, 708.0));
  for (int i = 0; i < 20000; ++i) v.push_back(s.log_uniform(-70, 9));
  for (int i = 0; i < 20000; ++i) {
    // Near n ln2/128 (r = 0) and (n + 1/2) ln2/128 (where the choice of n flips).
    const double n = static_cast<double>(s.integer(-130000, 130000));
    v.push_back(s.near((n + (s.coin() ? 0.5 : 0.0)) * (kLn2 / 128), 6));
  }
  for (int i = 0; i < 10000; ++i) v.push_back(s.coin() ? s.uniform(700.0, 712.0) : s.uniform(-750.0, -700.0));
  for (int i = 0; i < 10000; ++i) v.push_back(s.uniform(-1.0, 1.0));
  add_specials(v);
  return v;
}

std::vector<double> log_samples() {
  Sampler s(2);
  std::vector<double> v;
  for (int i = 0; i < 40000; ++i) v.push_back(s.log_uniform(-1074, 1023, false));
  for (int i = 0; i < 20000; ++i) {
    const int k = static_cast<int>(s.integer(1, 60));
    v.push_back(1.0 + (s.coin() ? 1 : -1) * std::ldexp(s.uniform(0.0, 1.0), -k));
  }
  for (int i = 0; i < 20000; ++i) {
    // Near the table's subinterval ends 1 + i/128 (and the split at 1 + 53/128).
    const double m = 1.0 + static_cast<double>(s.integer(0, 128)) / 128.0;
    v.push_back(s.near(std::ldexp(m, static_cast<int>(s.integer(-1022, 1022))), 4));
  }
  for (int i = 0; i < 10000; ++i) v.push_back(s.uniform(0.5, 2.0));
  for (int i = 0; i < 10000; ++i) v.push_back(std::exp(s.uniform(-12.0, 12.0)));
  for (int i = 0; i < 5000; ++i) v.push_back(s.log_uniform(-1074, -1023, false));  // subnormals
  add_specials(v);
  return v;
}

std::vector<double> trig_samples() {
  Sampler s(3);
  std::vector<double> v;
  for (int i = 0; i < 30000; ++i) v.push_back(s.uniform(-10.0, 10.0));
  for (int i = 0; i < 20000; ++i) v.push_back(s.log_uniform(-60, 45));
  for (int i = 0; i < 30000; ++i) {
    // Near k pi/2, where r is small and cancellation is worst; small k densely.
    const long k = s.coin() ? s.integer(-100, 100) : s.integer(-(1L << 28), 1L << 28);
    v.push_back(s.near(times_half_pi(static_cast<double>(k)), 4));
  }
  for (int i = 0; i < 10000; ++i) {
    // Near (k + 1/2) pi/2, where the choice of k flips.
    const double k = static_cast<double>(s.integer(-100000, 100000)) + 0.5;
    v.push_back(s.near(times_half_pi(k), 4));
  }
  for (int i = 0; i < 10000; ++i) v.push_back(s.log_uniform(40, 1023));  // beyond the fast range
  for (int i = 0; i < 5000; ++i) v.push_back(s.log_uniform(-1074, -27));
  add_specials(v);
  return v;
}

std::vector<double> atan_samples() {
  Sampler s(4);
  std::vector<double> v;
  for (int i = 0; i < 40000; ++i) v.push_back(s.log_uniform(-60, 60));
  for (int i = 0; i < 20000; ++i) v.push_back(s.uniform(-2.0, 2.0));
  for (int i = 0; i < 20000; ++i) {
    const double j = static_cast<double>(s.integer(0, 33)) + (s.coin() ? 0.5 : 0.0);
    const double c = j / 32.0;
    v.push_back(s.near(s.coin() ? c : (c > 0 ? 1.0 / c : 1.0), 4) * (s.coin() ? -1 : 1));
  }
  for (int i = 0; i < 10000; ++i) v.push_back(s.near(s.coin() ? 1.0 : 3.0 / 64.0, 1000) * (s.coin() ? -1 : 1));
  for (int i = 0; i < 10000; ++i) v.push_back(s.log_uniform(60, 1023));
  add_specials(v);
  return v;
}

std::vector<double> tanh_samples() {
  Sampler s(5);
  std::vector<double> v;
  for (int i = 0; i < 40000; ++i) v.push_back(s.log_uniform(-60, 6));
  for (int i = 0; i < 20000; ++i) v.push_back(s.uniform(-25.0, 25.0));
  for (int i = 0; i < 20000; ++i) v.push_back(s.near(s.coin() ? 0.25 : 20.0, 2000) * (s.coin() ? -1 : 1));
  for (int i = 0; i < 20000; ++i) v.push_back(s.uniform(-1e-3, 1e-3));
  add_specials(v);
  return v;
}

std::vector<double> sigmoid_samples() {
  Sampler s(6);
  std::vector<double> v;
  for (int i = 0; i < 40000; ++i) v.push_back(s.uniform(-710.0, 710.0));
  for (int i = 0; i < 30000; ++i) v.push_back(s.log_uniform(-60, 10));
  for (int i = 0; i < 20000; ++i) v.push_back(s.uniform(-40.0, 40.0));
  for (int i = 0; i < 10000; ++i) v.push_back(s.near(s.coin() ? 708.0 : 745.0, 100000) * (s.coin() ? -1 : 1));
  add_specials(v);
  return v;
}

// ------------------------------------------------------------------------------ kernel check ---
struct KernelStats {
  long samples = 0;
  long fast = 0;           // answered by the fast kernel (not the MPFR fallback)
  long fast_in_core = 0;   // of the samples in the core range
  long core = 0;
  long containment_failures = 0;
  std::int64_t max_lower_ulps = 0, max_upper_ulps = 0;
  double sum_ulps = 0;
  std::string first_failure;
};

KernelStats check_kernel(Function f, const std::vector<double>& xs, const std::function<bool(double)>& core) {
  KernelStats st;
  Reference ref;
  int mode_index = 0;
  const int modes[] = {FE_UPWARD, FE_TONEAREST, FE_DOWNWARD, FE_TOWARDZERO};
  for (double x : xs) {
    ++st.samples;
    const bool defined = ref.compute(f, x);
    fk::Bounds b{}, t{};
    {
      // The kernels promise any rounding mode on entry; cycle through all four.
      const int saved = std::fegetround();
      std::fesetround(modes[mode_index++ & 3]);
      const int set = std::fegetround();
      const unsigned control = sse_control();
      b = sliver::point_kernels::enclose(f, x);
      t = fk::try_enclose(f, x);
      const bool restored = std::fegetround() == set && sse_control() == control;
      std::fesetround(saved);
      if (!restored && st.first_failure.empty()) st.first_failure = "rounding mode not restored";
      if (!restored) ++st.containment_failures;
    }
    const bool is_core = core(x);
    if (is_core) ++st.core;
    if (!defined) {
      if (!(std::isnan(b.lower) && std::isnan(b.upper))) {
        ++st.containment_failures;
        if (st.first_failure.empty()) st.first_failure = "defined bound outside the domain at x = " + hex(x);
      }
      continue;
    }
    auto check = [&](const fk::Bounds& e, const char* what) {
      if (!(ref.below(e.lower) && ref.above(e.upper))) {
        ++st.containment_failures;
        if (st.first_failure.empty()) {
          st.first_failure = std::string(what) + " misses f(x) at x = " + hex(x) + ": [" + hex(e.lower) + ", " +
                             hex(e.upper) + "]";
        }
      }
    };
    check(b, "enclose");
    if (std::isnan(t.lower) || std::isnan(t.upper)) continue;
    ++st.fast;
    if (is_core) ++st.fast_in_core;
    check(t, "fast kernel");
    const double lo = sliver::mpfr_kernels::lower(f, x), hi = sliver::mpfr_kernels::upper(f, x);
    const std::int64_t ul = std::max<std::int64_t>(0, ulps_outside(t.lower, lo, true));
    const std::int64_t uu = std::max<std::int64_t>(0, ulps_outside(t.upper, hi, false));
    st.max_lower_ulps = std::max(st.max_lower_ulps, ul);
    st.max_upper_ulps = std::max(st.max_upper_ulps, uu);
    st.sum_ulps += static_cast<double>(ul + uu);
  }
  std::printf("%-8s samples %7ld  fast %7ld  core coverage %.6f  max ulps lower %lld upper %lld  mean %.3f\n",
              name_of(f), st.samples, st.fast, st.core ? double(st.fast_in_core) / double(st.core) : 1.0,
              static_cast<long long>(st.max_lower_ulps), static_cast<long long>(st.max_upper_ulps),
              st.fast ? st.sum_ulps / (2.0 * double(st.fast)) : 0.0);
  return st;
}

// max_ulps: the measured maximum on these samples (x86-64 with FMA, GCC 12) plus one ulp of margin
// for other compilers and platforms; the project's bound is 4.
void require_kernel(Function f, const std::vector<double>& xs, const std::function<bool(double)>& core,
                    std::int64_t max_ulps) {
  REQUIRE(max_ulps <= 4);
  REQUIRE(xs.size() >= 100000);
  const KernelStats st = check_kernel(f, xs, core);
  INFO(name_of(f) << ": " << st.first_failure);
  REQUIRE(st.containment_failures == 0);
  if (!fk::fast_path_available()) {
    WARN("no FMA on this CPU: the fast kernels are not exercised");
    return;
  }
  INFO("max ulps lower " << st.max_lower_ulps << ", upper " << st.max_upper_ulps);
  REQUIRE(st.max_lower_ulps <= max_ulps);
  REQUIRE(st.max_upper_ulps <= max_ulps);
  // The ordinary ranges are answered by the fast kernel, not the fallback.
  REQUIRE(st.core > 10000);
  REQUIRE(static_cast<double>(st.fast_in_core) >= 0.9999 * static_cast<double>(st.core));
}

}  // namespace

TEST_CASE("exp kernel encloses exp and stays within the ulp bound") {
  require_kernel(Function::exp, exp_samples(), [](double x) { return std::fabs(x) <= 708; }, 2);
}

TEST_CASE("log kernel encloses log and stays within the ulp bound") {
  require_kernel(Function::log, log_samples(), [](double x) { return x >= 0x1p-1022 && x <= kMax; }, 2);
}

TEST_CASE("sin kernel encloses sin and stays within the ulp bound") {
  require_kernel(Function::sin, trig_samples(), [](double x) { return std::fabs(x) <= 1e6; }, 2);
}

TEST_CASE("cos kernel encloses cos and stays within the ulp bound") {
  require_kernel(Function::cos, trig_samples(), [](double x) { return std::fabs(x) <= 1e6; }, 2);
}

TEST_CASE("tan kernel encloses tan and stays within the ulp bound") {
  require_kernel(Function::tan, trig_samples(), [](double x) { return std::fabs(x) <= 1e6; }, 3);
}

TEST_CASE("atan kernel encloses atan and stays within the ulp bound") {
  require_kernel(Function::atan, atan_samples(), [](double x) { return std::fabs(x) <= kMax; }, 2);
}

TEST_CASE("tanh kernel encloses tanh and stays within the ulp bound") {
  require_kernel(Function::tanh, tanh_samples(), [](double x) { return std::fabs(x) <= kMax; }, 2);
}

TEST_CASE("sigmoid kernel encloses the logistic function and stays within the ulp bound") {
  require_kernel(Function::sigmoid, sigmoid_samples(), [](double x) { return x >= -708 && x <= kMax; }, 2);
}

TEST_CASE("expm1 and log1p still answer through MPFR") {
  for (double x : {-1.0, -1e-10, 0.0, 1e-300, 0.5, 3.0}) {
    for (Function f : {Function::expm1, Function::log1p}) {
      const fk::Bounds b = sliver::point_kernels::enclose(f, x);
      REQUIRE(b.lower == sliver::mpfr_kernels::lower(f, x));
      REQUIRE(b.upper == sliver::mpfr_kernels::upper(f, x));
    }
  }
}

namespace {

// Does [a, b] contain a point (offset + n period) pi? Decided at 256 bits (the distance of a double
// to such a point is far above 2^-200 relative, so the decision is exact for doubles).
bool contains_pi_point(double a, double b, double offset, double period) {
  sliver::NearestRounding nearest;
  mpfr_t p, t;
  mpfr_inits2(300, p, t, static_cast<mpfr_ptr>(nullptr));
  mpfr_const_pi(p, MPFR_RNDN);
  mpfr_set_d(t, a, MPFR_RNDN);
  mpfr_div(t, t, p, MPFR_RNDN);
  mpfr_sub_d(t, t, offset, MPFR_RNDN);
  mpfr_div_d(t, t, period, MPFR_RNDN);
  mpfr_ceil(t, t);  // smallest n with point >= a
  mpfr_mul_d(t, t, period, MPFR_RNDN);
  mpfr_add_d(t, t, offset, MPFR_RNDN);
  mpfr_mul(t, t, p, MPFR_RNDN);  // the point
  const bool inside = mpfr_cmp_d(t, b) <= 0;
  mpfr_clears(p, t, static_cast<mpfr_ptr>(nullptr));
  return inside;
}

sliver::Interval apply(Function f, const sliver::Interval& x) {
  switch (f) {
    case Function::exp: return sliver::exp(x);
    case Function::log: return sliver::log(x);
    case Function::sin: return sliver::sin(x);
    case Function::cos: return sliver::cos(x);
    case Function::tan: return sliver::tan(x);
    case Function::atan: return sliver::atan(x);
    case Function::tanh: return sliver::tanh(x);
    case Function::sigmoid: return sliver::sigmoid(x);
    default: return sliver::entire_interval();
  }
}

}  // namespace

TEST_CASE("interval functions contain MPFR values at random points of random intervals") {
  Sampler s(7);
  Reference ref;
  const Function fs[] = {Function::exp, Function::log, Function::sin, Function::cos,
                         Function::tan, Function::atan, Function::tanh, Function::sigmoid};
  long checks = 0, extremum_checks = 0, pole_checks = 0;
  for (Function f : fs) {
    for (int i = 0; i < 4000; ++i) {
      double a;
      switch (f) {
        case Function::exp: a = s.uniform(-700.0, 700.0); break;
        case Function::log: a = s.log_uniform(-1000, 1000, false); break;
        case Function::sigmoid: a = s.uniform(-700.0, 700.0); break;
        default: a = (i % 3 == 0) ? s.log_uniform(-30, 30) : s.uniform(-20.0, 20.0); break;
      }
      const double w = std::ldexp(s.uniform(1.0, 2.0), static_cast<int>(s.integer(-52, 2))) *
                       (f == Function::log ? std::fabs(a) : 1.0);
      const double b = a + w;  // any b >= a will do
      sliver::Interval y;
      {
        sliver::UpwardRounding up;
        y = apply(f, sliver::Interval(a, b));
      }
      INFO(name_of(f) << " on [" << hex(a) << ", " << hex(b) << "] = [" << hex(y.lower()) << ", " << hex(y.upper())
                      << "]");
      for (int k = 0; k < 6; ++k) {
        const double x = k == 0 ? a : (k == 1 ? b : a + (b - a) * s.uniform(0.0, 1.0));
        if (!(x >= a && x <= b)) continue;
        REQUIRE(ref.compute(f, x));
        REQUIRE(ref.below(y.lower()));
        REQUIRE(ref.above(y.upper()));
        ++checks;
      }
      if (f == Function::sin || f == Function::cos) {
        const double max_offset = f == Function::sin ? 0.5 : 0.0, min_offset = f == Function::sin ? -0.5 : 1.0;
        const bool has_max = contains_pi_point(a, b, max_offset, 2.0);
        const bool has_min = contains_pi_point(a, b, min_offset, 2.0);
        if (has_max) REQUIRE(y.upper() == 1.0);
        if (has_min) REQUIRE(y.lower() == -1.0);
        if (b - a < 7.0) {
          // No extremum inside: the hull of the endpoint enclosures, nothing wider.
          const fk::Bounds ea = sliver::point_kernels::enclose(f, a), eb = sliver::point_kernels::enclose(f, b);
          if (!has_max) CHECK(y.upper() == std::min(1.0, std::max(ea.upper, eb.upper)));
          if (!has_min) CHECK(y.lower() == std::max(-1.0, std::min(ea.lower, eb.lower)));
        }
        ++extremum_checks;
      }
      if (f == Function::tan) {
        const bool has_pole = contains_pi_point(a, b, 0.5, 1.0);
        if (has_pole) {
          REQUIRE(y.lower() == -kInf);
          REQUIRE(y.upper() == kInf);
        } else if (b - a < 3.5) {
          REQUIRE(std::isfinite(y.lower()));
          REQUIRE(std::isfinite(y.upper()));
        }
        ++pole_checks;
      }
    }
  }
  REQUIRE(checks > 100000);
  REQUIRE(extremum_checks == 8000);
  REQUIRE(pole_checks == 4000);
}

TEST_CASE("sin and cos extrema near multiples of pi/2 at large arguments") {
  // Intervals that end one double before or after k pi/2, for large k: the quadrant logic must
  // agree with a 256-bit decision.
  Sampler s(8);
  for (int i = 0; i < 20000; ++i) {
    const long k = s.integer(-(1L << 30), 1L << 30);
    const double p = times_half_pi(static_cast<double>(k));
    const double a = s.near(p, 3), b = s.near(a, 3) + (s.coin() ? 0.0 : 1e-9 * std::fabs(p));
    if (!(a <= b)) continue;
    for (Function f : {Function::sin, Function::cos}) {
      sliver::Interval y;
      {
        sliver::UpwardRounding up;
        y = f == Function::sin ? sliver::sin(sliver::Interval(a, b)) : sliver::cos(sliver::Interval(a, b));
      }
      const double max_offset = f == Function::sin ? 0.5 : 0.0, min_offset = f == Function::sin ? -0.5 : 1.0;
      INFO(name_of(f) << " on [" << hex(a) << ", " << hex(b) << "]");
      if (contains_pi_point(a, b, max_offset, 2.0)) REQUIRE(y.upper() == 1.0);
      if (contains_pi_point(a, b, min_offset, 2.0)) REQUIRE(y.lower() == -1.0);
    }
  }
}
