// The Taylor form of polynomial conditions (verify/taylor_form.hpp): its one-variable bounds
// (parabola, Bernstein) against MPFR values at sampled points, including the exact vertex of a
// concave parabola; its inclusion of random polynomials on random boxes (orders 2..4, degrees up to
// 5 so that the order-K terms are taken over the box), checked in 256-bit MPFR at corners and random
// points (boxes with two free sides included, where the whole polynomial's Bernstein coefficients
// bound it); its region bound with multipliers of a constraint, checked at the sampled points where
// the constraint holds; the form alone (its bound and the gradient from its expansion, MPFR at
// sampled points) and when it is preferred; and, in the verifier, the same verdict with fewer boxes on a scaling-family problem, on
// any thread count, with the proof re-checked by sampling.
#include <catch2/catch.hpp>

#include <cmath>
#include <fstream>
#include <memory>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "numerics/mpfr_scalar.hpp"
#include "numerics/tape.hpp"
#include "verify/taylor_form.hpp"
#include "verify_test_support.hpp"

using namespace sliver;
using namespace sliver::verify;

namespace {

double mpfr_polynomial(const std::vector<double>& a, double t) {
  MpfrPrecision precision(256);
  MpfrFloat sum = 0, power = 1;
  for (double c : a) {
    power *= MpfrFloat(t);
    sum += MpfrFloat(c) * power;
  }
  // Rounded up to the next double at most: compared with an upper bound.
  const double nearest = sum.convert_to<double>();
  return MpfrFloat(nearest) < sum ? std::nextafter(nearest, INFINITY) : nearest;
}

// A random polynomial in x, y, z: `terms` monomials of total degree <= max_degree with decimal
// coefficients.
std::string random_polynomial(std::mt19937_64& rng, int terms, int max_degree) {
  std::uniform_int_distribution<int> degree(0, max_degree), var(0, 2), digits(0, 999);
  std::uniform_real_distribution<double> sign(-1, 1);
  const char* names[] = {"x", "y", "z"};
  std::ostringstream s;
  for (int t = 0; t < terms; ++t) {
    s << (sign(rng) < 0 ? " - " : " + ") << digits(rng) % 3 << "." << digits(rng);
    const int d = degree(rng);
    for (int k = 0; k < d; ++k) s << "*" << names[var(rng)];
  }
  return s.str();
}

}  // namespace

TEST_CASE("parabola_sup bounds a d + h d^2 / 2 on its side, and is the vertex value when concave") {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-2, 2), r(0, 1.5), unit(0, 1);
  for (int trial = 0; trial < 500; ++trial) {
    double a_lo = u(rng), a_hi = u(rng);
    if (a_lo > a_hi) std::swap(a_lo, a_hi);
    if (trial % 4 == 0) a_hi = a_lo;
    const double h = u(rng), minus = trial % 7 == 0 ? 0.0 : r(rng), plus = r(rng);
    double bound;
    {
      UpwardRounding up;
      bound = parabola_sup(a_lo, a_hi, h, minus, plus);
    }
    for (int p = 0; p < 60; ++p) {
      const double d = p == 0 ? -minus : p == 1 ? plus : -minus + (minus + plus) * unit(rng);
      for (double a : {a_lo, a_hi}) REQUIRE(mpfr_polynomial({a, 0.5 * h}, d) <= bound);
    }
  }
  // -x^2 + x on [-1, 1]: the maximum 1/4 at x = 1/2, not the 2 of |a| r + |h| r^2 / 2.
  UpwardRounding up;
  CHECK(parabola_sup(1, 1, -2, 1, 1) == 0.25);
  CHECK(parabola_sup(1, 1, -2, 1, 0.25) == 0.1875);  // vertex outside: the end value 0.25 - 0.0625
  CHECK(parabola_sup(1, 1, 2, 1, 1) == 2);
  CHECK(std::isinf(parabola_sup(NAN, 1, 2, 1, 1)));
}

