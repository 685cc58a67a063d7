// verify/positive_definite and the verdicts built on it: a decrease proof is a Lyapunov certificate
// only when V is proved positive definite; an empty region is vacuous, never proved; the memory
// budget ends in unknown; the result JSON and exit codes.
#include <catch2/catch.hpp>

#include "numerics/interrupt.hpp"
#include <cmath>
#include <random>
#include <sstream>

#include "numerics/json_input.hpp"
#include "numerics/mpfr_scalar.hpp"
#include "numerics/tape.hpp"
#include "numerics/rounding.hpp"
#include "verify/branch_and_bound.hpp"
#include "verify/memory_budget.hpp"
#include "verify/paver.hpp"
#include "verify/positive_definite.hpp"
#include "verify/result_json.hpp"
#include "verify/spec_json.hpp"

using namespace sliver;
using namespace sliver::verify;

namespace {

ItoProblem problem(const std::string& text) { return problem_from_json(parse_json_keeping_decimals(text)); }

bool positive_definite(const std::string& text) { return prove_positive_definite(problem(text), {}).proved; }

CertifyResult certify(const std::string& text, CertifyOptions o = {}) {
  const ItoProblem p = problem(text);
  const CompiledCondition c = compile_condition(p);
  o.quiet = true;
  return certify_ito_condition(p, c, o);
}

}  // namespace

TEST_CASE("interval Cholesky: positive definite matrices pass, indefinite and singular ones do not") {
  UpwardRounding up;
  CHECK(interval_cholesky_succeeds({Interval(2.0), Interval(-1.0), Interval(-1.0), Interval(2.0)}, 2));
  CHECK_FALSE(interval_cholesky_succeeds({Interval(1.0), Interval(2.0), Interval(2.0), Interval(1.0)}, 2));
  // Singular: [[1, 1], [1, 1]] is only semidefinite.
  CHECK_FALSE(interval_cholesky_succeeds({Interval(1.0), Interval(1.0), Interval(1.0), Interval(1.0)}, 2));
  // An interval family: every member [[2, e], [e, 2]] with |e| <= 1 is definite; with |e| <= 2.5 not.
  CHECK(interval_cholesky_succeeds({Interval(2.0), Interval(-1.0, 1.0), Interval(-1.0, 1.0), Interval(2.0)}, 2));
  CHECK_FALSE(interval_cholesky_succeeds({Interval(2.0), Interval(-2.5, 2.5), Interval(-2.5, 2.5), Interval(2.0)}, 2));
  CHECK_FALSE(interval_cholesky_succeeds({Interval(1.0), Interval(0.0), Interval(0.0), Interval(0.0, kInf)}, 2));
}

TEST_CASE("positive definiteness of V: quadratic P, general V, parameters") {
  CHECK(positive_definite(R"J({"states": {"x": [-1, 1], "y": [-1, 1]}, "drift": ["-x", "-y"], "P": [[2, 1], [1, 2]]})J"));
  // Indefinite P (the P of a diverging state-feedback loop has this sign pattern).
  CHECK_FALSE(positive_definite(R"J({"states": {"x": [-1, 1], "y": [-1, 1]}, "drift": ["-x", "-y"], "P": [[1, 0], [0, -1e-4]]})J"));
  CHECK_FALSE(positive_definite(R"J({"states": {"x": [-1, 1]}, "drift": ["x"], "V": "-x^2/2"})J"));
  // V(0) != 0, or a linear term (gradient at 0 not 0).
  CHECK_FALSE(positive_definite(R"J({"states": {"x": [-1, 1]}, "drift": ["-x"], "V": "x^2 + 1"})J"));
  CHECK_FALSE(positive_definite(R"J({"states": {"x": [-1, 1]}, "drift": ["-x"], "V": "x^2 + 0.1*x"})J"));
  // Not convex on the box but positive: the branch and bound outside a small box around 0 decides.
  CHECK(positive_definite(R"J({"states": {"x": [-3, 3], "y": [-3, 3]}, "drift": ["-x", "-y"], "V": "x^2 + y^2 - 0.025*x^4"})J"));
  // Positive near 0, negative at |x| = 2: V <= 0 somewhere in the box.
  const PositiveDefiniteResult r =
      prove_positive_definite(problem(R"J({"states": {"x": [-3, 3]}, "drift": ["-x"], "V": "x^2 - 0.25*x^4"})J"), {});
  CHECK_FALSE(r.proved);
  CHECK(r.reason.find("V <= 0") != std::string::npos);
  // Not smooth: the Hessian argument does not apply (V = -|x| + 2 x^2 is negative near 0).
  CHECK_FALSE(positive_definite(R"J({"states": {"x": [-1, 1]}, "drift": ["-x"], "V": "2*x^2 - abs(x)"})J"));
  // Parameters in V: definite for every a in [1, 2], not for a in [-1, 2].
  CHECK(positive_definite(R"J({"states": {"x": [-1, 1]}, "params": {"a": [1, 2]}, "drift": ["-x"], "V": "a*x^2"})J"));
  CHECK_FALSE(positive_definite(R"J({"states": {"x": [-1, 1]}, "params": {"a": [-1, 2]}, "drift": ["-x"], "V": "a*x^2"})J"));
  // The whole state box counts, not only the part outside the exclude box or inside constraints.
  CHECK_FALSE(positive_definite(
      R"J({"states": {"x": [-3, 3]}, "exclude": {"x": [-2.5, 2.5]}, "drift": ["-x"], "V": "x^2 - 0.25*x^4"})J"));
  // Undefined on part of the box: sqrt(x) for x < 0.
  CHECK_FALSE(positive_definite(R"J({"states": {"x": [-1, 1]}, "drift": ["-x"], "V": "x^2 + x^2*sqrt(x + 0.5)"})J"));
  CHECK(positive_definite(R"J({"states": {"x": [-0.4, 1]}, "drift": ["-x"], "V": "x^2 + x^2*sqrt(x + 0.5)"})J"));
}

