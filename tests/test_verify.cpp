// verify: the built-in problems, paving, thread-count independence, and the soundness campaign
// (every "proved" re-checked by dense high-precision sampling, every witness re-checked in MPFR).
#include <catch2/catch.hpp>

#include <cmath>
#include <random>
#include <sstream>

#include "app/builtin_specs.hpp"
#include "verify/spec_json.hpp"
#include "numerics/decimal.hpp"
#include "numerics/mpfr_scalar.hpp"
#include "verify/branch_and_bound.hpp"
#include "verify/paver.hpp"

using namespace sliver;
using namespace sliver::verify;

namespace {

struct Loaded {
  ItoProblem problem;
  CompiledCondition condition;
};

Loaded load(const std::string& json_text) {
  Loaded l;
  l.problem = verify::problem_from_json(parse_json_keeping_decimals(json_text));
  l.condition = compile_condition(l.problem);
  return l;
}

Loaded builtin(const std::string& name) { return load(app::builtin_spec_text(name)); }

CertifyOptions quiet_options(double min_width) {
  CertifyOptions o;
  o.min_width = min_width;
  o.quiet = true;
  return o;
}

// F at a point in 256-bit MPFR (a reference value, not a bound).
double reference_value(const CompiledCondition& c, const std::vector<double>& point) {
  MpfrPrecision precision(256);
  std::vector<MpfrFloat> in(point.begin(), point.end());
  const std::vector<MpfrFloat> out = c.value.evaluate(in);
  return out[0].convert_to<double>();
}

bool in_exclude_interior(const ItoProblem& p, const std::vector<double>& point) {
  if (p.exclude.empty()) return false;
  for (std::size_t i = 0; i < p.states.size(); ++i)
    if (!(point[i] > p.exclude[i].outer.lower() && point[i] < p.exclude[i].outer.upper())) return false;
  return true;
}

}  // namespace

TEST_CASE("Itô scalar example: proved for |p| <= 1.41, refuted for a box containing 1.42") {
  Loaded ok = builtin("ito-scalar");
  const CertifyResult proved = certify_ito_condition(ok.problem, ok.condition, quiet_options(1e-3));
  REQUIRE(proved.status == CertificateStatus::proved);
  REQUIRE(proved.margin < 0);
  REQUIRE(proved.boxes.undecided == 0);

  Loaded bad = builtin("ito-scalar-wide");
  const CertifyResult refuted = certify_ito_condition(bad.problem, bad.condition, quiet_options(1e-3));
  REQUIRE(refuted.status == CertificateStatus::refuted);
  REQUIRE(refuted.witness.has_value());
  const auto& w = *refuted.witness;
  REQUIRE(std::abs(w.point[1]) >= std::sqrt(2.0));  // p^2 >= 2 is where F >= 0 can hold
  REQUIRE(w.value_lower >= 0);
  REQUIRE(reference_value(bad.condition, w.point) >= 0);
}

TEST_CASE("Van der Pol on {V <= 2} minus a box is proved, independent of the thread count") {
  Loaded vdp = builtin("vanderpol");
  CertifyOptions one = quiet_options(1e-6);
  one.threads = 1;
  CertifyOptions two = one;
  two.threads = 2;
  const CertifyResult a = certify_ito_condition(vdp.problem, vdp.condition, one);
  const CertifyResult b = certify_ito_condition(vdp.problem, vdp.condition, two);
  REQUIRE(a.status == CertificateStatus::proved);
  REQUIRE(b.status == CertificateStatus::proved);
  REQUIRE(a.boxes.proved == b.boxes.proved);
  REQUIRE(a.boxes.discarded == b.boxes.discarded);
  REQUIRE(a.margin == b.margin);
}

TEST_CASE("Van der Pol beyond the tangency level c* = 2.30448 is not proved") {
  std::string text = app::builtin_spec_text("vanderpol");
  const std::string from = "x2^2 - 2\"";
  text.replace(text.find(from), from.size(), "x2^2 - 2.4\"");
  Loaded vdp = load(text);
  CertifyOptions o = quiet_options(1e-4);
  o.max_boxes = 200000;
  const CertifyResult r = certify_ito_condition(vdp.problem, vdp.condition, o);
  REQUIRE(r.status != CertificateStatus::proved);
}

TEST_CASE("motor rig under state feedback is certified for the whole parameter box") {
  Loaded rig = builtin("motor-rig");
  const CertifyResult r = certify_ito_condition(rig.problem, rig.condition, quiet_options(1e-3));
  REQUIRE(r.status == CertificateStatus::proved);
}

TEST_CASE("paving the Itô example recovers (-sqrt 2, sqrt 2)") {
  Loaded ito = builtin("ito-scalar-pave");
  PaveOptions o;
  o.paved = {1};
  o.tolerance = 1e-4;
  o.quiet = true;
  const PaveResult r = pave_parameters(ito.problem, ito.condition, o);
  const double root2 = std::sqrt(2.0);
  double certified_lo = kInf, certified_hi = -kInf;
  for (const PavedBox& b : r.boxes) {
    const Interval& p = b.box[0];
    if (b.cls == PaveClass::certified) {
      // Soundness: a certified box lies strictly inside (-sqrt 2, sqrt 2).
      REQUIRE(p.upper() < root2);
      REQUIRE(p.lower() > -root2);
      certified_lo = std::min(certified_lo, p.lower());
      certified_hi = std::max(certified_hi, p.upper());
    }
    if (b.cls == PaveClass::refuted && b.witness_for_whole_box) {
      REQUIRE((p.lower() >= 1.414 || p.upper() <= -1.414));
    }
  }
  REQUIRE(certified_hi > root2 - 2e-3);
  REQUIRE(certified_lo < -root2 + 2e-3);
  REQUIRE(r.volume_certified > 0.7);
}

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

TEST_CASE("single-use conditions are recognised (the evaluator then skips the centered and affine forms)") {
  // x^2 (-1 + 0.5 p^2): each variable once after the polynomial normal form.
  CHECK(builtin("ito-scalar").condition.single_use);
  // Van der Pol's F has x1 and x2 in several terms.
  CHECK_FALSE(builtin("vanderpol").condition.single_use);
  CHECK_FALSE(builtin("motor-rig").condition.single_use);
  // A shared subexpression used twice counts twice.
  const Loaded shared = load(R"({"states": {"x": [-1, 1]}, "drift": ["-sin(x) - sin(x)^3"], "V": "0.5*x^2"})");
  CHECK_FALSE(shared.condition.single_use);
  // Skipping them changes no verdict: the Itô example is still proved, its wide box still refuted.
  const Loaded ito = builtin("ito-scalar"), wide = builtin("ito-scalar-wide");
  CHECK(certify_ito_condition(ito.problem, ito.condition, quiet_options(1e-3)).status == CertificateStatus::proved);
  CHECK(certify_ito_condition(wide.problem, wide.condition, quiet_options(1e-3)).status == CertificateStatus::refuted);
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
