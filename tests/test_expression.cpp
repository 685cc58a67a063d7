// Expressions: parsing and precedence, errors with columns, printing round trip, derivatives (smooth
// and nonsmooth rules), tape CSE, and enclosure of 256-bit MPFR point values by interval and affine
// tape evaluation.
#include <catch2/catch.hpp>

#include <atomic>
#include <cmath>
#include <limits>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include "numerics/affine.hpp"
#include "numerics/decimal.hpp"
#include "numerics/expression.hpp"
#include "numerics/interval.hpp"
#include "numerics/mpfr_scalar.hpp"
#include "numerics/rounding.hpp"
#include "numerics/tape.hpp"
#include "numerics/tape_affine.hpp"

using namespace sliver;
using namespace sliver::expr;

namespace {

const std::vector<std::string> kXY = {"x", "y"};

Expr parse(const std::string& text) { return parse_expression(text, kXY); }

double eval1(const Expr& e, double x, double y = 0.0) {
  const Tape t = Tape::compile({e}, 2);
  return t.evaluate<double>({x, y})[0];
}

Interval ieval(const Expr& e, Interval x, Interval y = Interval(0.0)) {
  return evaluate_interval(Tape::compile({e}, 2), {x, y});
}

bool same_interval(const Interval& a, const Interval& b) {
  if (is_empty(a) || is_empty(b)) return is_empty(a) && is_empty(b);
  return a.lower() == b.lower() && a.upper() == b.upper();
}

std::string error_of(const std::string& text, const std::vector<std::string>& vars = kXY,
                     const std::map<std::string, std::string>& constants = {}) {
  try {
    parse_expression(text, vars, constants);
  } catch (const ExpressionError& e) {
    return e.what();
  }
  return "(no error)";
}

// Does the mpfr value lie in the interval (exact comparison of mpfr against double bounds)?
template <class E>
constexpr bool adds_double = requires(E a) { a + 0.5; };
template <class E>
constexpr bool adds_int = requires(E a) { a + 1; };

bool encloses(const Interval& x, const MpfrFloat& v) {
  if (is_empty(x)) return false;
  return x.lower() <= v && v <= x.upper();
}

double random_in(std::mt19937_64& rng, double lo, double hi) {
  const double u = std::uniform_real_distribution<double>(0.0, 1.0)(rng);
  return std::clamp(lo + u * (hi - lo), lo, hi);
}

}  // namespace

// ---- parsing -----------------------------------------------------------------------------------

TEST_CASE("precedence: ^ binds tighter than unary minus and is right associative") {
  const Expr e = parse("-x^2");
  CHECK(e.op() == Op::neg);
  CHECK(e.arg(0) == sqr(variable(0, "x")));
  CHECK(eval1(e, 3.0) == -9.0);
  CHECK(parse("2^3^2").integer_value() == 512);
  CHECK(parse("(2^3)^2").integer_value() == 64);
  CHECK(eval1(parse("-2^2"), 0) == -4.0);
  CHECK(eval1(parse("2*x^3 - -y"), 2.0, 1.0) == 17.0);
  CHECK(eval1(parse("x - y - 1"), 5.0, 1.0) == 3.0);  // left associative
  CHECK(eval1(parse("x / y / 2"), 8.0, 2.0) == 2.0);
  CHECK(eval1(parse("+x * -y"), 3.0, 2.0) == -6.0);
  CHECK(eval1(parse(" ( x+ y )\t*\n2 "), 1.0, 2.0) == 6.0);
  CHECK(eval1(parse("2^-x^2"), 1.0) == 0.5);  // 2^(-(x^2))
}

TEST_CASE("integer literal exponents are pow_int, anything else the real power") {
  const Expr x = variable(0, "x");
  CHECK(parse("x^3") == pow_int(x, 3));
  CHECK(parse("x^3").op() == Op::pow_int);
  CHECK(parse("x^3").exponent() == 3);
  CHECK(parse("x^-3") == pow_int(x, -3));
  CHECK(parse("x^(-3)") == pow_int(x, -3));
  CHECK(parse("x^(2)") == sqr(x));
  CHECK(parse("x^2.0") == sqr(x));  // 2.0 is the integer 2
  CHECK(parse("x^1") == x);
  CHECK(parse("x^0.5").op() == Op::pow);
  CHECK(parse("x^(1/2)").op() == Op::pow);
  CHECK(parse("x^y").op() == Op::pow);
  CHECK(parse("pow(x, 2)").op() == Op::pow);  // explicit real power keeps its domain x >= 0
  // pown is defined for negative bases, pow is not.
  CHECK(eval1(parse("x^3"), -2.0) == -8.0);
  CHECK(std::isnan(eval1(parse("x^0.5"), -4.0)));
  CHECK(eval1(parse("x^-3"), 2.0) == 0.125);
  UpwardRounding up;
  CHECK(same_interval(pow_int(Interval(-2.0, 1.0), 3), Interval(-8.0, 1.0)));
  const Interval neg_cube = ieval(parse("x^3"), Interval(-2.0, 1.0));
  CHECK(same_interval(neg_cube, Interval(-8.0, 1.0)));
  CHECK(same_interval(ieval(parse("x^-3"), Interval(1.0, 2.0)), Interval(0.125, 1.0)));
  CHECK(same_interval(ieval(parse("x^0.5"), Interval(-4.0, 4.0)), Interval(0.0, 2.0)));
}

TEST_CASE("x^0 is 1 on any interval, f^0 only where f is defined") {
  const Expr e = parse("x^0");
  CHECK(e.is_one());
  CHECK(same_interval(ieval(e, Interval(-1.0, 1.0)), Interval(1.0)));
  CHECK(same_interval(ieval(parse("(x - y)^0"), Interval(0.0), Interval(0.0)), Interval(1.0)));
  CHECK(parse("(x*y + sin(x))^0").is_one());
  const Expr l = parse("log(x)^0");
  CHECK_FALSE(l.is_constant());
  UpwardRounding up;
  CHECK(is_empty(ieval(l, Interval(-2.0, -1.0))));
  CHECK(same_interval(ieval(l, Interval(-2.0, 1.0)), Interval(1.0)));
}

