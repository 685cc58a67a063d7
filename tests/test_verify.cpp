// verify: the soundness campaign (every "proved" re-checked by dense high-precision sampling, every
// witness re-checked in MPFR), bad specs, and conditions undefined on part of the region. The
// built-in problems are tested in test_builtin_specs.cpp (they belong to the command line).
#include <catch2/catch.hpp>

#include <cmath>
#include <random>
#include <sstream>

#include "verify/spec_json.hpp"
#include "numerics/decimal.hpp"
#include "numerics/mpfr_scalar.hpp"
#include "verify/branch_and_bound.hpp"
#include "verify/paver.hpp"
#include "verify_test_support.hpp"

using namespace sliver;
using namespace sliver::verify;
using sliver_test::Loaded;
using sliver_test::load;
using sliver_test::quiet_options;
using sliver_test::reference_value;

namespace {

bool in_exclude_interior(const ItoProblem& p, const std::vector<double>& point) {
  if (p.exclude.empty()) return false;
  for (std::size_t i = 0; i < p.states.size(); ++i)
    if (!(point[i] > p.exclude[i].outer.lower() && point[i] < p.exclude[i].outer.upper())) return false;
  return true;
}

}  // namespace

TEST_CASE("soundness campaign: random problems, proofs re-checked by dense sampling") {
  std::mt19937_64 rng(20261212);
  std::uniform_real_distribution<double> coef(-2.0, 2.0);
  std::uniform_int_distribution<int> digits(0, 999);
  auto decimal = [&](double scale) {
    std::ostringstream s;
    const int d = digits(rng);
    s << (coef(rng) < 0 ? "-" : "") << static_cast<int>(std::abs(coef(rng)) * scale) << "." << d;
    return s.str();
  };
  int proved = 0, refuted = 0, unknown = 0;
  for (int trial = 0; trial < 60; ++trial) {
    // Linear part with a random (often stabilising) matrix, a small nonlinearity, multiplicative
    // noise and a random quadratic V.
    std::ostringstream spec;
    spec << R"({"states": {"x1": [-1, 1], "x2": [-1, 1]}, "exclude": {"x1": [-0.1, 0.1], "x2": [-0.1, 0.1]},)"
         << R"("params": {"p": [)" << "-0." << digits(rng) << ", 0." << digits(rng) << R"(]},)"
         << R"("drift": ["-)" << decimal(2) << "*x1 + " << decimal(1) << "*x2 + p*x1*x2\", \"" << decimal(1)
         << "*x1 - " << decimal(2) << "*x2 + " << decimal(1) << "*x1^3\"],"
         << R"("diffusion": [["0.)" << digits(rng) << R"(*p*x1"], ["0.)" << digits(rng) << R"(*x2"]],)"
         << R"("V": "0.5*x1^2 + )" << "0." << digits(rng) << R"(*x1*x2 + x2^2",)"
         << R"("q": [0.01, 0.01]})";
    Loaded l = load(spec.str());
    CertifyOptions o = quiet_options(2e-2);
    o.max_boxes = 20000;
    const CertifyResult r = certify_ito_condition(l.problem, l.condition, o);
    if (r.status == CertificateStatus::proved) {
      ++proved;
      std::uniform_real_distribution<double> unit(-1.0, 1.0);
      const Interval prange = l.problem.params[0].inner;
      std::uniform_real_distribution<double> pdist(prange.lower(), prange.upper());
      int checked = 0;
      while (checked < 400) {
        std::vector<double> point{unit(rng), unit(rng), pdist(rng)};
        if (in_exclude_interior(l.problem, point)) continue;
        ++checked;
        INFO(spec.str());
        REQUIRE(reference_value(l.condition, point) < 0);
      }
    } else if (r.status == CertificateStatus::refuted) {
      ++refuted;
      INFO(spec.str());
      REQUIRE(r.witness->value_lower >= 0);
      REQUIRE(reference_value(l.condition, r.witness->point) >= 0);
      REQUIRE(!in_exclude_interior(l.problem, r.witness->point));
    } else {
      ++unknown;
    }
  }
  // The campaign must exercise both verdicts to mean anything.
  REQUIRE(proved > 0);
  REQUIRE(refuted > 0);
  WARN("campaign: " << proved << " proved, " << refuted << " refuted, " << unknown << " unknown");
}

TEST_CASE("bad specs are rejected with one-line reasons") {
  auto reject = [](const std::string& text, const std::string& fragment) {
    try {
      load(text);
      FAIL("accepted: " << text);
    } catch (const std::invalid_argument& e) {
      INFO(e.what());
      REQUIRE(std::string(e.what()).find(fragment) != std::string::npos);
      REQUIRE(std::string(e.what()).find('\n') == std::string::npos);
    }
  };
  reject(R"({"states": {"x": [1, -1]}, "drift": ["-x"], "V": "x^2"})", "inverted");
  reject(R"({"states": {"x": [-1, 1]}, "drift": ["-y"], "V": "x^2"})", "unknown variable");
  reject(R"({"states": {"x": [-1, 1]}, "drift": ["-x", "x"], "V": "x^2"})", "drift");
  reject(R"({"states": {"x": [-1, 1]}, "drift": ["-x"], "V": "x^2", "P": [[1]]})", "exactly one");
  reject(R"({"states": {"x": [-1, 1]}, "drift": ["-x"]})", "exactly one");
  reject(R"({"states": {"x": [-1, 1], "y": [-1, 1]}, "drift": ["-x", "-y"], "P": [[1, 0.5], [0.4, 1]]})", "symmetric");
  reject(R"({"states": {"x": [-1, 1], "y": [-1, 1]}, "drift": ["-x", "-y"], "P": [[1, 0], [0, 1], [0, 0]]})", "P");
  reject(R"({"states": {"x": [-1, 1]}, "exclude": {"x": [-2, 0.1]}, "drift": ["-x"], "V": "x^2"})", "strictly inside");
  reject(R"({"states": {"x": [-1, 1]}, "drift": ["-x"], "V": "x^2", "q": [-1]})", "q[0]");
  reject(R"({"states": {"x": [-1, "nan"]}, "drift": ["-x"], "V": "x^2"})", "not a number");
  reject(R"({"states": {"x": [-1, 1]}, "drift": ["-x"], "V": "x^2", "bogus": 1})", "unknown key");
}

