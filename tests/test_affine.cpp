// Affine arithmetic: correlations (x - x = 0, x(1-x) tighter than intervals), inclusion of the exact
// values (MPFR reference, shared symbols sampled consistently), rounding soundness, domains, term cap,
// per-thread noise symbols, Eigen matrices of affine forms.
#include <catch2/catch.hpp>

#include <mpfr.h>

#include <cmath>
#include <cstring>
#include <functional>
#include <limits>
#include <map>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include "numerics/affine.hpp"
#include "numerics/decimal.hpp"
#include "numerics/eigen_affine.hpp"
#include "numerics/interval.hpp"

using namespace sliver;

namespace {

// Keeps the compiler from folding constant arithmetic at compile time.
[[gnu::noinline]] double opaque(double v) { return v; }

// Exact rational arithmetic on doubles (sums and products of a few doubles fit).
constexpr mpfr_prec_t kExactPrecision = 2400;
// Transcendental reference values: correctly rounded to this many bits, far below any double error.
constexpr mpfr_prec_t kFunctionPrecision = 320;

struct Mp {
  mpfr_t v;
  explicit Mp(mpfr_prec_t precision = kExactPrecision) { mpfr_init2(v, precision); }
  Mp(const Mp&) = delete;
  Mp& operator=(const Mp&) = delete;
  ~Mp() { mpfr_clear(v); }
  operator mpfr_ptr() { return v; }
};

// Is `value` = z(eps) for the given values of the fixed symbols and some values in [-1, 1] of all
// others? (For unbounded forms: is it in to_interval()?) Slack 2^-290 (1 + |value|) covers the
// reference's own rounding.
bool jointly_contains(const Affine& z, mpfr_ptr value, const std::map<NoiseIndex, double>& fixed) {
  NearestRounding nearest;
  if (z.is_empty()) return false;
  if (!z.is_bounded()) {
    const Interval r = z.to_interval();
    return mpfr_cmp_d(value, r.lower()) >= 0 && mpfr_cmp_d(value, r.upper()) <= 0;
  }
  Mp linear, rest, term, slack;
  mpfr_set_d(linear, z.center(), MPFR_RNDN);
  mpfr_set_zero(rest, 1);
  for (const AffineTerm& t : z.terms()) {
    auto it = fixed.find(t.index);
    if (it != fixed.end()) {
      mpfr_set_d(term, t.coefficient, MPFR_RNDN);
      mpfr_mul_d(term, term, it->second, MPFR_RNDN);  // exact at this precision
      mpfr_add(linear, linear, term, MPFR_RNDN);
    } else {
      mpfr_set_d(term, std::abs(t.coefficient), MPFR_RNDN);
      mpfr_add(rest, rest, term, MPFR_RNDN);
    }
  }
  mpfr_sub(linear, value, linear, MPFR_RNDN);
  mpfr_abs(linear, linear, MPFR_RNDN);
  mpfr_abs(slack, value, MPFR_RNDN);
  mpfr_add_ui(slack, slack, 1, MPFR_RNDU);
  mpfr_mul_2si(slack, slack, -290, MPFR_RNDU);
  mpfr_add(rest, rest, slack, MPFR_RNDU);
  return mpfr_cmp(linear, rest) <= 0;
}

bool interval_contains(const Interval& r, mpfr_ptr value) {
  if (is_empty(r)) return false;
  return mpfr_cmp_d(value, r.lower()) >= 0 && mpfr_cmp_d(value, r.upper()) <= 0;
}

// Reference: f(inputs) into out; false where f is undefined (the point is then skipped).
using Reference = std::function<bool(mpfr_ptr out, const std::vector<mpfr_ptr>& in)>;
using AffineFunction = std::function<Affine(const std::vector<Affine>&)>;
using RangeMaker = std::function<Interval(std::mt19937_64&)>;

// A random range: center of a few units (sometimes tiny, sometimes larger), width from 1e-9 to 10.
Interval random_range(std::mt19937_64& rng) {
  NearestRounding nearest;
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const double scales[] = {1e-3, 0.3, 1.0, 3.0, 6.0};
  const double center = u(rng) * scales[rng() % 5];
  const double width = std::pow(10.0, -9.0 + 10.0 * std::abs(u(rng)));
  const double lo = center - width * std::abs(u(rng));
  return Interval(lo, lo + width, true);
}

Interval positive_range(std::mt19937_64& rng) {
  NearestRounding nearest;
  Interval r = random_range(rng);
  if (rng() % 8 != 0) r = Interval(std::abs(r.lower()) + 1e-3, std::abs(r.lower()) + 1e-3 + (r.upper() - r.lower()), true);
  return r;
}

Interval nonzero_range(std::mt19937_64& rng) {
  NearestRounding nearest;
  Interval r = random_range(rng);
  if (rng() % 8 != 0) {
    const double shift = r.lower() > 0 || (r.upper() >= 0 && rng() % 2) ? 0.5 - r.lower() : -0.5 - r.upper();
    r = Interval(r.lower() + shift, r.upper() + shift, true);
  }
  return r;
}

struct InclusionStats {
  long checks = 0;
  long skipped = 0;
  long failures = 0;
  std::string first_failure;
};

// For `ranges` random input boxes and `points` random consistent samples each (the corners first),
// checks that the exact value lies in the result, jointly in the shared symbols and in to_interval().
InclusionStats check_inclusion(const std::vector<RangeMaker>& makers, const AffineFunction& f, const Reference& ref,
                               int ranges, int points, std::uint64_t seed) {
  InclusionStats stats;
  std::mt19937_64 rng(seed);
  const std::size_t n = makers.size();
  std::vector<Interval> boxes(n);
  std::vector<Affine> inputs(n);
  std::vector<Mp> in_values(n);
  std::vector<mpfr_ptr> in_ptrs;
  for (auto& m : in_values) in_ptrs.push_back(m.v);
  Mp out(kFunctionPrecision);
  for (int r = 0; r < ranges; ++r) {
    for (std::size_t i = 0; i < n; ++i) boxes[i] = makers[i](rng);
    Affine z;
    {
      UpwardRounding up;
      AffineNoiseScope scope(n);
      for (std::size_t i = 0; i < n; ++i) inputs[i] = Affine::from_interval(boxes[i], i);
      z = f(inputs);
    }
    const Interval zr = [&] {
      UpwardRounding up;
      return z.to_interval();
    }();
    NearestRounding nearest;
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    for (int p = 0; p < points; ++p) {
      std::map<NoiseIndex, double> eps;
      for (std::size_t i = 0; i < n; ++i) {
        double e = u(rng);
        if (p == 0) e = -1.0;
        if (p == 1) e = 1.0;
        if (p == 2 && i == 0) e = 0.0;
        eps[i] = e;
        // The input value x_i(eps) = center + coefficient * eps, exactly.
        const Affine& x = inputs[i];
        mpfr_set_d(in_values[i], x.center(), MPFR_RNDN);
        if (x.term_count() == 1) {
          Mp t;
          mpfr_set_d(t, x.terms()[0].coefficient, MPFR_RNDN);
          mpfr_mul_d(t, t, e, MPFR_RNDN);
          mpfr_add(in_values[i], in_values[i], t, MPFR_RNDN);
        }
      }
      if (!ref(out, in_ptrs)) {
        ++stats.skipped;
        continue;
      }
      ++stats.checks;
      if (!jointly_contains(z, out, eps) || !interval_contains(zr, out)) {
        if (stats.failures++ == 0) {
          stats.first_failure = "range " + std::to_string(r) + ": input " + format_interval(boxes[0]) +
                                (n > 1 ? " , " + format_interval(boxes[1]) : std::string()) +
                                " eps0 " + format_double(eps[0]) + " result " + format_interval(zr) +
                                " reference " + format_double(mpfr_get_d(out, MPFR_RNDN));
        }
      }
    }
  }
  return stats;
}

// A multi-term argument: x = u0 + 0.37 u1 (so the function sees a form with several symbols).
Affine mix(const std::vector<Affine>& in) { return in[0] + in[1] * opaque(0.37); }
void mix_reference(mpfr_ptr out, const std::vector<mpfr_ptr>& in) {
  Mp t;
  mpfr_mul_d(t, in[1], 0.37, MPFR_RNDN);  // exact
  mpfr_add(out, in[0], t, MPFR_RNDN);      // exact
}

using UnaryAffine = std::function<Affine(const Affine&)>;
using UnaryReference = std::function<bool(mpfr_ptr out, mpfr_ptr x)>;

long run_unary(const std::string& name, const RangeMaker& maker, const UnaryAffine& f, const UnaryReference& ref,
               std::uint64_t seed, int ranges = 800) {
  long checks = 0;
  for (int variant = 0; variant < 2; ++variant) {
    std::vector<RangeMaker> makers{maker};
    AffineFunction af = [&](const std::vector<Affine>& in) { return f(in[0]); };
    Reference rf = [&](mpfr_ptr out, const std::vector<mpfr_ptr>& in) { return ref(out, in[0]); };
    if (variant == 1) {
      makers.push_back([](std::mt19937_64& rng) {
        NearestRounding nearest;
        return Interval(-0.5, 0.5) * Interval(std::ldexp(1.0, -static_cast<int>(rng() % 30)));
      });
      af = [&](const std::vector<Affine>& in) { return f(mix(in)); };
      rf = [&](mpfr_ptr out, const std::vector<mpfr_ptr>& in) {
        Mp x;
        mix_reference(x, in);
        return ref(out, x);
      };
    }
    const InclusionStats s = check_inclusion(makers, af, rf, ranges, 4, seed + static_cast<std::uint64_t>(variant));
    INFO(name << " variant " << variant << ": " << s.checks << " checks, " << s.skipped << " skipped; "
              << s.first_failure);
    CHECK(s.failures == 0);
    CHECK(s.checks > ranges);
    checks += s.checks;
  }
  return checks;
}

bool mp_sigmoid(mpfr_ptr out, mpfr_ptr x) {
  mpfr_neg(out, x, MPFR_RNDN);
  mpfr_exp(out, out, MPFR_RNDN);
  mpfr_add_ui(out, out, 1, MPFR_RNDN);
  mpfr_ui_div(out, 1, out, MPFR_RNDN);
  return true;
}

// sign(x) |x|^p.
bool mp_spow(mpfr_ptr out, mpfr_ptr x, double p) {
  if (mpfr_zero_p(x)) {
    if (p <= 0) return false;
    mpfr_set_zero(out, 1);
    return true;
  }
  Mp a(mpfr_get_prec(x)), e(64);
  mpfr_abs(a, x, MPFR_RNDN);
  mpfr_set_d(e, p, MPFR_RNDN);
  mpfr_pow(out, a, e, MPFR_RNDN);
  if (mpfr_sgn(x) < 0) mpfr_neg(out, out, MPFR_RNDN);
  return true;
}

}  // namespace

