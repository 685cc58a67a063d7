// The branch-free interval operations of the tape (numerics/interval_branch_free.hpp) against
// Boost.Interval's operators: the same set for every pair of special operands (infinities, the
// largest double, zeros of both signs, subnormals, the empty set) and for random ones, and the
// interval tape of a polynomial, whose instructions use them, encloses its MPFR value.
#include <catch2/catch.hpp>

#include <cmath>
#include <limits>
#include <random>
#include <sstream>
#include <vector>

#include "numerics/expression.hpp"
#include "numerics/interval_branch_free.hpp"
#include "numerics/mpfr_scalar.hpp"
#include "numerics/rounding.hpp"
#include "numerics/tape.hpp"

using namespace sliver;

namespace {

constexpr double kMax = std::numeric_limits<double>::max();
constexpr double kTiny = std::numeric_limits<double>::denorm_min();

// Equal as sets (a zero's sign aside).
bool same_set(const Interval& x, const Interval& y) {
  if (is_empty(x) || is_empty(y)) return is_empty(x) && is_empty(y);
  return x.lower() == y.lower() && x.upper() == y.upper();
}

std::string show(const Interval& x) {
  std::ostringstream s;
  s.precision(17);
  s << "[" << x.lower() << ", " << x.upper() << "]";
  return s.str();
}

// Every interval with bounds from the special values (lower <= upper), and the empty set.
std::vector<Interval> special_operands() {
  const std::vector<double> v = {-kInf, -kMax, -3.0, -1.0, -kTiny, -0.0, 0.0, kTiny, 0.5, 1.0, 3.0, kMax, kInf};
  std::vector<Interval> out;
  for (double l : v)
    for (double h : v)
      if (l <= h) out.emplace_back(l, h);
  out.push_back(empty_interval());
  return out;
}

}  // namespace

TEST_CASE("branch-free interval operations give Boost's sets on special operands") {
  UpwardRounding up;
  const std::vector<Interval> ops = special_operands();
  for (const Interval& a : ops) {
    INFO("a = " << show(a));
    CHECK(same_set(branch_free::neg(a), -a));
    CHECK(same_set(branch_free::sqr(a), sqr(a)));
    for (const Interval& b : ops) {
      INFO("b = " << show(b));
      CHECK(same_set(branch_free::add(a, b), a + b));
      CHECK(same_set(branch_free::sub(a, b), a - b));
      CHECK(same_set(branch_free::mul(a, b), a * b));
    }
  }
}

TEST_CASE("branch-free interval operations give Boost's sets on random operands") {
  UpwardRounding up;
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::uniform_int_distribution<int> e(-30, 30);
  auto random_interval = [&] {
    const double x = std::ldexp(u(rng), e(rng)), y = std::ldexp(u(rng), e(rng));
    return Interval(std::min(x, y), std::max(x, y));
  };
  for (int k = 0; k < 20000; ++k) {
    const Interval a = random_interval(), b = random_interval();
    INFO("a = " << show(a) << " b = " << show(b));
    REQUIRE(same_set(branch_free::mul(a, b), a * b));
    REQUIRE(same_set(branch_free::add(a, b), a + b));
    REQUIRE(same_set(branch_free::sub(a, b), a - b));
    REQUIRE(same_set(branch_free::sqr(a), sqr(a)));
  }
}

TEST_CASE("the interval tape of a polynomial encloses its value at 256 bits") {
  const expr::Expr f = expr::parse_expression("(x - 0.3)*y^2 - x*(y + 1)*(x - y) + 0.7*x^2*y - y", {"x", "y"});
  const expr::Tape tape = expr::Tape::compile({f}, 2);
  std::mt19937_64 rng(12);
  std::uniform_real_distribution<double> u(-2.0, 2.0);
  for (int k = 0; k < 500; ++k) {
    const double x = u(rng), y = u(rng);
    Interval at;
    {
      UpwardRounding up;
      expr::Workspace<Interval> ws;
      const std::vector<Interval> in = {Interval(x), Interval(y)};
      tape.evaluate(in.data(), &at, ws);
    }
    MpfrPrecision p(256);
    const MpfrFloat X(x), Y(y), c03 = MpfrFloat(3) / 10, c07 = MpfrFloat(7) / 10;
    const MpfrFloat exact = (X - c03) * Y * Y - X * (Y + 1) * (X - Y) + c07 * X * X * Y - Y;
    INFO("x = " << x << " y = " << y << " tape " << show(at));
    REQUIRE(MpfrFloat(at.lower()) <= exact);
    REQUIRE(exact <= MpfrFloat(at.upper()));
  }
}