TEST_CASE("bernstein_sup bounds sum a_k t^k on [0, s] for every coefficient in its interval") {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(-3, 3), r(0, 2), unit(0, 1);
  for (int trial = 0; trial < 400; ++trial) {
    const int degree = 1 + trial % TaylorForm::kMaxOrder;
    std::vector<double> lo(degree), hi(degree);
    std::vector<Interval> a(degree);
    for (int k = 0; k < degree; ++k) {
      lo[k] = u(rng);
      hi[k] = trial % 3 == 0 ? lo[k] : lo[k] + unit(rng);
      a[k] = Interval(lo[k], hi[k], true);
    }
    const double s = r(rng);
    double bound;
    {
      UpwardRounding up;
      bound = bernstein_sup(a.data(), degree, s);
    }
    REQUIRE(std::isfinite(bound));
    for (int p = 0; p < 40; ++p) {
      const double t = p == 0 ? s : s * unit(rng);
      std::vector<double> pick(degree);
      for (int k = 0; k < degree; ++k) pick[k] = (p + k) % 2 ? lo[k] : hi[k];
      REQUIRE(mpfr_polynomial(pick, t) <= bound);
    }
  }
  // Increasing on [0, 1] with non-negative coefficients: the bound is the end value.
  UpwardRounding up;
  const Interval increasing[] = {Interval(1.0), Interval(0.5), Interval(0.25)};
  CHECK(bernstein_sup(increasing, 3, 1.0) == 1.75);
}

TEST_CASE("the Taylor form encloses random polynomials on random boxes (MPFR at sampled points)") {
  std::mt19937_64 rng(20261217);
  std::uniform_real_distribution<double> u(-2, 2), unit(0, 1);
  const std::vector<std::string> vars{"x", "y", "z"};
  int checks = 0, tighter = 0, boxes = 0;
  for (int trial = 0; trial < 120; ++trial) {
    const std::string text = random_polynomial(rng, 3 + trial % 9, 1 + trial % 5);
    INFO(text);
    const expr::Expr f = expr::parse_expression(text, vars);
    const expr::Tape tape = expr::Tape::compile({f}, 3);
    TaylorFormOptions options;
    options.max_order = 2 + trial % 3;
    TaylorForm form(f, 3, options);
    REQUIRE(form.order() == options.max_order);
    expr::Workspace<Interval> ws;
    for (int b = 0; b < 6; ++b) {
      Box box(3);
      std::vector<double> center(3);
      double bound;
      Interval natural;
      {
        UpwardRounding up;
        for (std::size_t i = 0; i < 3; ++i) {
          const double lo = u(rng), w = (b % 3 == 0 ? 1e-3 : 1.0) * unit(rng);
          // Boxes 4 and 5 have a point side: two free sides, where the tensor Bernstein bound acts.
          box[i] = (b == 5 && i == 1) || (b == 4 && i == 2) ? Interval(lo) : Interval(lo, lo + w, true);
          // Off the midpoint on those two: the orthants around the center then differ in size.
          center[i] = b >= 4 ? box[i].lower() + 0.25 * width(box[i]) : midpoint(box[i]);
        }
        Box point(3);
        for (std::size_t i = 0; i < 3; ++i) point[i] = Interval(center[i]);
        Interval at_center;
        tape.evaluate(point.data(), &at_center, ws);
        bound = form.upper_bound(box, center, at_center);
        tape.evaluate(box.data(), &natural, ws);
      }
      REQUIRE(std::isfinite(bound));
      ++boxes;
      if (bound < natural.upper()) ++tighter;
      MpfrPrecision precision(256);
      for (int p = 0; p < 20; ++p) {
        std::vector<MpfrFloat> x(3);
        for (std::size_t i = 0; i < 3; ++i) {
          const bool corner = p < 8;
          const double t = corner ? ((p >> i) & 1) : unit(rng);
          x[i] = MpfrFloat(box[i].lower()) + (MpfrFloat(box[i].upper()) - MpfrFloat(box[i].lower())) * t;
        }
        const MpfrFloat value = tape.evaluate(x)[0];
        ++checks;
        REQUIRE(value <= MpfrFloat(bound));
      }
    }
  }
  // Wide boxes of polynomials of degree >= 2 are where the form is meant to beat the natural
  // extension; it must do so on most of them.
  CHECK(tighter > boxes / 2);
  WARN("Taylor form: " << checks << " MPFR checks, tighter than the natural extension on " << tighter << " of "
                       << boxes << " boxes");
}