TEST_CASE("x - x is exactly zero, also for derived forms") {
  UpwardRounding up;
  AffineNoiseScope scope(1);
  const Affine x = Affine::from_interval(Interval(opaque(0.1), opaque(0.7)), 0);
  const Interval d = (x - x).to_interval();
  REQUIRE(d.lower() == 0.0);
  REQUIRE(d.upper() == 0.0);
  const Affine y = exp(x) * sin(x) + x / opaque(3.0);
  REQUIRE(y.term_count() >= 2);
  const Interval e = (y - y).to_interval();
  REQUIRE(e.lower() == 0.0);
  REQUIRE(e.upper() == 0.0);
  REQUIRE((x + x - 2.0 * x).to_interval().upper() == 0.0);
}

TEST_CASE("x * (1 - x) over [0, 1] is tighter than interval arithmetic") {
  UpwardRounding up;
  AffineNoiseScope scope(1);
  const Interval box(0.0, 1.0);
  const Affine x = Affine::from_interval(box, 0);
  const Interval affine_range = (x * (1.0 - x)).to_interval();
  const Interval interval_range = box * (Interval(1.0) - box);
  INFO("affine " << format_interval(affine_range) << " interval " << format_interval(interval_range));
  REQUIRE(interval_range.lower() == 0.0);
  REQUIRE(interval_range.upper() == 1.0);
  // The true range [0, 0.25] is contained, and the enclosure is strictly tighter.
  REQUIRE(affine_range.lower() <= 0.0);
  REQUIRE(affine_range.upper() >= 0.25);
  REQUIRE(width(affine_range) < width(interval_range));
  REQUIRE(affine_range.lower() >= -1e-15);
  REQUIRE(affine_range.upper() <= 0.25 + 1e-15);
  // The same with Affine * Affine and with sqr: x - x^2.
  const Affine one_minus_x = Affine(1.0) - x;
  REQUIRE(width((x * one_minus_x).to_interval()) <= 0.25 + 1e-15);
  REQUIRE(width((x - sqr(x)).to_interval()) < 1.0);
}