TEST_CASE("number literals keep their exact value") {
  CHECK(parse("0x1.8p+1").integer_value() == 3);
  CHECK(parse("0X1P-1").constant_info().text == "0x1p-1");
  const ConstantInfo h = parse("0x1.999999999999ap-4").constant_info();  // a copy: the node dies with the temporary
  CHECK(h.enclosure.lower() == h.enclosure.upper());  // a hex float that fits is exact
  CHECK(h.nearest == 0.1);
  const ConstantInfo tenth = parse(".1").constant_info();  // a copy: the node dies with the temporary
  CHECK(tenth.text == "0.1");
  CHECK(tenth.enclosure.lower() < tenth.enclosure.upper());
  CHECK(std::nextafter(tenth.enclosure.lower(), 1.0) == tenth.enclosure.upper());
  CHECK(tenth.nearest == 0.1);
  CHECK(parse("2.5e-3").constant_info().text == "0.0025");
  CHECK(parse(".5").constant_info().text == "0.5");
  CHECK(parse("1.50e2").integer_value() == 150);
  CHECK(parse("1e20").constant_info().text == "100000000000000000000");
  CHECK(parse("1e22").constant_info().text == "1e22");
  CHECK(parse("1e-7").constant_info().text == "1e-7");
  CHECK(parse("0.10") == parse("1e-1"));  // one node per value
  CHECK(parse("9007199254740992").integer_value() == 9007199254740992);  // 2^53 is exact
  CHECK(!parse("9007199254740993").integer_value());                     // 2^53 + 1 is not a double
  const ConstantInfo big = parse("9007199254740993").constant_info();  // a copy: the node dies with the temporary
  CHECK(big.enclosure.lower() == 9007199254740992.0);
  CHECK(big.enclosure.upper() == 9007199254740994.0);
  const ConstantInfo tiny = parse("1e-400").constant_info();  // a copy: the node dies with the temporary
  CHECK(tiny.enclosure.lower() == 0.0);
  CHECK(tiny.enclosure.upper() > 0.0);
  const ConstantInfo huge = parse("1e400").constant_info();  // a copy: the node dies with the temporary
  CHECK(huge.enclosure.upper() == kInf);
  CHECK(huge.enclosure.lower() == std::numeric_limits<double>::max());
  CHECK(parse("pi").constant_info().is_pi);
  CHECK(is_subset(pi_interval(), parse("pi").constant_info().enclosure));
  CHECK(parse("-pi").constant_info().text == "-pi");
  CHECK(constant("-0.25") == -constant("0.25"));
  CHECK(constant(" 3 ") == constant(3));
  CHECK_THROWS_AS(constant("0.1.2"), ExpressionError);
  CHECK_THROWS_AS(constant(std::int64_t{1} << 60), ExpressionError);
}

TEST_CASE("literal enclosures agree with enclose_decimal in any rounding mode") {
  std::mt19937_64 rng(7);
  auto random_literal = [&](int k) {
    const int digits = 1 + static_cast<int>(rng() % 19);
    std::string s;
    for (int i = 0; i < digits; ++i) s += static_cast<char>('0' + rng() % 10);
    const int point = static_cast<int>(rng() % (digits + 1));
    s.insert(static_cast<std::size_t>(point), ".");
    if (s == ".") s = "0.";
    if (s.front() == '.') s = "0" + s;
    if (s.back() == '.') s += "0";
    s += "e" + std::to_string(static_cast<int>(rng() % 61) - 30 + (k % 2));
    return s;
  };
  for (int k = 0; k < 2000; ++k) {
    const std::string text = random_literal(k);
    Expr c(nullptr);
    if (k % 2 == 0) {
      c = constant(text);
    } else {
      UpwardRounding up;  // the literal code must not depend on the caller's rounding mode
      c = constant(text);
    }
    const Interval expected = enclose_decimal(text);
    INFO(text);
    const ConstantInfo& info = c.constant_info();
    REQUIRE(same_interval(info.enclosure, expected));
    // Nearest: the bound closer to the exact value (MPFR decides at high precision).
    mpfr_t v, lo, hi;
    mpfr_inits2(256, v, lo, hi, static_cast<mpfr_ptr>(nullptr));
    mpfr_set_str(v, text.c_str(), 10, MPFR_RNDN);
    mpfr_set_d(lo, expected.lower(), MPFR_RNDN);
    mpfr_set_d(hi, expected.upper(), MPFR_RNDN);
    mpfr_sub(lo, v, lo, MPFR_RNDN);
    mpfr_sub(hi, hi, v, MPFR_RNDN);
    const int cmp = mpfr_cmp(lo, hi);
    if (cmp < 0) REQUIRE(info.nearest == expected.lower());
    if (cmp > 0) REQUIRE(info.nearest == expected.upper());
    mpfr_clears(v, lo, hi, static_cast<mpfr_ptr>(nullptr));
  }
}

TEST_CASE("spow takes any constant exponent expression") {
  const Expr e = parse("spow(x, 7/9)");
  REQUIRE(e.op() == Op::spow);
  CHECK(e.arg(1) == constant(7) / constant(9));
  CHECK(e.arg(1).is_constant_expression());
  CHECK(eval1(e, -1.0) == -1.0);
  CHECK(std::abs(eval1(e, 8.0) - std::pow(8.0, 7.0 / 9.0)) < 1e-14);
  UpwardRounding up;
  const Interval r = ieval(e, Interval(-1.0, 8.0));
  CHECK(r.lower() == -1.0);
  CHECK(r.upper() >= std::pow(8.0, 7.0 / 9.0));
  CHECK(parse("spow(x, 1)") == variable(0, "x"));
  CHECK(parse("spow(x, 0)") == parse("sign(x)"));
}

TEST_CASE("constants map and names") {
  const std::map<std::string, std::string> k = {{"k", "0.1"}, {"g", "-9.81"}};
  CHECK(parse_expression("k*x + g", {"x"}, k) == parse_expression("0.1*x - 9.81", {"x"}));
  CHECK(parse_expression("pi*x", {"x"}) == pi_constant() * variable(0, "x"));
  CHECK(parse_expression("pi", {"pi"}).is_variable());  // variables win over the built-in pi
  CHECK(parse_expression("x_1 + _y2", {"x_1", "_y2"}).op() == Op::add);
  CHECK(parse_expression("x + 1", {"x"}) == variable(0, "x") + 1);
  CHECK(parse_expression("q", {"p", "q"}) == variable(1, "q"));
}