TEST_CASE("the region bound with multipliers holds wherever the constraints hold (MPFR at sampled points)") {
  // F - lambda h >= F where h <= 0: the bound must lie above F at every sampled point of the box
  // with h <= 0 (and may lie below F elsewhere). Boxes straddle h = 0 so that the multipliers act.
  std::mt19937_64 rng(20261218);
  std::uniform_real_distribution<double> u(-1.5, 1.5), unit(0, 1);
  const std::vector<std::string> vars{"x", "y", "z"};
  int checks = 0, lowered = 0, boxes = 0;
  for (int trial = 0; trial < 150; ++trial) {
    const std::string f_text = random_polynomial(rng, 3 + trial % 9, 1 + trial % 4);
    // An ellipsoid-like constraint with a random centre and a random linear part.
    std::ostringstream h_text;
    h_text << "0." << 1 + trial % 9 << "*(x - " << unit(rng) << ")^2 + 0." << 1 + (trial / 9) % 9 << "*y^2 + z^2 + "
           << u(rng) << "*x*y - " << 0.2 + unit(rng);
    INFO(f_text << " with " << h_text.str() << " <= 0");
    const expr::Expr f = expr::parse_expression(f_text, vars), h = expr::parse_expression(h_text.str(), vars);
    const expr::Tape f_tape = expr::Tape::compile({f}, 3), h_tape = expr::Tape::compile({h}, 3);
    TaylorForm form(f, 3, TaylorFormOptions{}, {h});
    REQUIRE(form.num_multipliers() == 1);
    TaylorForm::Scratch scratch;
    expr::Workspace<Interval> ws;
    for (int b = 0; b < 6; ++b) {
      Box box(3);
      std::vector<double> center(3);
      double region_bound, plain_bound;
      {
        UpwardRounding up;
        for (std::size_t i = 0; i < 3; ++i) {
          const double lo = u(rng) * 0.8, w = (b % 3 == 0 ? 0.05 : 1.0) * unit(rng);
          box[i] = Interval(lo, lo + w, true);
          center[i] = midpoint(box[i]);
        }
        Box point(3);
        for (std::size_t i = 0; i < 3; ++i) point[i] = Interval(center[i]);
        Interval at_center;
        f_tape.evaluate(point.data(), &at_center, ws);
        region_bound = form.region_upper_bound(box, center, at_center, scratch);
        plain_bound = form.upper_bound(box, center, at_center, scratch);
      }
      REQUIRE(region_bound <= plain_bound);
      ++boxes;
      if (region_bound < plain_bound) ++lowered;
      MpfrPrecision precision(256);
      for (int p = 0; p < 60; ++p) {
        std::vector<MpfrFloat> x(3);
        for (std::size_t i = 0; i < 3; ++i) {
          const double t = p < 8 ? ((p >> i) & 1) : unit(rng);
          x[i] = MpfrFloat(box[i].lower()) + (MpfrFloat(box[i].upper()) - MpfrFloat(box[i].lower())) * t;
        }
        if (h_tape.evaluate(x)[0] > 0) continue;  // outside the region: no claim
        ++checks;
        REQUIRE(f_tape.evaluate(x)[0] <= MpfrFloat(region_bound));
      }
    }
  }
  // The multipliers must act on some of the boxes the plain bound does not prove.
  CHECK(lowered > boxes / 20);
  WARN("region bound: " << checks << " MPFR checks in the region, below the plain bound on " << lowered << " of "
                        << boxes << " boxes");
}