TEST_CASE("verdicts: decrease only, Lyapunov certificate, vacuous, exit codes") {
  // dx = x with V = -x^2/2: the decrease holds, V is negative definite: not a Lyapunov certificate.
  const CertifyResult unstable = certify(R"J({"states": {"x": [-1, 1]}, "exclude": {"x": [-0.1, 0.1]}, "drift": ["x"], "V": "-x^2/2"})J");
  REQUIRE(unstable.status == CertificateStatus::proved);
  CHECK_FALSE(unstable.lyapunov);
  CHECK_FALSE(unstable.lyapunov_note.empty());
  const Json j = certify_result_json(problem(R"J({"states": {"x": [-1, 1]}, "drift": ["x"], "V": "-x^2/2"})J"), unstable);
  CHECK(j["lyapunov"] == false);
  CHECK(j["status"] == "proved");

  const CertifyResult stable = certify(R"J({"states": {"x": [-1, 1]}, "exclude": {"x": [-0.1, 0.1]}, "drift": ["-x"], "V": "x^2/2"})J");
  REQUIRE(stable.status == CertificateStatus::proved);
  CHECK(stable.lyapunov);

  // A constraint that empties the region: vacuous, exit 30, never proved.
  const CertifyResult empty = certify(R"J({"states": {"x": [-1, 1]}, "drift": ["x"], "V": "x^2", "constraints": ["2 - x^2"]})J");
  CHECK(empty.status == CertificateStatus::vacuous);
  CHECK_FALSE(empty.lyapunov);
  CHECK(certificate_exit_code(CertificateStatus::proved) == 0);
  CHECK(certificate_exit_code(CertificateStatus::refuted) == 10);
  CHECK(certificate_exit_code(CertificateStatus::unknown) == 20);
  CHECK(certificate_exit_code(CertificateStatus::vacuous) == 30);
}

TEST_CASE("pave: parameter boxes whose region is empty are vacuous, not certified") {
  // F = (a - 1.2) x^2: decreasing for a < 1.2; the constraint a <= 1.5 empties the region beyond.
  const ItoProblem p = problem(R"J({"states": {"x": [-1, 1]}, "exclude": {"x": [-0.1, 0.1]}, "params": {"a": [0, 2]},
      "drift": ["(a - 1.2)*x"], "V": "x^2/2", "constraints": ["a - 1.5"]})J");
  const CompiledCondition c = compile_condition(p);
  PaveOptions o;
  o.paved = {1};
  o.tolerance = 0.1;
  o.quiet = true;
  const PaveResult r = pave_parameters(p, c, o);
  CHECK(r.vacuous > 0);
  CHECK(r.certified > 0);
  for (const auto& b : r.boxes) {
    if (b.cls == PaveClass::certified) CHECK(b.box[0].upper() <= 1.2);
    if (b.cls == PaveClass::vacuous) CHECK(b.box[0].lower() >= 1.5);
  }
}