TEST_CASE("errors name the problem and the column") {
  CHECK(error_of("x + 2*sine(x)") == "column 7: unknown function 'sine'");
  CHECK(error_of("x+z") == "column 3: unknown variable 'z'");
  CHECK(error_of("1 + 2 * min(x)") == "column 9: 'min' takes 2 arguments, got 1");
  CHECK(error_of("(x +)") == "column 5: unexpected ')'");
  CHECK(error_of("x + )") == "column 5: unexpected ')'");
  CHECK(error_of("x +") == "column 4: unexpected end of expression");
  CHECK(error_of("") == "column 1: unexpected end of expression");
  CHECK(error_of("x y") == "column 3: unexpected 'y'");
  CHECK(error_of("x)") == "column 2: unexpected ')'");
  CHECK(error_of("2x") == "column 1: malformed number '2x'");
  CHECK(error_of("1e+") == "column 1: malformed number '1e+'");
  CHECK(error_of("x*1.2.3") == "column 3: malformed number '1.2.3'");
  CHECK(error_of("x # y") == "column 3: unexpected character '#'");
  CHECK(error_of("(x") == "column 3: unexpected end of expression (missing ')')");
  CHECK(error_of("(x, y)") == "column 3: expected ')', found ','");
  CHECK(error_of("pow(x") == "column 6: unexpected end of expression (missing ')')");
  CHECK(error_of("pow(x y)") == "column 7: expected ',' or ')', found 'y'");
  CHECK(error_of("max(x, y, x)") == "column 1: 'max' takes 2 arguments, got 3");
  CHECK(error_of("sin()") == "column 1: 'sin' takes 1 argument, got 0");
  CHECK(error_of("min(,x)") == "column 5: unexpected ','");
  CHECK(error_of("sin + 1") == "column 1: 'sin' is a function: expected '(' after it");
  CHECK(error_of("y*x(2)") == "column 3: unknown function 'x'");
  CHECK(error_of("spow(x, y)") == "column 9: the exponent of 'spow' must be a constant expression");
  CHECK(error_of("x^99999999999") == "column 3: integer exponent 99999999999 out of range");
  CHECK(error_of("x^*2") == "column 3: unexpected '*'");
  CHECK(error_of("x", {"x", "x"}) == "column 1: variable 'x' is listed twice");
  CHECK(error_of("2*k", {"k"}, {{"k", "1"}}) == "column 3: 'k' is both a variable and a constant");
  CHECK(error_of("2*k", {}, {{"k", "abc"}}) == "column 3: constant 'k' is not a number: 'abc'");
  try {
    parse("x + 2*sine(x)");
    FAIL("no error");
  } catch (const ExpressionError& e) {
    CHECK(e.column() == 7);
    CHECK(std::string(e.what()).find('\n') == std::string::npos);
  }
  std::string deep(3000, '(');
  deep += "x" + std::string(3000, ')');
  CHECK(error_of(deep).find("nested too deeply") != std::string::npos);
}

// ---- printing ----------------------------------------------------------------------------------

TEST_CASE("to_string parses back to the same expression") {
  const std::vector<std::string> texts = {
      "-x^2", "2^3^2*x", "x^-3 + y^5", "(-0.5)^3*x", "-(x*y)", "x - (y - 1)", "x - (-y)", "(x + y)*(x - y)",
      "x/(y/2)", "(x/y)/2", "x*(y*2)", "-x*y", "-(x + y)", "spow(x, 7/9)", "spow(x, -0.5)", "pow(x, 0.5 - y)",
      "abs(x) + sign(y)*min(x, y) - max(x, 0.3)", "sigmoid(x) + tanh(y) + atan(x) + tan(y)", "exp(-x^2)*cos(3*y)",
      "sqrt(log(1 + x^2))", "0x1.999999999999ap-4*x + 1e-300*y + 1e300", "pi*x - pi", "select(x - y, x, y)",
      "jump(x)*y", "abs_pow(x, -0.25)", "x^(-1)^3", "(x^2)^3", "-(x^3)", "2 - -x", "-(-x)", "(-x)^2",
      "x + (y + 1)", "(x + y) + 1", "-2*x", "-(2*x)", "x*-2", "x/-y", "-x/y", "1 - x - y", "1 - (x - y)"};
  for (const std::string& t : texts) {
    const Expr e = parse(t);
    const std::string s = to_string(e);
    INFO(t << " -> " << s);
    CHECK(parse(s) == e);
    CHECK(to_string(parse(s)) == s);
  }
  CHECK(to_string(parse("x^2 + sin(y)*0.1")) == "sqr(x) + 0.1*sin(y)");
  CHECK(to_string(parse("-x^3")) == "-x^3");
  CHECK(to_string(parse("(x - y)^3")) == "(x - y)^3");
  CHECK(to_string(parse("x^-2^2")) == "x^-4");
  // Derivatives print (and re-parse) too, with their internal ops.
  for (const char* t : {"abs(x)*y", "max(x, y^2)", "sign(x*y)", "spow(x, 0.5)", "pow(x, y)", "abs_pow(x, 1.5)"}) {
    for (const Expr& d : gradient(parse(t), 2)) {
      INFO(t << ": " << to_string(d));
      CHECK(parse(to_string(d)) == d);
    }
  }
}

// ---- simplification and sharing ---------------------------------------------------------------

TEST_CASE("builders simplify only exactly") {
  const Expr x = variable(0, "x"), y = variable(1, "y");
  CHECK(x + 0 == x);
  CHECK(0 + x == x);
  CHECK(x * 1 == x);
  CHECK((x * 0).is_zero());
  CHECK(x - 0 == x);
  CHECK(0 - x == -x);
  CHECK((x - x).is_zero());
  CHECK(x * x == sqr(x));
  CHECK(-(-x) == x);
  CHECK((constant(6) / constant(3)).integer_value() == 2);
  CHECK((constant(7) / constant(9)).op() == Op::div);  // not exact: stays a quotient
  CHECK((constant(3) * constant(4) - constant(2)).integer_value() == 10);
  CHECK((constant("0.1") * constant(3)).op() == Op::mul);  // no floating-point folding
  CHECK(pow_int(constant(-2), 3).integer_value() == -8);
  CHECK(x * y == parse("x*y"));
  CHECK((sin(x) * exp(y) - sin(x) * exp(y)).is_zero());  // total: defined everywhere
  CHECK((0 * (x * y + abs(x))).is_zero());
  CHECK((constant(0) / constant(7)).is_zero());
  static_assert(!adds_double<Expr>, "doubles must not silently become constants");
  static_assert(adds_int<Expr>);
}

