// The built-in verify specs of the command line (`builtin:NAME`): the Itô scalar example proved and
// refuted on either side of |p| = sqrt 2 and paved, Van der Pol on a level set (independent of the
// thread count, not proved beyond the tangency level), the motor rig proved, and which ones are
// recognised as single-use conditions.
#include <catch2/catch.hpp>

#include <cmath>

#include "app/builtin_specs.hpp"
#include "numerics/mpfr_scalar.hpp"
#include "verify/branch_and_bound.hpp"
#include "verify/paver.hpp"
#include "verify/spec_json.hpp"
#include "verify_test_support.hpp"

using namespace sliver;
using namespace sliver::verify;
using sliver_test::Loaded;
using sliver_test::load;
using sliver_test::quiet_options;
using sliver_test::reference_value;

namespace {

Loaded builtin(const std::string& name) { return load(app::builtin_spec_text(name)); }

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