TEST_CASE("memory budget: a search that outgrows it ends unknown with the reason") {
  CertifyOptions o;
  o.min_width = 1e-3;
  // Van der Pol on the level set {V <= 2} minus a box around the origin.
  const std::string vanderpol = R"json({"states": {"x1": [-3, 3], "x2": [-3, 3]},
    "exclude": {"x1": [-0.05, 0.05], "x2": [-0.05, 0.05]}, "drift": ["-x2", "x1 - (1 - x1^2)*x2"],
    "V": "1.5*x1^2 - x1*x2 + x2^2", "constraints": ["1.5*x1^2 - x1*x2 + x2^2 - 2"]})json";
  CHECK(certify(vanderpol, o).status == CertificateStatus::proved);
  // The same proof needs waves of more boxes than 2 KiB hold.
  o.max_memory = 2 * 1024;
  const CertifyResult r = certify(vanderpol, o);
  CHECK(r.status == CertificateStatus::unknown);
  CHECK(r.budget_exhausted == "memory");
  CHECK(r.boxes.undecided > 0);
  CHECK(parse_memory_size("512") == 512);
  CHECK(parse_memory_size("4K") == 4096);
  CHECK(parse_memory_size("3M") == 3u << 20);
  CHECK(parse_memory_size("2g") == std::size_t{2} << 30);
  for (const char* bad : {"", "0", "-1", "1.5G", "12Q", "99999999999999999999"}) CHECK_THROWS_AS(parse_memory_size(bad), std::invalid_argument);
  CHECK(default_memory_budget() > 0);
}

TEST_CASE("an interrupt stops the branch and bound with Interrupted") {
  set_interrupt_signal(15);
  CHECK_THROWS_AS(certify(R"J({"states": {"x": [-1, 1]}, "exclude": {"x": [-0.1, 0.1]}, "drift": ["-x"], "V": "x^2"})J"), Interrupted);
  set_interrupt_signal(0);
  CHECK(certify(R"J({"states": {"x": [-1, 1]}, "exclude": {"x": [-0.1, 0.1]}, "drift": ["-x"], "V": "x^2"})J").status ==
        CertificateStatus::proved);
}

TEST_CASE("soundness campaign: every V proved positive definite is positive at dense sample points") {
  std::mt19937 rng(20261216);
  std::uniform_real_distribution<double> coefficient(-1.0, 1.0);
  int proved = 0, not_proved = 0;
  for (int trial = 0; trial < 60; ++trial) {
    // Quadratic part near the boundary of definiteness, plus cubic and quartic terms.
    const double a = 0.05 + std::abs(coefficient(rng)), c = 0.05 + std::abs(coefficient(rng));
    const double b = 2.2 * std::sqrt(a * c) * coefficient(rng);
    const double d = coefficient(rng), e = coefficient(rng), f = coefficient(rng);
    const double reach = 0.5 + 2 * std::abs(coefficient(rng));
    std::ostringstream v;
    v.precision(17);
    v << a << "*x^2 + " << b << "*x*y + " << c << "*y^2 + " << d << "*x^3 + " << e << "*x^4 + " << f << "*y^4";
    std::ostringstream spec;
    spec.precision(17);
    spec << R"({"states": {"x": [)" << -reach << ", " << reach << R"(], "y": [)" << -reach << ", " << reach
         << R"(]}, "drift": ["-x", "-y"], "V": ")" << v.str() << R"("})";
    const ItoProblem p = problem(spec.str());
    PositiveDefiniteOptions o;
    o.max_boxes = 20'000;
    const PositiveDefiniteResult r = prove_positive_definite(p, o);
    if (!r.proved) {
      ++not_proved;
      continue;
    }
    ++proved;
    const expr::Tape tape = expr::Tape::compile({lyapunov_expression(p)}, 2);
    MpfrPrecision precision(256);
    for (int i = 0; i <= 60; ++i) {
      for (int j = 0; j <= 60; ++j) {
        if (i == 30 && j == 30) continue;  // the origin
        const double x = -reach + 2 * reach * i / 60.0, y = -reach + 2 * reach * j / 60.0;
        const std::vector<MpfrFloat> in{MpfrFloat(x), MpfrFloat(y)};
        INFO(v.str() << " at (" << x << ", " << y << ")");
        REQUIRE(tape.evaluate(in)[0] > 0);
      }
    }
  }
  CHECK(proved > 5);
  CHECK(not_proved > 5);
  WARN("positive-definiteness campaign: " << proved << " proved, " << not_proved << " not proved");
}