TEST_CASE("simplification keeps the domain of what it would drop") {
  const Expr x = variable(0, "x"), y = variable(1, "y");
  CHECK(x.is_total());
  CHECK((x * y + sin(x) / 2).is_total());
  CHECK(constant(1).is_total());
  CHECK(sqrt(constant(2)).is_total());
  CHECK_FALSE(sqrt(constant(-2)).is_total());
  CHECK_FALSE((constant(1) / constant(0)).is_total());
  for (const char* partial : {"log(x)", "sqrt(x)", "1/x", "x/(y^2 + 1)", "tan(x)", "pow(x, y)", "x^-2",
                              "abs_pow(x, -0.5)", "exp(log(x))", "0/0"}) {
    INFO(partial);
    const Expr f = parse(partial);
    CHECK_FALSE(f.is_total());
    CHECK_FALSE((0 * f).is_zero());
    CHECK_FALSE((f * 0).is_zero());
    CHECK_FALSE((f - f).is_zero());
    CHECK_FALSE((f + (-f)).is_zero());
    CHECK_FALSE(pow_int(f, 0).is_one());
    CHECK_FALSE((constant(0) / f).is_zero());
    CHECK_FALSE(abs_pow(f, constant(0)).is_one());
    CHECK_FALSE(select(f, x, x) == x);
    // The printed form parses back to the same (unsimplified) node.
    CHECK(parse(to_string(0 * f)) == 0 * f);
  }
  // 0/x is undefined at x = 0: it stays a quotient even though x is total.
  CHECK_FALSE((constant(0) / x).is_zero());
  CHECK_FALSE(parse("0/0").is_constant());
  UpwardRounding up;
  CHECK(is_empty(ieval(parse("0/0"), Interval(0.0))));
  CHECK(is_empty(ieval(parse("0*log(x - 20)"), Interval(-1.0, 1.0))));
  CHECK(is_empty(ieval(parse("log(x - 20) - log(x - 20)"), Interval(-1.0, 1.0))));
  CHECK(same_interval(ieval(parse("0*log(x)"), Interval(-1.0, 1.0)), Interval(0.0)));
  CHECK(same_interval(ieval(parse("0/x"), Interval(-1.0, 1.0)), Interval(0.0)));
  CHECK(is_empty(ieval(parse("0/x"), Interval(0.0))));
  // Derivatives stay small: a product with the zero derivative of a constant factor is dropped.
  CHECK(differentiate(parse("x*log(y)"), 0) == parse("log(y)"));
  CHECK(differentiate(parse("log(y)*x"), 0) == parse("log(y)"));
}

TEST_CASE("hash consing shares equal subexpressions") {
  const Expr a = parse("x*y + 1");
  const Expr b = parse("sin(x*y)");
  CHECK(a.arg(0) == b.arg(0));
  CHECK(a.arg(0).id() == b.arg(0).id());
  CHECK(parse("x*y+1") == a);
  CHECK(a.hash() == parse("x*y + 1").hash());
  CHECK(!(parse("x*y") == parse("y*x")));  // structural, not algebraic
  CHECK(parse("(x+y)*(x+y) + exp(x+y)").dag_size() == 6);  // x, y, x+y, sqr, exp, +
}

TEST_CASE("tape computes shared subexpressions once") {
  const Tape t1 = Tape::compile({parse("sin(x)*sin(x) + sin(x)")}, 1);
  CHECK(t1.num_instructions() == 3);  // sin, sqr, +
  const Tape t2 = Tape::compile({parse("(x+y)*(x+y) + exp(x+y)")}, 2);
  CHECK(t2.num_instructions() == 4);  // +, sqr, exp, +
  // A function and its gradient: common nodes are computed once for all outputs.
  const Expr f = parse("exp(x*y)*sin(x*y)");
  const std::vector<Expr> g = gradient(f, 2);
  const Tape joint = Tape::compile({f, g[0], g[1]}, 2);
  const std::size_t separate = Tape::compile({f}, 2).num_instructions() + Tape::compile({g[0]}, 2).num_instructions() +
                               Tape::compile({g[1]}, 2).num_instructions();
  CHECK(joint.num_instructions() < separate);
  CHECK(joint.num_instructions() == Expr(f + g[0] + g[1]).dag_size() - 2 /* x, y */ - 2 /* the two + */);
  // Constant subexpressions run once per workspace, not per evaluation.
  const Tape c = Tape::compile({parse("spow(x, 7/9) + x*(1/3)")}, 1);
  CHECK(c.num_constant_instructions() == 2);  // 7/9 and 1/3
  CHECK(c.num_instructions() == 3);           // spow, *, +
  const std::vector<double> out = c.evaluate<double>({1.0});
  CHECK(out[0] == Approx(1.0 + 1.0 / 3.0));
  // Temporaries are reused: a long chain needs few slots.
  std::string chain = "x";
  for (int i = 0; i < 50; ++i) chain = "sin(" + chain + ")";
  CHECK(Tape::compile({parse(chain)}, 1).num_slots() < 6);
}

TEST_CASE("tape basics: outputs, workspaces, rounding check") {
  const Expr x = variable(0, "x"), y = variable(1, "y");
  const Tape t = Tape::compile({x * y, x, constant(2), y - x}, 2);
  Workspace<double> ws;
  const double in[2] = {3.0, 5.0};
  double out[4];
  t.evaluate(in, out, ws);
  CHECK(out[0] == 15.0);
  CHECK(out[1] == 3.0);
  CHECK(out[2] == 2.0);
  CHECK(out[3] == 2.0);
  // One workspace alternating between tapes.
  const Tape u = Tape::compile({parse("x + 0.5")}, 1);
  double o1;
  u.evaluate(in, &o1, ws);
  CHECK(o1 == 3.5);
  t.evaluate(in, out, ws);
  CHECK(out[0] == 15.0);
  CHECK_THROWS_AS(Tape::compile({y}, 1), ExpressionError);
  CHECK_THROWS_AS(t.evaluate<double>({1.0}), std::invalid_argument);
  {
    NearestRounding nearest;
    Workspace<Interval> wi;
    const Interval ii[2] = {Interval(1.0), Interval(2.0)};
    Interval oi[4];
    CHECK_THROWS_AS(t.evaluate(ii, oi, wi), std::logic_error);
  }
  CHECK(Tape::compile({}, 0).num_outputs() == 0);
  CHECK(!t.listing().empty());
}

// ---- derivatives -------------------------------------------------------------------------------