TEST_CASE("linearisations keep the correlation (f(x) - slope * x is narrow)") {
  UpwardRounding up;
  AffineNoiseScope scope(1);
  struct Case {
    const char* name;
    Interval box;
    std::function<Affine(const Affine&)> f;
    double slope;
    double max_width;
  };
  const std::vector<Case> cases = {
      {"exp", Interval(0.0, 0.1), [](const Affine& x) { return exp(x); }, 1.0517, 2e-3},
      {"log", Interval(1.0, 1.1), [](const Affine& x) { return log(x); }, 0.953, 2e-3},
      {"sqrt", Interval(1.0, 1.1), [](const Affine& x) { return sqrt(x); }, 0.488, 1e-3},
      {"sin", Interval(-0.1, 0.1), [](const Affine& x) { return sin(x); }, 0.9983, 1e-3},
      {"cos", Interval(0.5, 0.6), [](const Affine& x) { return cos(x); }, -0.52247, 2e-3},
      {"tanh", Interval(-0.2, 0.2), [](const Affine& x) { return tanh(x); }, 0.987, 3e-3},
      {"sigmoid", Interval(-0.2, 0.2), [](const Affine& x) { return sigmoid(x); }, 0.2492, 1e-3},
      {"atan", Interval(0.5, 0.6), [](const Affine& x) { return atan(x); }, 0.76772, 1e-3},
      {"1/x", Interval(1.0, 1.1), [](const Affine& x) { return 1.0 / x; }, -0.909, 3e-3},
      {"spow 0.5", Interval(1.0, 1.1), [](const Affine& x) { return spow(x, 0.5); }, 0.488, 1e-3},
      {"pow_int 3", Interval(1.0, 1.1), [](const Affine& x) { return pow_int(x, 3); }, 3.31, 1e-2},
      {"abs", Interval(-0.1, 0.3), [](const Affine& x) { return abs(x); }, 0.5, 0.16},
  };
  for (const Case& c : cases) {
    const Affine x = Affine::from_interval(c.box, 0);
    const Affine fx = c.f(x);
    const Interval residual = (fx - c.slope * x).to_interval();
    INFO(c.name << ": f(x) - slope x in " << format_interval(residual) << ", f(x) in "
                << format_interval(fx.to_interval()));
    CHECK(width(residual) < c.max_width);
    CHECK(fx.coefficient(0) != 0.0);
  }
}