TEST_CASE("alone, the exact form bounds F and encloses its gradient over the box (MPFR at sampled points)") {
  // enclose_alone replaces the natural extension and its gradient: its upper bound must lie above F,
  // and its gradient must hold dF/dx_i, at every sampled point of the box (corners included), with
  // the region's multipliers on (the gradient is F's, not that of F - lambda h).
  std::mt19937_64 rng(20261219);
  std::uniform_real_distribution<double> u(-1.5, 1.5), unit(0, 1);
  const std::vector<std::string> vars{"x", "y", "z"};
  int checks = 0, boxes = 0;
  for (int trial = 0; trial < 100; ++trial) {
    // Degree <= 4: the expansion is F itself. Minus a constant, so that F(c) < 0 on most boxes.
    const std::string f_text = random_polynomial(rng, 3 + trial % 9, 1 + trial % 4) + " - 3";
    INFO(f_text);
    const expr::Expr f = expr::parse_expression(f_text, vars);
    const expr::Expr h = expr::parse_expression("x^2 + y^2 + z^2 - 1.5", vars);
    std::vector<expr::Expr> outputs{f};
    for (int i = 0; i < 3; ++i) outputs.push_back(expr::differentiate(f, i));
    const expr::Tape tape = expr::Tape::compile(outputs, 3);
    TaylorStep step(std::make_shared<const SharedTaylorForm>(f, 3, std::vector<expr::Expr>{h}), true, trial % 2 == 0);
    for (int b = 0; b < 6; ++b) {
      Box box(3);
      std::vector<double> center(3);
      Interval value;
      std::vector<Interval> gradient;
      bool made;
      {
        UpwardRounding up;
        for (std::size_t i = 0; i < 3; ++i) {
          const double lo = u(rng) * 0.8, w = (b % 3 == 0 ? 0.05 : 1.0) * unit(rng);
          box[i] = Interval(lo, lo + w, true);
          center[i] = midpoint(box[i]);
        }
        Interval at_center;
        REQUIRE(step.value_at(center, at_center));
        made = step.enclose_alone(box, center, at_center, value, gradient);
        // Only where F(c) < 0 is certain.
        REQUIRE(made == (at_center.upper() < 0));
      }
      if (!made) continue;
      REQUIRE(step.tried());
      REQUIRE(gradient.size() == 3);
      ++boxes;
      MpfrPrecision precision(256);
      for (int p = 0; p < 30; ++p) {
        std::vector<MpfrFloat> x(3);
        for (std::size_t i = 0; i < 3; ++i) {
          const double t = p < 8 ? ((p >> i) & 1) : unit(rng);
          x[i] = MpfrFloat(box[i].lower()) + (MpfrFloat(box[i].upper()) - MpfrFloat(box[i].lower())) * t;
        }
        const std::vector<MpfrFloat> at = tape.evaluate(x);
        for (std::size_t i = 0; i < 3; ++i) {
          REQUIRE(MpfrFloat(gradient[i].lower()) <= at[i + 1]);
          REQUIRE(at[i + 1] <= MpfrFloat(gradient[i].upper()));
        }
        ++checks;
        // With multipliers the bound holds only where h <= 0.
        if (trial % 2 == 0 && x[0] * x[0] + x[1] * x[1] + x[2] * x[2] > MpfrFloat(3) / 2) continue;
        REQUIRE(at[0] <= MpfrFloat(value.upper()));
      }
    }
  }
  CHECK(boxes > 300);
  WARN("the form alone: " << checks << " MPFR checks of the gradient on " << boxes << " boxes");
}

TEST_CASE("the form alone is preferred only where it is exact and costs no more than the natural tape") {
  const std::vector<std::string> vars{"x", "y", "z"};
  const expr::Expr quartic = expr::parse_expression("x^4 - 2*x*y*z + y^2*z^2 - z^3 - 1", vars);
  TaylorStep exact(std::make_shared<const SharedTaylorForm>(quartic, 3), true);
  TaylorForm form(quartic, 3);
  REQUIRE(form.exact());
  CHECK(exact.prefer_alone(form.center_cost()));
  CHECK_FALSE(exact.prefer_alone(form.center_cost() - 1));
  // Degree 5: the order-4 terms are taken over the box, and their slope is not F's derivative.
  const expr::Expr quintic = expr::parse_expression("x^5 - y*z - 1", vars);
  TaylorStep inexact(std::make_shared<const SharedTaylorForm>(quintic, 3), true);
  CHECK_FALSE(inexact.prefer_alone(1000000));
  Interval value;
  std::vector<Interval> gradient;
  UpwardRounding up;
  const Box box{Interval(0.1, 0.2), Interval(0.1, 0.2), Interval(0.1, 0.2)};
  CHECK_FALSE(inexact.enclose_alone(box, {0.15, 0.15, 0.15}, Interval(-1.0), value, gradient));
  // A step that is off (F not a polynomial) prefers nothing.
  TaylorStep off(std::make_shared<const SharedTaylorForm>(quartic, 3), false);
  CHECK_FALSE(off.prefer_alone(1000000));
}

TEST_CASE("on two free sides the whole polynomial's Bernstein bound keeps the mixed terms' signs") {
  // x^2 y - x^2 - y^2 = x^2 (y - 1) - y^2 <= 0 on [-1, 1]^2 (0 along y = 0). Bounded term by term
  // the bound is 1: 0 for each of -x^2, -y^2 and 1 for x^2 y (the interval product [0, 1] [-1, 1]).
  // The Bernstein coefficients of the whole polynomial (degree 4 in each side) on the box give 2/3,
  // on each quadrant around the center 0: there every coefficient of x^2 y - x^2 - y^2 in u is <= 0
  // or is outweighed.
  const std::vector<std::string> vars{"x", "y"};
  const expr::Expr f = expr::parse_expression("x^2*y - x^2 - y^2", vars);
  TaylorForm form(f, 2);
  UpwardRounding up;
  const Box box{Interval(-1.0, 1.0), Interval(-1.0, 1.0)};
  const double bound = form.upper_bound(box, {0, 0}, Interval(0.0));
  CHECK(bound >= 0);
  CHECK(bound < 0.01);
  WARN("tensor Bernstein bound of x^2 y - x^2 - y^2 on [-1, 1]^2: " << bound << " (sup 0)");
}