TEST_CASE("derivatives of known cases") {
  const Expr x = variable(0, "x");
  const Expr d3 = differentiate(parse("x^3"), 0);
  CHECK(d3 == 3 * sqr(x));
  CHECK(eval1(d3, 1.5) == 6.75);
  CHECK(differentiate(parse("sin(x)"), 0) == cos(x));
  CHECK(differentiate(parse("x*y"), 1) == x);
  CHECK(differentiate(parse("exp(2*x)"), 0) == 2 * exp(2 * x));
  CHECK(differentiate(parse("x^-2"), 0) == -2 * pow_int(x, -3));
  CHECK(differentiate(parse("y"), 0).is_zero());
  CHECK(differentiate(parse("7/9"), 0).is_zero());
  CHECK(eval1(differentiate(parse("log(x)"), 0), 4.0) == 0.25);
  CHECK(eval1(differentiate(parse("sqrt(x)"), 0), 4.0) == 0.25);
  CHECK(eval1(differentiate(parse("atan(x)"), 0), 1.0) == 0.5);
  CHECK(eval1(differentiate(parse("tan(x)"), 0), 0.0) == 1.0);
  CHECK(eval1(differentiate(parse("tanh(x)"), 0), 0.0) == 1.0);
  CHECK(eval1(differentiate(parse("sigmoid(x)"), 0), 0.0) == 0.25);
  CHECK(eval1(differentiate(parse("pow(x, y)"), 1), 2.0, 3.0) == Approx(8.0 * std::log(2.0)));
  const std::vector<std::vector<Expr>> h = hessian(parse("x^3*y"), 2);
  CHECK(h[0][1] == h[1][0]);
  CHECK(eval1(h[0][0], 2.0, 3.0) == 36.0);
  CHECK(eval1(h[0][1], 2.0, 3.0) == 12.0);
  CHECK(h[1][1].is_zero());
  CHECK(gradient(parse("x + y"), 2) == std::vector<Expr>{constant(1), constant(1)});
}

TEST_CASE("derivatives match finite differences") {
  const std::vector<std::string> texts = {
      "x^2 + sin(y)*0.1",   "exp(-x^2)*cos(3*y)",   "sqrt(x^2 + y^2 + 1)", "log(1 + x^2) - atan(y)",
      "atan(x/(1 + y^2))",  "tanh(x*y) + sigmoid(x - y)", "(x - y)/(1 + x^2)", "tan(0.5*x)*y",
      "pow(x^2 + 0.5, y)",  "x^-3 + y^5",           "spow(x, 7/9)*y",       "spow(x, 2.5) + abs_pow(y, 1.5)",
      "abs(x)*y + max(x, y) - min(x^2, y)", "2^3^2*x - pi*y", "pow(2, x*y)", "sqr(sin(x)) + cos(x)^2*y"};
  std::mt19937_64 rng(11);
  for (const std::string& t : texts) {
    const Expr f = parse(t);
    const std::vector<Expr> g = gradient(f, 2);
    const Tape tf = Tape::compile({f}, 2), tg = Tape::compile(g, 2);
    for (int k = 0; k < 50; ++k) {
      const double x = random_in(rng, 0.3, 1.7), y = random_in(rng, -1.2, 1.2) + 0.01;
      const std::vector<double> grad = tg.evaluate<double>({x, y});
      const double h = 1e-6;
      const double fx = (tf.evaluate<double>({x + h, y})[0] - tf.evaluate<double>({x - h, y})[0]) / (2 * h);
      const double fy = (tf.evaluate<double>({x, y + h})[0] - tf.evaluate<double>({x, y - h})[0]) / (2 * h);
      INFO(t << " at " << x << ", " << y);
      // Points near a kink (x = y for max, x^2 = y for min) are skipped.
      if (std::abs(x - y) < 1e-4 || std::abs(x * x - y) < 1e-4) continue;
      CHECK(grad[0] == Approx(fx).epsilon(1e-5).margin(1e-6));
      CHECK(grad[1] == Approx(fy).epsilon(1e-5).margin(1e-6));
    }
  }
}

TEST_CASE("nonsmooth derivative rules are set valued where they must be") {
  UpwardRounding up;
  const Expr x = variable(0, "x");
  // d|x| = select(x, 1, -1): the hull [-1, 1] wherever x may be 0.
  const Expr dabs = differentiate(abs(x), 0);
  CHECK(dabs == select(x, constant(1), constant(-1)));
  CHECK(same_interval(ieval(dabs, Interval(-1.0, 2.0)), Interval(-1.0, 1.0)));
  CHECK(same_interval(ieval(dabs, Interval(0.0)), Interval(-1.0, 1.0)));
  CHECK(same_interval(ieval(dabs, Interval(0.5, 2.0)), Interval(1.0)));
  CHECK(same_interval(ieval(dabs, Interval(-2.0, -0.5)), Interval(-1.0)));
  CHECK(eval1(dabs, 0.0) == 0.0);  // double: the mean of both sides
  // d sign(x) = jump(x): entire when 0 is in range, else 0.
  const Expr dsign = differentiate(sign(x), 0);
  CHECK(dsign == jump(x));
  CHECK(same_interval(ieval(dsign, Interval(-1.0, 1.0)), entire_interval()));
  CHECK(same_interval(ieval(dsign, Interval(0.0)), entire_interval()));
  CHECK(same_interval(ieval(dsign, Interval(0.5, 1.0)), Interval(0.0)));
  CHECK(std::isnan(eval1(dsign, 0.0)));
  CHECK(eval1(dsign, 1.0) == 0.0);
  // max / min: select on the difference.
  const Expr dmax = differentiate(parse("max(x, y)"), 0);
  CHECK(same_interval(ieval(dmax, Interval(0.0, 1.0), Interval(0.5, 2.0)), Interval(0.0, 1.0)));
  CHECK(same_interval(ieval(dmax, Interval(3.0, 4.0), Interval(0.5, 2.0)), Interval(1.0)));
  const Expr dmin = differentiate(parse("min(x, y)"), 0);
  CHECK(same_interval(ieval(dmin, Interval(3.0, 4.0), Interval(0.5, 2.0)), Interval(0.0)));
  // spow(x, a), 0 < a < 1: derivative unbounded at 0, never empty (even on the point 0).
  const Expr dspow = differentiate(parse("spow(x, 0.5)"), 0);
  const Interval at0 = ieval(dspow, Interval(0.0));
  CHECK(!is_empty(at0));
  CHECK(at0.upper() == kInf);
  CHECK(ieval(dspow, Interval(0.0, 1.0)).upper() == kInf);
  CHECK(ieval(dspow, Interval(0.0, 1.0)).lower() <= 0.5);
  // spow with a <= 0 jumps at 0: its derivative carries jump.
  CHECK(has_discontinuity(parse("spow(x, -0.5)")));
  CHECK(same_interval(ieval(differentiate(parse("spow(x, -0.5)"), 0), Interval(-1.0, 1.0)), entire_interval()));
  // Second derivative of |x| (select differentiated): a jump of 2 at 0.
  const Expr d2abs = differentiate(dabs, 0);
  CHECK(same_interval(ieval(d2abs, Interval(-1.0, 1.0)), entire_interval()));
  CHECK(same_interval(ieval(d2abs, Interval(1.0, 2.0)), Interval(0.0)));
}

