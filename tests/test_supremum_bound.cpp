// bound_supremum: rigorous bounds on the maximum of an expression over a box (known maxima, dense-grid
// comparisons, the box budget, partial domains, bad input, caller rounding modes).
#include <catch2/catch.hpp>

#include <cfenv>
#include <cmath>
#include <stdexcept>

#include "numerics/expression.hpp"
#include "numerics/rounding.hpp"
#include "numerics/tape.hpp"
#include "verify/supremum_bound.hpp"

using namespace sliver;
using namespace sliver::verify;

namespace {

expr::Tape tape_of(const std::string& text) {
  return expr::Tape::compile({expr::parse_expression(text, {"x", "y"})}, 2);
}

Box box_of(double x_lo, double x_hi, double y_lo, double y_hi) {
  UpwardRounding up;
  return {Interval(x_lo, x_hi), Interval(y_lo, y_hi)};
}

bool inside(const Box& box, const std::vector<double>& point) {
  if (point.size() != box.size()) return false;
  for (std::size_t i = 0; i < box.size(); ++i)
    if (!contains(box[i], point[i])) return false;
  return true;
}

// Max of f over an n x n grid of the box (corners included), in double: a reference, not a bound.
template <class F>
double grid_max(const Box& box, int n, F f) {
  double best = -kInf;
  for (int i = 0; i <= n; ++i)
    for (int j = 0; j <= n; ++j) {
      const double x = box[0].lower() + (box[0].upper() - box[0].lower()) * i / n;
      const double y = box[1].lower() + (box[1].upper() - box[1].lower()) * j / n;
      best = std::max(best, f(x, y));
    }
  return best;
}

void check_gap(const SupremumBound& r, double tolerance) {
  CHECK(r.converged);
  CHECK(r.upper - r.lower <= tolerance * std::max(1.0, std::abs(r.upper)));
}

}  // namespace

TEST_CASE("sup of x*(1-x) over [0,1] is 1/4") {
  const Box box = box_of(0, 1, 0, 0);  // y degenerate: never split
  const SupremumBound r = bound_supremum(tape_of("x*(1-x)"), box, false);
  CHECK(r.lower <= 0.25);
  CHECK(r.upper >= 0.25);
  check_gap(r, 1e-6);
  CHECK(r.lower > 0.25 - 1e-6);
  CHECK(inside(box, r.argmax));
  CHECK(r.boxes > 1);
  CHECK(r.boxes <= SupremumOptions{}.max_boxes);
}

TEST_CASE("sup |x*y + 0.5*x| over [-1,2]x[-3,1] is 5, at the corner (2,-3)") {
  const Box box = box_of(-1, 2, -3, 1);
  const SupremumBound r = bound_supremum(tape_of("x*y + 0.5*x"), box, true);
  const double grid = grid_max(box, 300, [](double x, double y) { return std::abs(x * y + 0.5 * x); });
  CHECK(grid == 5.0);  // the corner is on the grid and exact in double
  CHECK(grid <= r.upper + 1e-12);
  CHECK(r.lower <= 5.0);
  CHECK(r.upper >= 5.0);
  check_gap(r, 1e-6);
  CHECK(inside(box, r.argmax));
  CHECK(std::abs(r.argmax[0] - 2) < 1e-3);
  CHECK(std::abs(r.argmax[1] + 3) < 1e-3);

  SECTION("without the absolute value the max is 3, at (2, 1)") {
    const SupremumBound s = bound_supremum(tape_of("x*y + 0.5*x"), box, false);
    CHECK(s.lower <= 3.0);
    CHECK(s.upper >= 3.0);
    check_gap(s, 1e-6);
  }
}

TEST_CASE("sin(x)+cos(y): the upper bound is above every grid value") {
  const Box box = box_of(-2, 3, -1, 4);
  const SupremumBound r = bound_supremum(tape_of("sin(x) + cos(y)"), box, false);
  const double grid = grid_max(box, 400, [](double x, double y) {
    NearestRounding nearest;  // libm in its own mode (a reference value only)
    return std::sin(x) + std::cos(y);
  });
  CHECK(grid <= r.upper + 1e-12);
  CHECK(r.lower <= r.upper);
  CHECK(r.lower <= 2.0);  // the true max, at (pi/2, 0)
  CHECK(r.upper >= 2.0);
  check_gap(r, 1e-6);
  CHECK(inside(box, r.argmax));
}