TEST_CASE("inclusion of exact values for every nonlinear function") {
  long total = 0;
  total += run_unary("sqr", random_range, [](const Affine& x) { return sqr(x); },
                     [](mpfr_ptr o, mpfr_ptr x) { return mpfr_sqr(o, x, MPFR_RNDN), true; }, 11);
  total += run_unary("sqrt", random_range, [](const Affine& x) { return sqrt(x); },
                     [](mpfr_ptr o, mpfr_ptr x) { return mpfr_sgn(x) >= 0 && (mpfr_sqrt(o, x, MPFR_RNDN), true); }, 12);
  total += run_unary("sqrt+", positive_range, [](const Affine& x) { return sqrt(x); },
                     [](mpfr_ptr o, mpfr_ptr x) { return mpfr_sgn(x) >= 0 && (mpfr_sqrt(o, x, MPFR_RNDN), true); }, 13);
  total += run_unary("exp", random_range, [](const Affine& x) { return exp(x); },
                     [](mpfr_ptr o, mpfr_ptr x) { return mpfr_exp(o, x, MPFR_RNDN), true; }, 14);
  total += run_unary("log", positive_range, [](const Affine& x) { return log(x); },
                     [](mpfr_ptr o, mpfr_ptr x) { return mpfr_sgn(x) > 0 && (mpfr_log(o, x, MPFR_RNDN), true); }, 15);
  total += run_unary("sin", random_range, [](const Affine& x) { return sin(x); },
                     [](mpfr_ptr o, mpfr_ptr x) { return mpfr_sin(o, x, MPFR_RNDN), true; }, 16);
  total += run_unary("cos", random_range, [](const Affine& x) { return cos(x); },
                     [](mpfr_ptr o, mpfr_ptr x) { return mpfr_cos(o, x, MPFR_RNDN), true; }, 17);
  total += run_unary("tan", random_range, [](const Affine& x) { return tan(x); },
                     [](mpfr_ptr o, mpfr_ptr x) { return mpfr_tan(o, x, MPFR_RNDN), true; }, 18, 400);
  total += run_unary("atan", random_range, [](const Affine& x) { return atan(x); },
                     [](mpfr_ptr o, mpfr_ptr x) { return mpfr_atan(o, x, MPFR_RNDN), true; }, 19);
  total += run_unary("tanh", random_range, [](const Affine& x) { return tanh(x); },
                     [](mpfr_ptr o, mpfr_ptr x) { return mpfr_tanh(o, x, MPFR_RNDN), true; }, 20);
  total += run_unary("sigmoid", random_range, [](const Affine& x) { return sigmoid(x); }, mp_sigmoid, 21);
  total += run_unary("abs", random_range, [](const Affine& x) { return abs(x); },
                     [](mpfr_ptr o, mpfr_ptr x) { return mpfr_abs(o, x, MPFR_RNDN), true; }, 22, 400);
  total += run_unary("sign", random_range, [](const Affine& x) { return sign(x); },
                     [](mpfr_ptr o, mpfr_ptr x) { return mpfr_set_si(o, mpfr_sgn(x), MPFR_RNDN), true; }, 23, 300);
  total += run_unary("1/x", nonzero_range, [](const Affine& x) { return 1.0 / x; },
                     [](mpfr_ptr o, mpfr_ptr x) { return !mpfr_zero_p(x) && (mpfr_ui_div(o, 1, x, MPFR_RNDN), true); }, 24);
  std::uint64_t seed = 100;
  for (double p : {0.5, 1.0 / 3.0, 0.7, 1.5, 2.5, 3.0, -0.5}) {
    total += run_unary("spow " + std::to_string(p), p < 0 ? nonzero_range : random_range,
                       [p](const Affine& x) { return spow(x, Affine(p)); },
                       [p](mpfr_ptr o, mpfr_ptr x) { return mp_spow(o, x, p); }, seed++, 500);
    total += run_unary("pow " + std::to_string(p), positive_range, [p](const Affine& x) { return pow(x, p); },
                       [p](mpfr_ptr o, mpfr_ptr x) {
                         if (mpfr_sgn(x) < 0 || (mpfr_zero_p(x) && p <= 0)) return false;
                         return mp_spow(o, x, p);
                       },
                       seed++, 400);
  }
  for (int n : {3, 4, 5, 7, -1, -2, -3}) {
    total += run_unary("pow_int " + std::to_string(n), n < 0 ? nonzero_range : random_range,
                       [n](const Affine& x) { return pow_int(x, n); },
                       [n](mpfr_ptr o, mpfr_ptr x) {
                         if (n < 0 && mpfr_zero_p(x)) return false;
                         return mpfr_pow_si(o, x, n, MPFR_RNDN), true;
                       },
                       seed++, 500);
  }
  INFO("total checks " << total);
  CHECK(total > 50000);
}