TEST_CASE("smoothness and discontinuity flags") {
  CHECK(is_smooth(parse("sin(x)*exp(y) + x^3 + pow(x, y) + sqrt(x) + log(x)/tan(y)")));
  for (const char* t : {"abs(x)", "sign(x)", "min(x, y)", "max(x, y)", "spow(x, 0.5)", "select(x, 1, y)", "jump(x)",
                        "abs_pow(x, 0.5)", "sin(abs(x))"})
    CHECK(!is_smooth(parse(t)));
  for (const char* t : {"abs(x)", "min(x, y)", "max(x, y)*2", "spow(x, 0.5)", "spow(x, 7/9)", "sqrt(x)", "1/x"})
    CHECK(!has_discontinuity(parse(t)));
  for (const char* t : {"sign(x)", "jump(x)", "select(x, 1, -1)", "exp(sign(x))", "spow(x, -0.5)", "spow(x, 1/2 - 1)"})
    CHECK(has_discontinuity(parse(t)));
  CHECK(has_discontinuity(differentiate(parse("abs(x)"), 0)));
  CHECK(!is_smooth(differentiate(parse("abs(x)"), 0)));
}

TEST_CASE("mean-value forms are sound across kinks and jumps") {
  // f(x) - f(c) lies in f'(hull(x, c)) * (x - c), with the difference taken at 256 bits.
  const std::vector<std::string> texts = {"abs(x)",         "sign(x)",          "max(x, 0.3)",      "min(x, -0.2)",
                                          "spow(x, 0.5)",   "spow(x, 1.5)",     "spow(x, -0.5)",    "abs(x)*x",
                                          "sign(x)*x^2",    "max(sin(3*x), cos(2*x))", "abs_pow(x, 0.5)", "abs(abs(x) - 0.5)",
                                          "spow(x, 7/9) + sign(x - 0.25)"};
  std::mt19937_64 rng(5);
  UpwardRounding up;
  for (const std::string& t : texts) {
    const Expr f = parse_expression(t, {"x"});
    const Expr d = differentiate(f, 0);
    const Expr d2 = differentiate(d, 0);
    const Tape tf = Tape::compile({f, d}, 1), td = Tape::compile({d, d2}, 1);
    for (int k = 0; k < 200; ++k) {
      double x = random_in(rng, -1.0, 1.0), c = random_in(rng, -1.0, 1.0);
      if (k % 10 == 0) c = 0.0;
      if (k % 10 == 1) x = 0.0;
      if (k % 10 == 2) c = x;
      const Interval box(std::min(x, c), std::max(x, c));
      const std::vector<Interval> dv = tf.evaluate<Interval>({box});
      const std::vector<Interval> d2v = td.evaluate<Interval>({box});
      const Interval step = Interval(x) - Interval(c);
      const std::vector<MpfrFloat> fx = evaluate_mpfr(tf, {x}), fc = evaluate_mpfr(tf, {c});
      INFO(t << " x=" << x << " c=" << c);
      // First order: f.
      if (isfinite(fx[0]) && isfinite(fc[0])) {
        MpfrPrecision p(256);
        const MpfrFloat diff = fx[0] - fc[0];
        CHECK(encloses(dv[1] * step, diff));
      }
      // And the same for f' with f'' (the Hessian path: select and jump differentiated).
      if (isfinite(fx[1]) && isfinite(fc[1])) {
        MpfrPrecision p(256);
        const MpfrFloat diff = fx[1] - fc[1];
        CHECK(encloses(d2v[1] * step, diff));
      }
    }
  }
}

// ---- enclosure ---------------------------------------------------------------------------------

namespace {

const std::vector<std::string> kEnclosureTexts = {
    "x^2 + sin(y)*0.1",        "exp(-x^2)*cos(3*y)",         "sqrt(x^2 + y^2 + 1)",  "log(1 + x^2) - atan(y)",
    "atan(x/(1 + y^2))",       "tanh(x*y) + sigmoid(x - y)", "abs(x) - y*sign(x)",   "min(x, y) + max(x, 0.3*y)",
    "spow(x, 7/9) + spow(y, 1.5)", "pow(x^2 + 0.5, y)",      "(x - y)/(1 + x^2)",    "tan(0.5*x)",
    "x^-3 + y^5",              "2^3^2*x - pi*y",             "0.1*x + 0.2*y - 0.3",  "sqr(sin(x)) + sqr(cos(x))",
    "pow(abs(x) + 0.1, y)",    "sqrt(x)*y",                  "log(x)*y",             "1/x + y",
    "(x*y + 3*x - y/(1 + x^2))*(x - 0.5*y) + sqr(x + y)*0.25", "spow(x, -0.5) + abs_pow(y, -0.25)",
    "exp(x)*exp(-x) - 1",      "x - x*0.1*10"};

}  // namespace

