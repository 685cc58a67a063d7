// DenseAffine (one coefficient per input symbol plus one accumulated error): inclusion of the exact
// values (MPFR reference at the same input symbols, sampled at corners and random points), for
// polynomials, their symbolic gradients, and the functions that go through sliver::Affine; the
// correlations it must keep (x - x = 0, x (1 - x) tighter than intervals); and bad states.
#include <catch2/catch.hpp>

#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "numerics/affine_dense.hpp"
#include "numerics/decimal.hpp"
#include "numerics/expression.hpp"
#include "numerics/mpfr_scalar.hpp"
#include "numerics/tape.hpp"

using namespace sliver;

namespace {

struct Stats {
  int checks = 0, failures = 0;
  std::string first_failure;
};

// For random boxes and random symbol values eps (corners first), checks that the exact value at
// x_i = c_i + r_i eps_i lies in z0 + sum z_i eps_i +- e, and in to_interval().
Stats check(const std::string& text, const std::vector<std::pair<double, double>>& ranges, int boxes, int points,
            std::uint64_t seed) {
  const std::vector<std::string> names = {"x", "y", "z"};
  const std::size_t n = ranges.size();
  const std::vector<std::string> vars(names.begin(), names.begin() + static_cast<std::ptrdiff_t>(n));
  const expr::Tape tape = expr::Tape::compile({expr::parse_expression(text, vars)}, static_cast<int>(n));
  expr::Workspace<DenseAffine> ws;
  MpfrPrecision precision(1200);
  Stats stats;
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u01(0.0, 1.0), u(-1.0, 1.0);
  for (int b = 0; b < boxes; ++b) {
    std::vector<DenseAffine> inputs(n);
    DenseAffine z;
    Interval zr;
    {
      UpwardRounding up;
      for (std::size_t i = 0; i < n; ++i) {
        const auto [lo, hi] = ranges[i];
        double a = lo + (hi - lo) * u01(rng), w = (hi - lo) * u01(rng) * (b % 3 == 0 ? 1e-6 : 0.5);
        const Interval side(a, std::min(hi, a + w), true);
        inputs[i] = DenseAffine::input(side, i);
      }
      tape.evaluate(inputs.data(), &z, ws);
      zr = z.to_interval();
    }
    if (!z.is_bounded()) continue;
    for (int p = 0; p < points; ++p) {
      std::vector<double> eps(n);
      for (std::size_t i = 0; i < n; ++i) eps[i] = p < 2 ? (p == 0 ? -1.0 : 1.0) : (p == 2 ? 0.0 : u(rng));
      std::vector<MpfrFloat> x(n);
      for (std::size_t i = 0; i < n; ++i) x[i] = MpfrFloat(inputs[i].center()) + MpfrFloat(inputs[i].coefficient(i)) * eps[i];
      std::vector<MpfrFloat> out = tape.evaluate<MpfrFloat>(x);
      if (boost::multiprecision::isnan(out[0])) continue;
      MpfrFloat linear = z.center();
      for (std::size_t i = 0; i < n; ++i) linear += MpfrFloat(z.coefficient(i)) * eps[i];
      // Slack far below one ulp of the result: the reference itself is rounded at 1200 bits.
      const MpfrFloat slack = (abs(out[0]) + 1) * MpfrFloat(std::ldexp(1.0, -900));
      ++stats.checks;
      const bool joint = abs(out[0] - linear) <= MpfrFloat(z.error()) + slack;
      const bool in_range = out[0] >= MpfrFloat(zr.lower()) - slack && out[0] <= MpfrFloat(zr.upper()) + slack;
      if (!joint || !in_range) {
        if (stats.failures++ == 0)
          stats.first_failure = text + ": box " + std::to_string(b) + " result " + format_interval(zr) +
                                " reference " + format_double(static_cast<double>(out[0]));
      }
    }
  }
  return stats;
}

}  // namespace

TEST_CASE("DenseAffine encloses exact values of polynomials") {
  const std::vector<std::pair<double, double>> r3 = {{-1.5, 1.5}, {-1.2, 1.3}, {-0.9, 1.1}};
  for (const char* text : {"x*y - y*z + 0.1*x", "x^3 + 0.3*y^2*z - 1.5*x*y + 0.7", "(x - y)^2 - x*x + 2*x*y - y*y",
                           "x^4 - 3*x^2*y^2 + z^4 - 0.2", "x^5 - y^6 + z^7", "(x + 0.1)*(y - 0.3)*(z + 1/3)",
                           "-x - (-y) - z*z*z*z"}) {
    const Stats s = check(text, r3, 60, 12, 11);
    INFO(s.first_failure);
    CHECK(s.checks > 300);
    CHECK(s.failures == 0);
  }
}