TEST_CASE("inclusion for compound expressions with shared symbols") {
  const std::vector<RangeMaker> xy = {random_range, nonzero_range};
  struct Case {
    const char* name;
    AffineFunction f;
    Reference ref;
  };
  const std::vector<Case> cases = {
      {"exp(x) sin(y) - x / y",
       [](const std::vector<Affine>& v) { return exp(v[0]) * sin(v[1]) - v[0] / v[1]; },
       [](mpfr_ptr o, const std::vector<mpfr_ptr>& v) {
         if (mpfr_zero_p(v[1])) return false;
         Mp a(kFunctionPrecision), b(kFunctionPrecision);
         mpfr_exp(a, v[0], MPFR_RNDN);
         mpfr_sin(b, v[1], MPFR_RNDN);
         mpfr_mul(a, a, b, MPFR_RNDN);
         mpfr_div(b, v[0], v[1], MPFR_RNDN);
         mpfr_sub(o, a, b, MPFR_RNDN);
         return true;
       }},
      {"sqrt(x^2 + y^2) - x y",
       [](const std::vector<Affine>& v) { return sqrt(sqr(v[0]) + v[1] * v[1]) - v[0] * v[1]; },
       [](mpfr_ptr o, const std::vector<mpfr_ptr>& v) {
         Mp a(kFunctionPrecision), b(kFunctionPrecision);
         mpfr_hypot(a, v[0], v[1], MPFR_RNDN);
         mpfr_mul(b, v[0], v[1], MPFR_RNDN);
         mpfr_sub(o, a, b, MPFR_RNDN);
         return true;
       }},
      {"tanh(x y) + sigmoid(x - y) * cos(y)",
       [](const std::vector<Affine>& v) { return tanh(v[0] * v[1]) + sigmoid(v[0] - v[1]) * cos(v[1]); },
       [](mpfr_ptr o, const std::vector<mpfr_ptr>& v) {
         Mp a(kExactPrecision), b(kFunctionPrecision), c(kFunctionPrecision);
         mpfr_mul(a, v[0], v[1], MPFR_RNDN);
         mpfr_tanh(b, a, MPFR_RNDN);
         mpfr_sub(a, v[0], v[1], MPFR_RNDN);
         mp_sigmoid(c, a);
         mpfr_cos(a, v[1], MPFR_RNDN);
         mpfr_mul(c, c, a, MPFR_RNDN);
         mpfr_add(o, b, c, MPFR_RNDN);
         return true;
       }},
      {"spow(x, 0.7) y - |x - y| + atan(x) / y",
       [](const std::vector<Affine>& v) { return spow(v[0], 0.7) * v[1] - abs(v[0] - v[1]) + atan(v[0]) / v[1]; },
       [](mpfr_ptr o, const std::vector<mpfr_ptr>& v) {
         if (mpfr_zero_p(v[1])) return false;
         Mp a(kFunctionPrecision), b(kExactPrecision), c(kFunctionPrecision);
         mp_spow(a, v[0], 0.7);
         mpfr_mul(a, a, v[1], MPFR_RNDN);
         mpfr_sub(b, v[0], v[1], MPFR_RNDN);
         mpfr_abs(b, b, MPFR_RNDN);
         mpfr_sub(a, a, b, MPFR_RNDN);
         mpfr_atan(c, v[0], MPFR_RNDN);
         mpfr_div(c, c, v[1], MPFR_RNDN);
         mpfr_add(o, a, c, MPFR_RNDN);
         return true;
       }},
      {"log(1 + x^2) (x - y) + pow(x^2 + 1, y) - min(x, y) max(x, y)",
       [](const std::vector<Affine>& v) {
         const Affine s = 1.0 + sqr(v[0]);
         return log(s) * (v[0] - v[1]) + pow(s, v[1] * 0.25) - min(v[0], v[1]) * max(v[0], v[1]);
       },
       [](mpfr_ptr o, const std::vector<mpfr_ptr>& v) {
         Mp s(kExactPrecision), a(kFunctionPrecision), b(kExactPrecision), c(kFunctionPrecision);
         mpfr_sqr(s, v[0], MPFR_RNDN);
         mpfr_add_ui(s, s, 1, MPFR_RNDN);
         mpfr_log(a, s, MPFR_RNDN);
         mpfr_sub(b, v[0], v[1], MPFR_RNDN);
         mpfr_mul(a, a, b, MPFR_RNDN);
         mpfr_mul_d(b, v[1], 0.25, MPFR_RNDN);
         mpfr_pow(c, s, b, MPFR_RNDN);
         mpfr_add(a, a, c, MPFR_RNDN);
         mpfr_mul(b, v[0], v[1], MPFR_RNDN);  // min * max = x y
         mpfr_sub(o, a, b, MPFR_RNDN);
         return true;
       }},
  };
  std::uint64_t seed = 500;
  long total = 0;
  for (const Case& c : cases) {
    const InclusionStats s = check_inclusion(xy, c.f, c.ref, 1000, 5, seed++);
    INFO(c.name << ": " << s.checks << " checks, " << s.skipped << " skipped; " << s.first_failure);
    CHECK(s.failures == 0);
    CHECK(s.checks >= 4000);
    total += s.checks;
  }
  INFO("total checks " << total);
  CHECK(total >= 20000);
}