TEST_CASE("interval and affine evaluation enclose 256-bit point values") {
  std::mt19937_64 rng(2024);
  std::size_t checked = 0;
  for (const std::string& t : kEnclosureTexts) {
    const Expr f = parse(t);
    std::vector<Expr> outputs = {f};
    for (const Expr& g : gradient(f, 2)) outputs.push_back(g);
    const Tape tape = Tape::compile(outputs, 2);
    for (int b = 0; b < 40; ++b) {
      std::vector<Interval> box;
      for (int i = 0; i < 2; ++i) {
        const double center = random_in(rng, -2.0, 2.0);
        const double radius = std::ldexp(random_in(rng, 0.0, 1.0), -static_cast<int>(rng() % 20));
        box.emplace_back(center - radius, center + radius);  // nearest rounding: some box, exact bounds
      }
      std::vector<Interval> iv;
      std::vector<Interval> av;
      {
        UpwardRounding up;
        iv = tape.evaluate<Interval>(box);
        AffineNoiseScope scope(2);
        std::vector<Affine> ab = {Affine::from_interval(box[0], 0), Affine::from_interval(box[1], 1)};
        for (const Affine& a : tape.evaluate<Affine>(ab)) av.push_back(a.to_interval());
      }
      for (int k = 0; k < 6; ++k) {
        std::vector<double> point;
        for (const Interval& r : box) point.push_back(k == 0 ? r.lower() : k == 1 ? r.upper() : random_in(rng, r.lower(), r.upper()));
        const std::vector<MpfrFloat> exact = evaluate_mpfr(tape, point);
        for (std::size_t j = 0; j < exact.size(); ++j) {
          if (!isfinite(exact[j])) continue;  // outside the domain (or a pole): no claim
          INFO(t << " output " << j << " at (" << point[0] << ", " << point[1] << ") box [" << box[0].lower() << ", "
                 << box[0].upper() << "] x [" << box[1].lower() << ", " << box[1].upper() << "]");
          REQUIRE(encloses(iv[j], exact[j]));
          REQUIRE(encloses(av[j], exact[j]));
          ++checked;
        }
      }
    }
  }
  CHECK(checked > 5000);
}

namespace {

// Expressions with subterms undefined on part of the plane, and where they are defined nowhere on a
// box [x] x [y] (a sufficient condition, exact for these cases).
struct PartialCase {
  const char* text;
  bool (*nowhere)(const Interval& x, const Interval& y);
};
const PartialCase kPartialCases[] = {
    {"0*log(x)", [](const Interval& x, const Interval&) { return x.upper() <= 0; }},
    {"log(x)*0 + y", [](const Interval& x, const Interval&) { return x.upper() <= 0; }},
    {"log(x) - log(x)", [](const Interval& x, const Interval&) { return x.upper() <= 0; }},
    {"sqrt(x) + (-sqrt(x)) + x*y", [](const Interval& x, const Interval&) { return x.upper() < 0; }},
    {"sqrt(x)/sqrt(x)", [](const Interval& x, const Interval&) { return x.upper() <= 0; }},
    {"0/x + y", [](const Interval& x, const Interval&) { return x.lower() == 0 && x.upper() == 0; }},
    {"0/(x - y)", [](const Interval& x, const Interval& y) {
       return x.lower() == x.upper() && y.lower() == y.upper() && x.lower() == y.lower();
     }},
    {"log(y)^0", [](const Interval&, const Interval& y) { return y.upper() <= 0; }},
    {"abs_pow(sqrt(x), 0) - y", [](const Interval& x, const Interval&) { return x.upper() < 0; }},
    {"(x - x)*sqrt(y - 1)", [](const Interval&, const Interval& y) { return y.upper() < 1; }},
    {"0*pow(x, y) + 1", [](const Interval& x, const Interval& y) { return x.upper() < 0 || (x.upper() == 0 && y.upper() <= 0); }},
    {"0*x^-2 - y", [](const Interval& x, const Interval&) { return x.lower() == 0 && x.upper() == 0; }},
    {"0*sqrt(-1 - x^2) + x", [](const Interval&, const Interval&) { return true; }},
    {"0/0 + x", [](const Interval&, const Interval&) { return true; }},
    {"x*log(y - 20) - x*log(y - 20)", [](const Interval&, const Interval& y) { return y.upper() <= 20; }},
};

}  // namespace

TEST_CASE("undefined subterms: enclosures contain every defined value and are empty where none is") {
  std::mt19937_64 rng(4242);
  std::size_t defined_points = 0, undefined_points = 0, empty_boxes = 0;
  for (const PartialCase& c : kPartialCases) {
    const Expr f = parse(c.text);
    CHECK_FALSE(f.is_total());
    const Tape tape = Tape::compile({f}, 2);
    for (int b = 0; b < 300; ++b) {
      std::vector<Interval> box;
      for (int i = 0; i < 2; ++i) {
        const double center = random_in(rng, -2.0, 2.0);
        // Some boxes are points, some have a zero bound: the domain boundaries of these cases.
        const int shape = static_cast<int>(rng() % 4);
        const double radius = shape == 0 ? 0.0 : std::ldexp(random_in(rng, 0.0, 1.0), -static_cast<int>(rng() % 8));
        if (shape == 1) box.emplace_back(0.0, radius);
        else if (shape == 2) box.emplace_back(-radius, 0.0);
        else box.emplace_back(center - radius, center + radius);
      }
      Interval iv, av;
      {
        UpwardRounding up;
        iv = tape.evaluate<Interval>(box)[0];
        AffineNoiseScope scope(2);
        av = tape.evaluate<Affine>({Affine::from_interval(box[0], 0), Affine::from_interval(box[1], 1)})[0].to_interval();
      }
      INFO(c.text << " over [" << box[0].lower() << ", " << box[0].upper() << "] x [" << box[1].lower() << ", "
                  << box[1].upper() << "] -> " << format_interval(iv) << " / " << format_interval(av));
      const bool nowhere = c.nowhere(box[0], box[1]);
      if (nowhere) {
        REQUIRE(is_empty(iv));
        REQUIRE(is_empty(av));
        ++empty_boxes;
      }
      for (int k = 0; k < 6; ++k) {
        std::vector<double> point;
        for (const Interval& r : box)
          point.push_back(k == 0 ? r.lower() : k == 1 ? r.upper() : random_in(rng, r.lower(), r.upper()));
        const MpfrFloat exact = evaluate_mpfr(tape, point)[0];
        INFO("at (" << point[0] << ", " << point[1] << ")");
        if (!isfinite(exact)) {
          ++undefined_points;
          continue;
        }
        REQUIRE_FALSE(nowhere);  // the predicate is right: a defined point is not on such a box
        REQUIRE(encloses(iv, exact));
        REQUIRE(encloses(av, exact));
        ++defined_points;
      }
    }
  }
  CHECK(defined_points > 5000);
  CHECK(undefined_points > 2000);
  CHECK(empty_boxes > 400);
}