TEST_CASE("a small box budget stops early with valid bounds") {
  SupremumOptions options;
  options.max_boxes = 3;
  const SupremumBound r = bound_supremum(tape_of("x*(1-x)"), box_of(0, 1, 0, 0), false, options);
  CHECK_FALSE(r.converged);
  CHECK(r.boxes <= 3);
  CHECK(r.lower <= 0.25);
  CHECK(r.upper >= 0.25);
  CHECK(r.upper > r.lower);

  SECTION("min_width stops splitting: not converged, bounds still valid") {
    SupremumOptions coarse;
    coarse.min_width = 0.1;
    const SupremumBound c = bound_supremum(tape_of("x*(1-x)"), box_of(0, 1, 0, 0), false, coarse);
    CHECK_FALSE(c.converged);
    CHECK(c.boxes < 100);
    CHECK(c.lower <= 0.25);
    CHECK(c.upper >= 0.25);
  }
}

TEST_CASE("bad input throws std::invalid_argument") {
  const expr::Tape tape = tape_of("x + y");
  Box one_side;
  Box with_empty;
  {
    UpwardRounding up;
    one_side = {Interval(0, 1)};
    with_empty = {Interval(0, 1), empty_interval()};
  }
  CHECK_THROWS_AS(bound_supremum(tape, one_side, false), std::invalid_argument);
  CHECK_THROWS_AS(bound_supremum(tape, with_empty, false), std::invalid_argument);
  SupremumOptions negative;
  negative.relative_tolerance = -1;
  CHECK_THROWS_AS(bound_supremum(tape, box_of(0, 1, 0, 1), false, negative), std::invalid_argument);
}

TEST_CASE("partial domains: the bound covers the points where e is defined") {
  SECTION("sqrt(x) over [-1, 4]: sup 2") {
    const Box box = box_of(-1, 4, 0, 0);
    const SupremumBound r = bound_supremum(tape_of("sqrt(x)"), box, false);
    CHECK(r.upper >= 2.0);
    CHECK(r.lower <= 2.0);
    CHECK(r.lower > 1.99);
    check_gap(r, 1e-6);
    REQUIRE(inside(box, r.argmax));
    CHECK(r.argmax[0] >= 0);
  }
  SECTION("sqrt(x) over [-2, -1]: defined nowhere, sup -inf") {
    const SupremumBound r = bound_supremum(tape_of("sqrt(x)"), box_of(-2, -1, 0, 0), false);
    CHECK(r.upper == -kInf);
    CHECK(r.lower == -kInf);
    CHECK(r.argmax.empty());
    CHECK(r.converged);
  }
  SECTION("1/x over [-1, 1]: unbounded, upper stays +inf and nothing is NaN") {
    SupremumOptions options;
    options.max_boxes = 3000;
    const SupremumBound r = bound_supremum(tape_of("1/x"), box_of(-1, 1, 0, 0), false, options);
    CHECK(r.upper == kInf);
    CHECK(std::isfinite(r.lower));
    CHECK(r.lower >= 2.0);  // 1/x at x = 0.5 already
    CHECK_FALSE(r.converged);
    CHECK(r.boxes <= 3000);
  }
}

TEST_CASE("sound in any caller rounding mode, and the mode is restored") {
  const expr::Tape tape = tape_of("x*(1-x)");
  const Box box = box_of(0, 1, 0, 0);
  for (int mode : {FE_DOWNWARD, FE_TOWARDZERO, FE_UPWARD, FE_TONEAREST}) {
    const int saved = std::fegetround();
    std::fesetround(mode);
    const SupremumBound r = bound_supremum(tape, box, false);
    const int after = std::fegetround();
    std::fesetround(saved);
    CHECK(after == mode);
    CHECK(r.lower <= 0.25);
    CHECK(r.upper >= 0.25);
    CHECK(r.converged);
  }
}