TEST_CASE("rounding of coefficients is accounted for") {
  UpwardRounding up;
  AffineNoiseScope scope(1);
  // 0.1 * 3 (the double 0.1): the exact product is not a double.
  {
    const double tenth = opaque(0.1);
    const Interval p = (Affine(tenth) * opaque(3.0)).to_interval();
    REQUIRE(p.lower() < p.upper());
    NearestRounding nearest;
    Mp exact;
    mpfr_set_d(exact, tenth, MPFR_RNDN);
    mpfr_mul_ui(exact, exact, 3, MPFR_RNDN);
    REQUIRE(interval_contains(p, exact));
  }
  // 3/10 from the decimal enclosure of 0.1: 10 lo <= 3 <= 10 hi.
  {
    const Affine tenth = Affine::from_interval(enclose_decimal("0.1"));
    const Interval p = (tenth * 3.0).to_interval();
    const Interval s = (tenth + tenth + tenth).to_interval();
    NearestRounding nearest;
    for (const Interval& r : {p, s}) {
      Mp lo, hi;
      mpfr_set_d(lo, r.lower(), MPFR_RNDN);
      mpfr_mul_ui(lo, lo, 10, MPFR_RNDN);
      mpfr_set_d(hi, r.upper(), MPFR_RNDN);
      mpfr_mul_ui(hi, hi, 10, MPFR_RNDN);
      REQUIRE(mpfr_cmp_ui(lo, 3) <= 0);
      REQUIRE(mpfr_cmp_ui(hi, 3) >= 0);
    }
  }
  // Random doubles: + - * / of constants, and ten-fold sums, contain the exact rational results.
  std::mt19937_64 rng(7);
  long checks = 0, failures = 0;
  for (int k = 0; k < 3000; ++k) {
    double a, b;
    {
      NearestRounding nearest;
      std::uniform_real_distribution<double> u(-1.0, 1.0);
      a = u(rng) * std::pow(10.0, static_cast<int>(rng() % 13) - 6);
      b = u(rng) * std::pow(10.0, static_cast<int>(rng() % 13) - 6);
    }
    const Affine x(a);
    const Interval sum = (x + b).to_interval(), diff = (x - b).to_interval(), prod = (x * b).to_interval(),
                   quot = (x / b).to_interval(), rquot = (b / x).to_interval(), aprod = (x * Affine(b)).to_interval();
    Affine ten(0.0);
    for (int i = 0; i < 10; ++i) ten += x;
    const Interval tens = ten.to_interval();
    NearestRounding nearest;
    Mp e;
    auto check = [&](const Interval& r) {
      ++checks;
      if (!interval_contains(r, e)) ++failures;
    };
    mpfr_set_d(e, a, MPFR_RNDN);
    mpfr_add_d(e, e, b, MPFR_RNDN);
    check(sum);
    mpfr_set_d(e, a, MPFR_RNDN);
    mpfr_sub_d(e, e, b, MPFR_RNDN);
    check(diff);
    mpfr_set_d(e, a, MPFR_RNDN);
    mpfr_mul_d(e, e, b, MPFR_RNDN);
    check(prod);
    check(aprod);
    mpfr_set_d(e, a, MPFR_RNDN);
    mpfr_mul_ui(e, e, 10, MPFR_RNDN);
    check(tens);
    // Quotients: lo <= a/b <= hi via the directed-rounded quotient at high precision.
    for (int dir = 0; dir < 2; ++dir) {
      const Interval& r = dir == 0 ? quot : rquot;
      const double num = dir == 0 ? a : b, den = dir == 0 ? b : a;
      Mp n, d, q;
      mpfr_set_d(n, num, MPFR_RNDN);
      mpfr_set_d(d, den, MPFR_RNDN);
      mpfr_div(q, n, d, MPFR_RNDD);
      ++checks;
      if (!(mpfr_cmp_d(q, r.lower()) >= 0)) ++failures;
      mpfr_div(q, n, d, MPFR_RNDU);
      if (!(mpfr_cmp_d(q, r.upper()) <= 0)) ++failures;
    }
  }
  INFO(checks << " constant checks");
  REQUIRE(failures == 0);
  // Linear forms with rounded coefficients, checked jointly at exact rational points.
  const std::vector<RangeMaker> two = {random_range, random_range};
  const InclusionStats s = check_inclusion(
      two,
      [](const std::vector<Affine>& v) {
        return (v[0] * opaque(0.1) + opaque(0.7)) * opaque(3.3) - v[0] * opaque(0.33) + v[1] / opaque(3.0) -
               v[1] * v[0] * opaque(1.1);
      },
      [](mpfr_ptr o, const std::vector<mpfr_ptr>& v) {
        Mp a, b;
        mpfr_mul_d(a, v[0], 0.1, MPFR_RNDN);
        mpfr_add_d(a, a, 0.7, MPFR_RNDN);
        mpfr_mul_d(a, a, 3.3, MPFR_RNDN);
        mpfr_mul_d(b, v[0], 0.33, MPFR_RNDN);
        mpfr_sub(a, a, b, MPFR_RNDN);
        mpfr_div_d(b, v[1], 3.0, MPFR_RNDN);  // not exact: 2^-2400 relative, inside the slack
        mpfr_add(a, a, b, MPFR_RNDN);
        mpfr_mul(b, v[1], v[0], MPFR_RNDN);
        mpfr_mul_d(b, b, 1.1, MPFR_RNDN);
        mpfr_sub(o, a, b, MPFR_RNDN);
        return true;
      },
      2000, 4, 99);
  INFO(s.checks << " joint checks; " << s.first_failure);
  REQUIRE(s.failures == 0);
}