TEST_CASE("double and MPFR evaluation agree away from kinks") {
  std::mt19937_64 rng(99);
  for (const std::string& t : kEnclosureTexts) {
    const Tape tape = Tape::compile({parse(t)}, 2);
    for (int k = 0; k < 20; ++k) {
      const double x = random_in(rng, 0.2, 1.9), y = random_in(rng, -1.5, 1.5);
      const double d = tape.evaluate<double>({x, y})[0];
      const MpfrFloat m = evaluate_mpfr(tape, {x, y})[0];
      if (!isfinite(m)) continue;
      INFO(t << " at " << x << ", " << y);
      CHECK(d == Approx(static_cast<double>(m)).epsilon(1e-12).margin(1e-12));
    }
  }
}

TEST_CASE("decimal constants are enclosed exactly") {
  UpwardRounding up;
  const Interval r = ieval(parse("0.1*3"), Interval(0.0));
  // 3/10 lies in r: lo * 10 < 3 < hi * 10, computed exactly by MPFR.
  mpfr_t a;
  mpfr_init2(a, 128);
  mpfr_set_d(a, r.lower(), MPFR_RNDN);
  mpfr_mul_ui(a, a, 10, MPFR_RNDN);
  CHECK(mpfr_cmp_ui(a, 3) < 0);
  mpfr_set_d(a, r.upper(), MPFR_RNDN);
  mpfr_mul_ui(a, a, 10, MPFR_RNDN);
  CHECK(mpfr_cmp_ui(a, 3) > 0);
  mpfr_clear(a);
  CHECK(r.lower() < r.upper());
  // The double evaluation uses the nearest doubles; the MPFR one the decimal text itself.
  const Tape t = Tape::compile({parse("0.1*3")}, 0);
  CHECK(t.evaluate<double>({})[0] == 0.1 * 3);
  MpfrPrecision p(256);
  const MpfrFloat m = evaluate_mpfr(t, {})[0];
  const MpfrFloat err = abs(m * 10 - 3);
  CHECK(err < MpfrFloat("1e-70"));
  CHECK(m.precision() >= 77);  // decimal digits of a 256-bit value
}

TEST_CASE("empty sets propagate") {
  UpwardRounding up;
  CHECK(is_empty(ieval(parse("sqrt(x)"), Interval(-2.0, -1.0))));
  CHECK(is_empty(ieval(parse("sqrt(x) + 1"), Interval(-2.0, -1.0))));
  CHECK(is_empty(ieval(parse("exp(log(x))*y"), Interval(-2.0, -1.0), Interval(1.0, 2.0))));
  CHECK(is_empty(ieval(parse("pow(x, y)"), Interval(-2.0, -1.0), Interval(1.0, 2.0))));
  CHECK(is_empty(ieval(parse("x^-1"), Interval(0.0))));
  CHECK(is_empty(ieval(differentiate(parse("sqrt(x)"), 0), Interval(-2.0, -1.0))));
  CHECK(same_interval(ieval(parse("sqrt(x)"), Interval(-1.0, 4.0)), Interval(0.0, 2.0)));
  AffineNoiseScope scope(1);
  const Tape t = Tape::compile({parse_expression("sqrt(x) + 1", {"x"})}, 1);
  CHECK(t.evaluate<Affine>({Affine::from_interval(Interval(-2.0, -1.0), 0)})[0].is_empty());
  CHECK(std::isnan(t.evaluate<double>({-1.0})[0]));
  // x^0 of an undefined value is undefined at a point too (std::pow(NaN, 0) would say 1).
  const Tape p = Tape::compile({parse_expression("log(x)^0 + spow(log(x), 0.5) + abs_pow(log(x), 0)", {"x"})}, 1);
  CHECK(std::isnan(p.evaluate<double>({-1.0})[0]));
  CHECK(p.evaluate<double>({2.0})[0] == Approx(2.0 + std::sqrt(std::log(2.0))));
  CHECK(!isfinite(evaluate_mpfr(p, {-1.0})[0]));
}

TEST_CASE("MPFR evaluation follows the working precision") {
  const Tape t = Tape::compile({parse_expression("x/3 + 0.1", {"x"})}, 1);
  const MpfrFloat lo = evaluate_mpfr(t, {1.0}, 64)[0];
  const MpfrFloat hi = evaluate_mpfr(t, {1.0}, 512)[0];
  CHECK(mpfr_get_prec(lo.backend().data()) >= 64);
  CHECK(mpfr_get_prec(lo.backend().data()) < 128);
  CHECK(mpfr_get_prec(hi.backend().data()) >= 512);
  MpfrPrecision p(600);
  const MpfrFloat exact = MpfrFloat(1) / 3 + MpfrFloat(1) / 10;
  CHECK(abs(hi - exact) < MpfrFloat("1e-150"));
  CHECK(abs(lo - exact) > MpfrFloat("1e-40"));
}

// ---- robustness --------------------------------------------------------------------------------

TEST_CASE("long expressions do not recurse deeply") {
  std::string text = "sin(x)";
  for (int i = 1; i < 20000; ++i) text += " + " + std::to_string(i) + "*sin(x)";
  Expr e = parse_expression(text, {"x"});
  const std::string printed = to_string(e);
  CHECK(parse_expression(printed, {"x"}) == e);
  const Expr d = differentiate(e, 0);
  const Tape t = Tape::compile({e, d}, 1);
  const std::vector<double> v = t.evaluate<double>({0.5});
  const double weight = 1.0 + 20000.0 * 19999.0 / 2.0;  // 1 + 1 + 2 + ... + 19999
  CHECK(v[0] == Approx(std::sin(0.5) * weight).epsilon(1e-9));
  CHECK(v[1] == Approx(std::cos(0.5) * weight).epsilon(1e-9));
  e = Expr();  // the chain is released iteratively
  CHECK(e.is_zero());
}

TEST_CASE("threads build and share expressions safely") {
  std::vector<std::string> texts;
  for (int i = 0; i < 400; ++i) texts.push_back("sin(x*" + std::to_string(i % 37) + " + y)^2 + " + std::to_string(i % 11) + "*x");
  std::vector<Expr> a, b;
  auto work = [&](std::vector<Expr>& out) {
    for (int round = 0; round < 5; ++round) {
      std::vector<Expr> local;
      for (const std::string& t : texts) local.push_back(differentiate(parse(t), 0));
      out = local;  // earlier rounds are dropped while the other thread builds the same nodes
    }
  };
  std::thread t1(work, std::ref(a)), t2(work, std::ref(b));
  t1.join();
  t2.join();
  REQUIRE(a.size() == texts.size());
  for (std::size_t i = 0; i < a.size(); ++i) CHECK(a[i] == b[i]);
}