TEST_CASE("a concave quadratic's maximum on a box is found to within rounding") {
  const std::vector<std::string> vars{"x", "y", "z"};
  const expr::Expr f = expr::parse_expression("-(x - 0.25)^2 - 2*(y + 0.5)^2 - 0.5*z^2 - 0.125", vars);
  TaylorForm form(f, 3);
  UpwardRounding up;
  const Box box{Interval(-1.0, 1.0), Interval(-1.0, 0.5), Interval(0.5, 1.5)};
  const std::vector<double> center{0, -0.25, 1};
  // F(c) = -0.0625 - 0.125 - 0.5 - 0.125; sup F = -0.5 * 0.25 - 0.125 at (0.25, -0.5, 0.5).
  const double bound = form.upper_bound(box, center, Interval(-0.8125));
  // The coefficients at the center are enclosures a few ulps wide (midpoint-radius form), so the
  // vertex value is -0.25 plus at most a few rounding errors, never below.
  CHECK(bound >= -0.25);
  CHECK(bound <= -0.25 + 1e-14);
}

TEST_CASE("product terms are bounded at the far corners of a box around an off-center point") {
  // With c = 0 near the upper corner, the largest products come from the long negative halves:
  // sup x y = 4 at (-2, -2), sup x y z = 2 at (-2, -2, 0.5) (and its permutations).
  const std::vector<std::string> vars{"x", "y", "z"};
  UpwardRounding up;
  const Box box{Interval(-2.0, 0.5), Interval(-2.0, 0.5), Interval(-2.0, 0.5)};
  const std::vector<double> center{0, 0, 0};
  {
    NearestRounding nearest;
    TaylorForm pair(expr::parse_expression("x*y - 5", vars), 3);
    TaylorForm triple(expr::parse_expression("x*y*z - 3", vars), 3);
    UpwardRounding inner;
    const double b2 = pair.upper_bound(box, center, Interval(-5.0));
    const double b3 = triple.upper_bound(box, center, Interval(-3.0));
    CHECK(b2 >= -1);
    CHECK(b2 < -0.99);  // the corner product itself: nothing wider
    CHECK(b3 >= -1);
    CHECK(b3 < -0.99);
  }
}

TEST_CASE("the verifier with the Taylor form: same verdict, fewer boxes, any thread count") {
  std::ifstream in(std::string(SLIVER_SOURCE_DIR) + "/bench/scaling/family_n3.json");
  REQUIRE(in);
  std::stringstream text;
  text << in.rdbuf();
  const sliver_test::Loaded l = sliver_test::load(text.str());
  auto run = [&](bool taylor, int threads) {
    CertifyOptions o = sliver_test::quiet_options(l.problem.min_width);
    o.enclosure.taylor = taylor;
    o.threads = threads;
    return certify_ito_condition(l.problem, l.condition, o);
  };
  const CertifyResult with = run(true, 1), without = run(false, 1), two = run(true, 2);
  auto total = [](const CertifyResult& r) {
    return r.boxes.proved + r.boxes.refuted + r.boxes.undecided + r.boxes.discarded;
  };
  REQUIRE(with.status == CertificateStatus::proved);
  REQUIRE(without.status == CertificateStatus::proved);
  CHECK(total(with) < total(without));
  CHECK(total(two) == total(with));
  CHECK(two.margin == with.margin);
  // The proof re-checked at random points of the region (F < 0 where V <= c, outside the exclude box).
  std::mt19937_64 rng(3);
  int checked = 0;
  for (int tries = 0; tries < 200000 && checked < 2000; ++tries) {
    std::vector<double> x(3);
    for (std::size_t i = 0; i < 3; ++i) {
      const Interval& s = l.problem.states[i].inner;
      x[i] = std::uniform_real_distribution<double>(s.lower(), s.upper())(rng);
    }
    bool inside_exclude = true;
    for (std::size_t i = 0; i < 3; ++i)
      inside_exclude = inside_exclude && std::abs(x[i]) < 0.05;
    if (inside_exclude) continue;
    Interval h;
    {
      UpwardRounding up;
      Box point(3);
      for (std::size_t i = 0; i < 3; ++i) point[i] = Interval(x[i]);
      expr::Workspace<Interval> ws;
      l.condition.constraints[0].evaluate(point.data(), &h, ws);
    }
    if (!(h.upper() <= 0)) continue;
    ++checked;
    REQUIRE(sliver_test::reference_value(l.condition, x) < 0);
  }
  CHECK(checked == 2000);
}