TEST_CASE("domains, empty and unbounded forms") {
  UpwardRounding up;
  AffineNoiseScope scope(1);
  const Interval r = sqrt(Affine::from_interval(Interval(-1.0, 4.0), 0)).to_interval();
  INFO("sqrt over [-1, 4]: " << format_interval(r));
  REQUIRE(r.lower() <= 0.0);
  REQUIRE(r.upper() >= 2.0);
  REQUIRE(r.lower() >= -1e-12);
  REQUIRE(r.upper() <= 2.0 + 1e-12);
  const Affine neg = Affine::from_interval(Interval(-2.0, -1.0), 0);
  REQUIRE(log(neg).is_empty());
  REQUIRE(sqrt(neg).is_empty());
  REQUIRE(is_empty(to_interval(exp(log(neg)) + 1.0)));
  REQUIRE((log(neg) * neg).is_empty());
  REQUIRE(pow(neg, 0.5).is_empty());
  // log over [-1, 2]: the valid part (0, 2], unbounded below.
  const Affine partly = log(Affine::from_interval(Interval(-1.0, 2.0), 0));
  REQUIRE(partly.is_unbounded());
  REQUIRE(partly.to_interval().lower() == -kInf);
  REQUIRE(partly.to_interval().upper() >= std::log(2.0));
  // Unbounded inputs fall back to intervals and may become bounded again.
  const Affine big = Affine::from_interval(Interval(1.0, kInf));
  REQUIRE(big.is_unbounded());
  REQUIRE(big.to_interval().lower() == 1.0);
  REQUIRE(big.to_interval().upper() == kInf);
  const Affine inv = 1.0 / big;
  REQUIRE(inv.is_bounded());
  REQUIRE(inv.to_interval().lower() <= 0.0);
  REQUIRE(inv.to_interval().upper() >= 1.0);
  const Affine e = exp(-big);
  REQUIRE(e.is_bounded());
  REQUIRE(e.to_interval().upper() <= 0.4);
  // Division by a form whose range contains 0: interval division (set semantics).
  const Affine x = Affine::from_interval(Interval(1.0, 2.0), 0);
  const Affine q = x / Affine::from_interval(Interval(0.0, 4.0));
  REQUIRE(q.to_interval().lower() == 0.25);
  REQUIRE(q.to_interval().upper() == kInf);
  REQUIRE((x / Affine(0.0)).is_empty());
  REQUIRE((x / 0.0).is_empty());
  REQUIRE((Affine(0.0) / Affine(0.0)).is_empty());
  // A numerator with a zero bound over a divisor touching 0 from one side: a ray (IEEE 1788).
  const Affine a = Affine::from_interval(Interval(-1.0, 0.0), 0);
  const Interval ray = (a / Affine::from_interval(Interval(0.0, 1.0))).to_interval();
  REQUIRE(ray.lower() == -kInf);
  REQUIRE(ray.upper() == 0.0);
  const Interval ray2 = (a / Affine::from_interval(Interval(-1.0, 0.0))).to_interval();
  REQUIRE(ray2.lower() == 0.0);
  REQUIRE(ray2.upper() == kInf);
  // Overflow becomes the interval fallback, never a wrong finite form.
  const Affine huge = Affine::from_interval(Interval(1e300, 1.5e300));
  const Interval hh = (huge * huge).to_interval();
  REQUIRE(hh.upper() == kInf);
  REQUIRE(hh.lower() >= 1e300);
  REQUIRE(exp(Affine::from_interval(Interval(700.0, 800.0))).to_interval().upper() == kInf);
  // Empty and NaN constants.
  REQUIRE(Affine(std::numeric_limits<double>::quiet_NaN()).is_empty());
  REQUIRE((Affine::empty() + x).is_empty());
  REQUIRE(Affine::from_interval(Interval(3.0)).is_constant());
  REQUIRE(Affine::from_interval(empty_interval()).is_empty());
  // min / max / sign with ordered ranges return exact results.
  const Affine y = Affine::from_interval(Interval(3.0, 5.0), 1);
  REQUIRE(min(x, y).coefficient(0) == x.coefficient(0));
  REQUIRE(max(x, y).coefficient(1) == y.coefficient(1));
  REQUIRE(sign(x).is_constant());
  REQUIRE(sign(-x).center() == -1.0);
  REQUIRE(abs(-x).coefficient(0) == x.coefficient(0));
  const Interval s = sign(Affine::from_interval(Interval(-1.0, 2.0))).to_interval();
  REQUIRE(s.lower() == -1.0);
  REQUIRE(s.upper() == 1.0);
}

TEST_CASE("the term cap merges small terms soundly") {
  constexpr std::size_t kInputs = 8;
  std::vector<RangeMaker> makers(kInputs, random_range);
  // Sums, products and sines of eight inputs create many terms.
  AffineFunction f = [](const std::vector<Affine>& v) {
    Affine acc(0.0);
    for (std::size_t i = 0; i < v.size(); ++i) acc += v[i] * opaque(0.125 * static_cast<double>(i + 1)) + sin(v[i]);
    return acc * v[0] - exp(v[1] * opaque(0.1)) * v[2];
  };
  Reference ref = [](mpfr_ptr o, const std::vector<mpfr_ptr>& v) {
    Mp acc(kFunctionPrecision), t(kFunctionPrecision), s(kFunctionPrecision);
    mpfr_set_zero(acc, 1);
    for (std::size_t i = 0; i < v.size(); ++i) {
      mpfr_mul_d(t, v[i], 0.125 * static_cast<double>(i + 1), MPFR_RNDN);
      mpfr_sin(s, v[i], MPFR_RNDN);
      mpfr_add(t, t, s, MPFR_RNDN);
      mpfr_add(acc, acc, t, MPFR_RNDN);
    }
    mpfr_mul(acc, acc, v[0], MPFR_RNDN);
    mpfr_mul_d(t, v[1], 0.1, MPFR_RNDN);
    mpfr_exp(t, t, MPFR_RNDN);
    mpfr_mul(t, t, v[2], MPFR_RNDN);
    mpfr_sub(o, acc, t, MPFR_RNDN);
    return true;
  };
  std::size_t uncapped_terms = 0;
  {
    UpwardRounding up;
    AffineNoiseScope scope(kInputs);
    std::vector<Affine> in;
    for (std::size_t i = 0; i < kInputs; ++i)
      in.push_back(Affine::from_interval(Interval(0.5, 1.5) + Interval(0.25 * static_cast<double>(i)), i));
    uncapped_terms = f(in).term_count();
    AffineTermLimit limit(5);
    const Affine capped = f(in);
    REQUIRE(capped.term_count() <= 5);
    REQUIRE(capped.term_count() < uncapped_terms);
    const Affine c2 = f(in).condensed(1);
    REQUIRE(c2.term_count() == 1);
  }
  REQUIRE(max_affine_terms() == kDefaultMaxAffineTerms);
  for (std::size_t cap : {3u, 5u, 12u}) {
    AffineTermLimit limit(cap);
    const AffineFunction capped = [&](const std::vector<Affine>& v) {
      const Affine z = f(v);
      CHECK(z.term_count() <= cap);
      return z;
    };
    const InclusionStats s = check_inclusion(makers, capped, ref, 300, 4, 1000 + cap);
    INFO("cap " << cap << ": " << s.checks << " checks; " << s.first_failure);
    REQUIRE(s.failures == 0);
  }
}