TEST_CASE("F is only proved where it is defined") {
  // sqrt(x) is undefined for x < 0: the enclosure over the defined part must not count as a proof.
  Loaded l = load(R"({"states": {"x": [-1, 1]}, "exclude": {"x": [-0.5, 0.5]}, "drift": ["-sqrt(x) - x"], "V": "0.5*x^2"})");
  const CertifyResult r = certify_ito_condition(l.problem, l.condition, quiet_options(1e-3));
  REQUIRE(r.status != CertificateStatus::proved);
}

TEST_CASE("a drift with a subterm undefined on the whole region is never proved") {
  // 0*log(x - 20) is undefined for every x in [-1, 1]: the spec states nothing there, so neither the
  // zero factor nor a cancellation may turn it into a provable condition.
  for (const char* drift : {"-x + 0*log(x - 20)", "-x + log(x - 20) - log(x - 20)", "-x*log(x - 20)^0",
                            "-x + 0/(x - x)"}) {
    INFO(drift);
    const std::string text = std::string(R"json({"states": {"x": [-1, 1]}, "exclude": {"x": [-0.1, 0.1]},
      "drift": [")json") + drift + R"json("], "V": "0.5*x^2"})json";
    Loaded l = load(text);
    CHECK_FALSE(l.condition.domain.empty());
    CertifyOptions o = quiet_options(0.05);
    o.threads = 1;
    const CertifyResult r = certify_ito_condition(l.problem, l.condition, o);
    CHECK(r.status != CertificateStatus::proved);
  }
  // The same drift without the undefined subterm is proved, so the test above can fail.
  Loaded ok = load(R"json({"states": {"x": [-1, 1]}, "exclude": {"x": [-0.1, 0.1]}, "drift": ["-x + 0*log(x + 20)"], "V": "0.5*x^2"})json");
  CertifyOptions o = quiet_options(0.05);
  o.threads = 1;
  CHECK(certify_ito_condition(ok.problem, ok.condition, o).status == CertificateStatus::proved);
}

TEST_CASE("a box around the exclude box with F(c) >= 0 is refuted at its center or cut at the exclude box") {
  UpwardRounding up;
  // F = -x^2 on [-1, 1] (F(0) = 0 at the center, inside the exclude box): cut at both exclude
  // bounds at once (the piece between them is the exclude box).
  {
    Loaded l = load(R"({"states": {"x": [-1, 1]}, "exclude": {"x": [-0.125, 0.125]}, "drift": ["-x"], "V": "0.5*x^2"})");
    BoxProcessor processor(l.problem, l.condition, EnclosureOptions{}, 1e-3);
    BoxOutcome out;
    processor.process(initial_box(l.problem), {}, out);
    REQUIRE(out.verdict == BoxVerdict::split);
    CHECK(out.split_dim == 0);
    REQUIRE(out.children.size() == 3);
    CHECK(out.children[0][0].lower() == -1);
    CHECK(out.children[0][0].upper() == -0.125);
    CHECK(out.children[1][0].lower() == -0.125);
    CHECK(out.children[1][0].upper() == 0.125);
    CHECK(out.children[2][0].lower() == 0.125);
    CHECK(out.children[2][0].upper() == 1);
    // The middle piece is discarded, the outer ones are proved.
    CHECK(processor.process(out.children[1]).verdict == BoxVerdict::discarded);
    CHECK(processor.process(out.children[0]).verdict == BoxVerdict::proved);
  }
  // Two states, the second wider than the exclude box: the piece between the cuts would not lie in
  // the exclude box, so the box is cut at one bound only.
  {
    Loaded l = load(R"({"states": {"x": [-1, 1], "y": [-0.5, 0.5]}, "exclude": {"x": [-0.125, 0.125], "y": [-0.125, 0.125]},
                       "drift": ["-x", "-y"], "V": "0.5*x^2 + 0.5*y^2"})");
    BoxProcessor processor(l.problem, l.condition, EnclosureOptions{}, 1e-3);
    BoxOutcome out;
    processor.process(initial_box(l.problem), {}, out);
    REQUIRE(out.verdict == BoxVerdict::split);
    CHECK(out.split_dim == 0);
    REQUIRE(out.children.size() == 2);
    CHECK(out.children[0][0].upper() == -0.125);
    CHECK(out.children[1][0].lower() == -0.125);
  }
  // F = x^2 on [-1, 3]: F(1) = 1 >= 0 at the center, a point of the region: refuted there.
  {
    Loaded l = load(R"({"states": {"x": [-1, 3]}, "exclude": {"x": [-0.125, 0.125]}, "drift": ["x"], "V": "0.5*x^2"})");
    BoxProcessor processor(l.problem, l.condition, EnclosureOptions{}, 1e-3);
    BoxOutcome out;
    processor.process(initial_box(l.problem), {}, out);
    REQUIRE(out.verdict == BoxVerdict::refuted);
    CHECK(out.method == LeafMethod::witness_center);
    REQUIRE(out.witness);
    CHECK(out.witness->point[0] == 1.0);
    CHECK(reference_value(l.condition, out.witness->point) >= 0);
  }
}