TEST_CASE("DenseAffine encloses exact values of functions evaluated through Affine") {
  const std::vector<std::pair<double, double>> pos = {{0.1, 3.0}, {0.2, 2.0}};
  const std::vector<std::pair<double, double>> any = {{-2.0, 2.0}, {-1.5, 1.5}};
  for (const char* text : {"sqrt(x) * y", "log(x + y)", "exp(x - y) / (y + 1)", "x^y", "x / y - y / x"}) {
    const Stats s = check(text, pos, 40, 10, 12);
    INFO(s.first_failure);
    CHECK(s.checks > 150);
    CHECK(s.failures == 0);
  }
  for (const char* text : {"sin(x) * cos(y)", "tanh(x*y) + atan(x)", "abs(x) - abs(y)", "min(x, y) + max(x, 0.5)",
                           "sign(x) * y^2", "sigmoid(x - y)"}) {
    const Stats s = check(text, any, 40, 10, 13);
    INFO(s.first_failure);
    CHECK(s.checks > 150);
    CHECK(s.failures == 0);
  }
}

TEST_CASE("DenseAffine keeps the input correlations") {
  UpwardRounding up;
  const DenseAffine x = DenseAffine::input(Interval(0.0, 1.0), 0);
  const Interval d = (x - x).to_interval();
  CHECK(d.lower() == 0.0);
  CHECK(d.upper() == 0.0);
  // x (1 - x) over [0, 1]: the range is [0, 0.25]; intervals give [0, 1].
  const Interval q = (x * (DenseAffine(1.0) - x)).to_interval();
  CHECK(q.lower() <= 0.0);
  CHECK(q.upper() >= 0.25);
  CHECK(q.upper() <= 0.51);
  // Two symbols: (x + y) - (y + x) is exactly zero, x*y keeps a bounded error.
  const DenseAffine y = DenseAffine::input(Interval(-1.0, 3.0), 1);
  const Interval s = ((x + y) - (y + x)).to_interval();
  CHECK(s.lower() == 0.0);
  CHECK(s.upper() == 0.0);
}

TEST_CASE("DenseAffine states: empty, unbounded, out-of-range symbols") {
  UpwardRounding up;
  CHECK(DenseAffine::from_interval(empty_interval()).is_empty());
  CHECK(is_empty((DenseAffine::from_interval(empty_interval()) + DenseAffine(1.0)).to_interval()));
  const DenseAffine big = DenseAffine::from_interval(Interval(0.0, kInf));
  CHECK(big.state() == DenseAffine::State::interval);
  const Interval r = (big * DenseAffine(2.0) + DenseAffine(1.0)).to_interval();
  CHECK(r.lower() <= 1.0);
  CHECK(r.upper() == kInf);
  CHECK(log(DenseAffine::from_interval(Interval(-2.0, -1.0))).is_empty());
  CHECK_THROWS_AS(DenseAffine::input(Interval(0.0, 1.0), DenseAffine::kMaxSymbols), std::invalid_argument);
  // Overflow of a coefficient falls back to the (sound) interval result.
  const DenseAffine h = DenseAffine::input(Interval(1e300, 1.5e300), 0);
  const Interval hh = (h * h).to_interval();
  CHECK(hh.upper() == kInf);
}

// A product with a factor that has no input symbol takes a shorter path; it must give the very
// numbers of the general formula (the same factor carrying explicit zero coefficients), so that
// verification results do not depend on which path ran.
TEST_CASE("DenseAffine product by a constant equals the general product bit for bit") {
  UpwardRounding up;
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-3.0, 3.0), w(0.0, 0.5);
  const DenseAffine zero_slot = DenseAffine::input(Interval(-1.0, 1.0), 5) - DenseAffine::input(Interval(-1.0, 1.0), 5);
  REQUIRE(zero_slot.size() == 6);
  int compared = 0;
  for (int trial = 0; trial < 300; ++trial) {
    const double lo = u(rng);
    const DenseAffine a = DenseAffine::input(Interval(lo, lo + 0.01 + w(rng)), 0);
    const DenseAffine b = DenseAffine::input(Interval(-w(rng) - 0.1, w(rng) + 0.1), 2);
    const DenseAffine x = trial % 3 == 0 ? a : (trial % 3 == 1 ? a * b + a : sqr(a) * b - b);
    const double c = u(rng);
    // An exact constant, one with an error term (a decimal's enclosure), and a zero.
    const DenseAffine k = trial % 4 == 3 ? DenseAffine(0.0)
                          : trial % 2 ? DenseAffine(c)
                                      : DenseAffine::from_interval(Interval(c, c + w(rng) * 1e-9, true));
    const DenseAffine k_general = k + zero_slot;  // same center and error, six coefficient slots
    REQUIRE(k.size() == 0);
    REQUIRE(k_general.size() == 6);
    REQUIRE(k_general.center() == k.center());
    REQUIRE(k_general.error() == k.error());
    REQUIRE(x.is_bounded());
    for (const auto& [fast, general] : {std::pair{x * k, x * k_general}, std::pair{k * x, k_general * x}}) {
      REQUIRE(fast.is_bounded());
      CHECK(fast.center() == general.center());
      CHECK(fast.error() == general.error());
      for (std::size_t i = 0; i < DenseAffine::kMaxSymbols; ++i) CHECK(fast.coefficient(i) == general.coefficient(i));
      ++compared;
    }
  }
  CHECK(compared == 600);
}