namespace {

// A deterministic computation: the same inputs and scope give bitwise equal forms.
Affine thread_workload() {
  UpwardRounding up;
  AffineNoiseScope scope(3);
  const Affine x = Affine::from_interval(Interval(0.1, 0.3), 0);
  const Affine y = Affine::from_interval(Interval(1.0, 1.2), 1);
  const Affine z = Affine::from_interval(Interval(-0.5, 0.5), 2);
  Affine acc(0.0);
  for (int i = 0; i < 200; ++i) acc = tanh(acc * 0.5 + exp(x) * sin(y * z) - x / y + sqr(z) * 0.01 * i);
  return acc;
}

bool bitwise_equal(const Affine& a, const Affine& b) {
  if (a.state() != b.state() || a.term_count() != b.term_count()) return false;
  const double ca = a.center(), cb = b.center();
  if (std::memcmp(&ca, &cb, sizeof ca) != 0) return false;
  for (std::size_t i = 0; i < a.term_count(); ++i) {
    if (a.terms()[i].index != b.terms()[i].index) return false;
    const double ta = a.terms()[i].coefficient, tb = b.terms()[i].coefficient;
    if (std::memcmp(&ta, &tb, sizeof ta) != 0) return false;
  }
  return true;
}

}  // namespace

TEST_CASE("noise symbols are per thread and scoped: concurrent evaluations agree bitwise") {
  const NoiseIndex before = next_noise_index();
  const Affine reference = thread_workload();
  REQUIRE(next_noise_index() == before);  // the scope restored the counter
  REQUIRE(reference.is_bounded());
  REQUIRE(reference.term_count() > 3);
  constexpr int kThreads = 4;
  std::vector<Affine> results(kThreads);
  std::vector<std::thread> threads;
  for (int t = 0; t < kThreads; ++t)
    threads.emplace_back([&results, t] {
      for (int repeat = 0; repeat < 3; ++repeat) results[t] = thread_workload();
      mpfr_free_cache();  // MPFR's per-thread constant caches
    });
  for (std::thread& th : threads) th.join();
  for (int t = 0; t < kThreads; ++t) {
    INFO("thread " << t);
    CHECK(bitwise_equal(results[t], reference));
  }
  // Fresh symbols restart at the scope's start.
  UpwardRounding up;
  {
    AffineNoiseScope scope(42);
    REQUIRE(Affine::from_interval(Interval(0.0, 1.0)).terms()[0].index == 42);
    REQUIRE(next_noise_index() == 43);
  }
  REQUIRE(next_noise_index() == before);
}

TEST_CASE("Eigen matrices of affine forms") {
  UpwardRounding up;
  AffineNoiseScope scope(2);
  Eigen::Matrix<Interval, 2, 1> box;
  box << Interval(0.0, 1.0), Interval(-1.0, 1.0);
  const Eigen::Matrix<Affine, 2, 1> v = affine_inputs(box);
  Eigen::Matrix<Affine, 2, 2> a;
  a << Affine(1.0), Affine(2.0), v(0), Affine(-1.0);
  // Affine matrix times affine vector; the shared symbol of v(0) keeps x - x = 0.
  const Eigen::Matrix<Affine, 2, 1> av = a * v;
  Eigen::Matrix<Affine, 1, 2> diff_row;
  diff_row << Affine(1.0), Affine(-1.0);
  const Eigen::Matrix<Affine, 2, 1> same(v(0), v(0));
  const Affine zero = (diff_row * same)(0);
  REQUIRE(zero.to_interval().lower() == 0.0);
  REQUIRE(zero.to_interval().upper() == 0.0);
  // Affine matrix times point vector (cast and mixed), scalar times matrix, transposes.
  const Eigen::Vector2d p(0.5, -0.25);
  const Eigen::Matrix<Affine, 2, 1> ap = a * p.cast<Affine>();
  const Eigen::Matrix<Affine, 2, 1> ap_mixed = a * p;
  const Eigen::Matrix<Affine, 2, 2> scaled = 2.0 * a;
  const Eigen::Matrix<Affine, 2, 2> scaled_right = a * 2.0;
  const Eigen::Matrix<Affine, 2, 2> ata = a.transpose() * a;
  const AffineMatrix dyn = AffineMatrix(a) * AffineMatrix(a.transpose());
  const auto ranges = to_interval_matrix(ata);
  // Entry (0, 0) of a^T a is 1 + x^2 with x in [0, 1].
  REQUIRE(ranges(0, 0).lower() <= 1.0);
  REQUIRE(ranges(0, 0).upper() >= 2.0);
  REQUIRE(ranges(0, 0).upper() <= 2.5);
  REQUIRE(dyn.rows() == 2);
  REQUIRE(contains(ap(0).to_interval(), 0.0));  // 0.5 - 0.5
  REQUIRE(contains(ap_mixed(1).to_interval(), 0.25 + 0.25));  // x = 0.5
  REQUIRE(scaled(1, 1).center() == -2.0);
  REQUIRE(scaled_right(0, 1).center() == 4.0);
  // (a v)(1) = x^2 - y over x in [0, 1], y in [-1, 1].
  const Interval r = av(1).to_interval();
  REQUIRE(r.lower() <= -1.0);
  REQUIRE(r.upper() >= 2.0);
  REQUIRE(width(r) <= 3.5);
  const Affine total = av.sum();
  REQUIRE(total.is_bounded());
}
