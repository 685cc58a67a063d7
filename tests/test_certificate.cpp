// Replayable certificates: verify and pave runs write them, the independent checker (check/) confirms
// them, and tampered ones are rejected naming what fails.
#include <catch2/catch.hpp>

#include <cstdio>
#include <random>

#include "app/builtin_specs.hpp"
#include "check/affine_form.hpp"
#include "check/polynomial_form.hpp"
#include "check/replay.hpp"
#include "cli_run.hpp"
#include "numerics/json_decimal.hpp"
#include "verify/branch_and_bound.hpp"
#include "verify/certificate_json.hpp"
#include "verify/paver.hpp"
#include "verify/spec_json.hpp"

using namespace sliver;

namespace {

// The certificate of a verify run, read back from its JSON text (as `sliver check` reads a file).
Json verify_certificate(const Json& spec, verify::CertificateStatus expected) {
  const verify::ItoProblem problem = verify::problem_from_json(spec);
  const verify::CompiledCondition condition = verify::compile_condition(problem);
  verify::CertifyOptions options;
  options.quiet = true;
  options.threads = 1;
  options.min_width = problem.min_width;
  verify::CertificateTree tree;
  options.tree = &tree;
  const verify::CertifyResult r = verify::certify_ito_condition(problem, condition, options);
  REQUIRE(r.status == expected);
  verify::CertificateInfo info;
  info.command = "verify";
  info.claim = Json{{"status", verify::to_string(r.status)}};
  return Json::parse(dump_json(verify::certificate_json(spec, problem, tree, info), 1));
}

Json pave_certificate(const Json& spec, const std::string& over) {
  const verify::ItoProblem problem = verify::problem_from_json(spec);
  const verify::CompiledCondition condition = verify::compile_condition(problem);
  verify::PaveOptions options;
  options.quiet = true;
  options.threads = 1;
  options.paved = {problem.states.size()};
  options.tolerance = width(problem.params[0].outer) / 16;
  options.min_width = problem.min_width;
  verify::CertificateTree tree;
  options.tree = &tree;
  const verify::PaveResult r = verify::pave_parameters(problem, condition, options);
  REQUIRE(r.certified > 0);
  REQUIRE(r.refuted > 0);
  verify::CertificateInfo info;
  info.command = "pave";
  info.paved = {over};
  info.claim = Json{{"certified", r.certified}, {"refuted", r.refuted}, {"undecided", r.undecided}, {"vacuous", r.vacuous}};
  return Json::parse(dump_json(verify::certificate_json(spec, problem, tree, info), 1));
}

std::string hex(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%a", v);
  return buf;
}

bool rejected_with(const Json& cert, const std::string& fragment) {
  const check::ReplayReport r = check::replay_certificate(cert);
  INFO("failure: " << r.failure);
  return !r.confirmed && r.failure.find(fragment) != std::string::npos;
}

// A spec with a decimal constant that no double equals.
const char* kDecimalSpec = R"({
  "states": {"x": [-1, 1]},
  "exclude": {"x": [-0.1, 0.1]},
  "constants": {"a": 0.1},
  "drift": ["-x + a*x"],
  "V": "0.5*x^2"
})";

}  // namespace

TEST_CASE("certificates of proved, refuted and paving runs are confirmed by the checker") {
  const Json proved = verify_certificate(app::load_spec("builtin:vanderpol"), verify::CertificateStatus::proved);
  check::ReplayReport r = check::replay_certificate(proved);
  INFO(r.failure);
  CHECK(r.confirmed);
  CHECK(r.status == "proved");
  CHECK(r.counts[0] > 0);
  CHECK(r.counts[3] > 0);  // constraint leaves

  const Json refuted = verify_certificate(app::load_spec("builtin:ito-scalar-wide"), verify::CertificateStatus::refuted);
  r = check::replay_certificate(refuted);
  CHECK(r.confirmed);
  CHECK(r.status == "refuted");

  const Json paving = pave_certificate(app::load_spec("builtin:ito-scalar-pave"), "p");
  r = check::replay_certificate(paving);
  INFO(r.failure);
  CHECK(r.confirmed);
  CHECK(r.command == "pave");
  CHECK(r.status.find("certified") != std::string::npos);
}

TEST_CASE("tampered certificates are rejected, naming the first failing item") {
  const Json proved = verify_certificate(app::load_spec("builtin:vanderpol"), verify::CertificateStatus::proved);
  REQUIRE(check::replay_certificate(proved).confirmed);

  SECTION("a leaf removed") {
    Json c = proved;
    std::vector<std::uint8_t> bytes = verify::unpack_bytes(c["tree"]["data"].get<std::string>());
    bytes.pop_back();  // the last leaf of the preorder
    c["tree"]["data"] = verify::pack_bytes(bytes);
    c["tree"]["bytes"] = bytes.size();
    CHECK(rejected_with(c, "incomplete"));
  }
  SECTION("a bound changed") {
    Json c = proved;
    Json& enclosure = c["problem"]["states"][0]["enclosure"];
    const double hi = std::strtod(enclosure[1].get<std::string>().c_str(), nullptr);
    enclosure[1] = hex(hi * 0.5);
    CHECK(rejected_with(c, "upper bound is below the written"));
  }
  SECTION("a state range widened along with its enclosure") {
    Json c = proved;
    Json& s = c["problem"]["states"][0];
    s["range"][1] = "5";
    s["enclosure"][1] = hex(5.0);
    CHECK(rejected_with(c, "tree root"));
  }
  SECTION("a verdict flipped") {
    Json c = verify_certificate(app::load_spec("builtin:ito-scalar-wide"), verify::CertificateStatus::refuted);
    std::vector<std::uint8_t> bytes = verify::unpack_bytes(c["tree"]["data"].get<std::string>());
    // Leaf 0 (refuted) flipped to proved, its witness dropped and the claim made "proved".
    std::size_t first_leaf = 0;
    while (!(bytes[first_leaf] & 0x80)) first_leaf += 2;
    bytes[first_leaf] = 0x80 | (0 << 4) | 1;
    bytes.back() = 0x80 | (0 << 4) | 1;
    c["tree"]["data"] = verify::pack_bytes(bytes);
    c["tree"]["witnesses"] = Json::array();
    c["claim"]["status"] = "proved";
    CHECK(rejected_with(c, "leaf 0 (proved): not confirmed"));
  }
  SECTION("a witness moved") {
    Json c = verify_certificate(app::load_spec("builtin:ito-scalar-wide"), verify::CertificateStatus::refuted);
    // F = x^2 (p^2/2 - 1) is negative for p < sqrt(2): the moved witness no longer violates anything.
    c["tree"]["witnesses"][0]["point"][1] = hex(1.401);
    CHECK(rejected_with(c, "leaf 0: F >= 0 is not confirmed"));
  }
  SECTION("a paving's parameter range widened") {
    Json c = pave_certificate(app::load_spec("builtin:ito-scalar-pave"), "p");
    Json& p = c["problem"]["params"][0];
    p["range"][1] = "3";
    p["enclosure"][1] = hex(3.0);
    CHECK(rejected_with(c, "tree root"));
  }
}

TEST_CASE("a decimal literal replays only with the enclosure that the proof used") {
  const Json spec = parse_json_keeping_decimals(kDecimalSpec);
  const Json cert = verify_certificate(spec, verify::CertificateStatus::proved);
  const Json& a = cert["problem"]["constants"]["a"];
  REQUIRE(a["value"] == "0.1");
  // The proof used [prev(0.1), next(0.1)], not the double nearest 0.1.
  CHECK(a["enclosure"][0] != a["enclosure"][1]);
  REQUIRE(check::replay_certificate(cert).confirmed);

  SECTION("the enclosure replaced by the double") {
    Json c = cert;
    c["problem"]["constants"]["a"]["enclosure"] = Json::array({hex(0.1), hex(0.1)});
    CHECK(rejected_with(c, "constants.a: the recorded enclosure does not contain 0.1"));
  }
  SECTION("the literal replaced by the double's decimal digits and the enclosure by that double") {
    Json c = cert;
    c["problem"]["constants"]["a"] = Json{{"value", "0.1000000000000000055511151231257827"},
                                          {"enclosure", Json::array({hex(0.1), hex(0.1)})}};
    CHECK(rejected_with(c, "does not contain 0.1000000000000000055511151231257827"));
  }
  SECTION("the literal changed within the kept enclosure: checked as written") {
    Json c = cert;
    c["problem"]["constants"]["a"]["value"] = "0.1000000000000000055511151231257827";
    const check::ReplayReport r = check::replay_certificate(c);
    CHECK(r.confirmed);  // its value lies in the enclosure the proof covered, and the checker re-proves it
  }
}

TEST_CASE("sliver check exit codes: 0 confirmed, 1 rejected, 2 not a certificate") {
  const auto spec = sliver_test::write_scratch_file(kDecimalSpec);
  const auto cert = sliver_test::cli_scratch_dir() / "decimal.cert";
  const auto v = sliver_test::run_sliver("verify '" + spec + "' --quiet --certificate '" + cert.string() + "'");
  REQUIRE(v.code == 0);
  const auto ok = sliver_test::run_sliver("check '" + cert.string() + "'");
  CHECK(ok.code == 0);
  CHECK(ok.out.find("certificate: confirmed (verify: proved)") != std::string::npos);

  Json c = Json::parse(sliver_test::read_text(cert));
  c["claim"]["status"] = "vacuous";
  const auto bad = sliver_test::write_scratch_file(c.dump());
  const auto rejected = sliver_test::run_sliver("check '" + bad + "'");
  CHECK(rejected.code == 1);
  CHECK(sliver_test::is_one_line(rejected.err));
  CHECK(rejected.err.find("claim: status vacuous") != std::string::npos);

  const auto junk = sliver_test::write_scratch_file("{\"format\": \"sliver-certificate\", \"version\": 7}");
  const auto malformed = sliver_test::run_sliver("check '" + junk + "'");
  CHECK(malformed.code == 2);
  CHECK(sliver_test::is_one_line(malformed.err));

  const auto pave_cert = sliver_test::cli_scratch_dir() / "pave.cert";
  const auto p = sliver_test::run_sliver("pave builtin:ito-scalar-pave --over p --quiet --certificate '" + pave_cert.string() + "'");
  REQUIRE(p.code == 0);
  CHECK(sliver_test::run_sliver("check '" + pave_cert.string() + "'").code == 0);
}

TEST_CASE("the checker's polynomial form regroups like terms and keeps a jump to its own variable") {
  const std::vector<std::string> names = {"x", "y"};
  auto box = [](double xl, double xh, double yl, double yh) {
    std::vector<check::Mpfi> in(2, check::Mpfi(64));
    mpfi_interv_d(in[0].get(), xl, xh);
    mpfi_interv_d(in[1].get(), yl, yh);
    return in;
  };
  // (x + 1)^2 - x^2 - 2x is 1: the tree over x in [-1, 1] gives [-3, 6], the regrouped form [1, 1].
  const expr::Expr e = expr::parse_expression("(x + 1)*(x + 1) - x*x - 2*x", names, {});
  check::PolynomialForm form(e, 2, 64);
  REQUIRE(form.ok());
  check::Mpfi out(64);
  REQUIRE(form.evaluate(box(-1, 1, 0, 0), out));
  CHECK(mpfr_cmp_d(&out.get()->left, 1.0) == 0);
  CHECK(mpfr_cmp_d(&out.get()->right, 1.0) == 0);
  // x^2 sign(y) + 0.1 y: sign(y) is an atom; across y = 0 its derivative in y is not enclosed, the one
  // in x is (2x sign(y), inside [-4, 4] for x in [1, 2]).
  const expr::Expr s = expr::parse_expression("x*x*sign(y) + 0.1*y", names, {});
  check::PolynomialForm sf(s, 2, 64);
  REQUIRE(sf.ok());
  CHECK(sf.atoms() == 1);
  std::vector<check::Mpfi> g;
  std::vector<char> valid;
  REQUIRE(sf.evaluate_gradient(box(1, 2, -1, 1), g, valid));
  CHECK(valid[0]);
  CHECK_FALSE(valid[1]);
  CHECK(mpfr_cmp_d(&g[0].get()->left, -4.0) >= 0);
  CHECK(mpfr_cmp_d(&g[0].get()->right, 4.0) <= 0);
  // With y > 0 both are enclosed, and the value holds x^2 + 0.1 y over the box: [1.05, 4.2] rounded
  // out (compared with the enclosures of the decimals, since the doubles 1.05 and 4.2 are not them).
  REQUIRE(sf.evaluate_gradient(box(1, 2, 0.5, 2), g, valid));
  CHECK(valid[1]);
  REQUIRE(sf.evaluate(box(1, 2, 0.5, 2), out));
  check::Mpfi lo(64), hi(64);
  check::enclose_text(lo.get(), "1.05");
  check::enclose_text(hi.get(), "4.2");
  CHECK(mpfr_cmp(&out.get()->left, &lo.get()->left) <= 0);
  CHECK(mpfr_cmp_d(&out.get()->left, 1.04) > 0);
  CHECK(mpfr_cmp(&out.get()->right, &hi.get()->right) >= 0);
  CHECK(mpfr_cmp_d(&out.get()->right, 4.21) < 0);
}

TEST_CASE("the checker's affine form encloses point values at random points of random boxes") {
  const std::vector<std::string> names = {"x", "y"};
  // Every supported operation, in expressions where the same subexpression occurs more than once.
  const std::vector<std::string> texts = {
      "sqr(x - y) - x*y + 0.3*x",
      "sqrt(sqr(x) + sqr(y)) - 0.7*sqrt(abs(x*y) + 0.1)",
      "x/(1.5 + sin(y)) - y/(x*x + 0.25) + 1/(y - 4)",
      "abs(x - 0.2)*cos(x*y) - sin(x)*sin(x) - x^2",
      "-(cos(x) - sin(y))*sqrt(4.5 - x*x*0.5)/(2 + cos(x + y))",
  };
  std::mt19937_64 rng(20261217);
  std::uniform_real_distribution<double> centre(-2.5, 2.5), frac(0.0, 1.0);
  std::uniform_int_distribution<int> scale(-12, 0);
  std::size_t enclosed = 0;
  for (const std::string& text : texts) {
    const expr::Expr e = expr::parse_expression(text, names, {});
    check::AffineEvaluator affine(e, 64);
    check::MpfiEvaluator point_value({e}, 256);
    for (int b = 0; b < 200; ++b) {
      std::vector<check::Mpfi> box(2, check::Mpfi(64));
      double lo[2], hi[2];
      for (int i = 0; i < 2; ++i) {
        const double c = centre(rng), w = std::ldexp(frac(rng) + 0.01, scale(rng));
        lo[i] = c - w;
        hi[i] = c + w;
        // Some boxes have a side of width zero, some touch 0 (the kinks of abs and sqrt).
        if (b % 17 == 0) hi[i] = lo[i];
        if (b % 13 == 0) lo[i] = i == 0 ? 0.0 : lo[i];
        mpfi_interv_d(box[i].get(), std::min(lo[i], hi[i]), std::max(lo[i], hi[i]));
      }
      check::Mpfi out(64);
      if (!affine.evaluate(box, out)) continue;
      for (int k = 0; k < 20; ++k) {
        std::vector<check::Mpfi> at(2, check::Mpfi(256));
        for (int i = 0; i < 2; ++i) {
          double t = lo[i] + frac(rng) * (hi[i] - lo[i]);
          if (k == 0) t = lo[i];
          if (k == 1) t = hi[i];
          t = std::clamp(t, mpfr_get_d(&box[i].get()->left, MPFR_RNDU), mpfr_get_d(&box[i].get()->right, MPFR_RNDD));
          mpfi_set_d(at[i].get(), t);
        }
        point_value.evaluate(at);
        if (!point_value.valid(0)) continue;
        const check::Mpfi& v = point_value.output(0);
        INFO(text << " box " << b);
        CHECK(mpfr_cmp(&out.get()->left, &v.get()->left) <= 0);
        CHECK(mpfr_cmp(&v.get()->right, &out.get()->right) <= 0);
        ++enclosed;
      }
    }
  }
  CHECK(enclosed > 10000);
  // Where the same terms cancel, the affine form is much tighter than the interval image:
  // (x + y)(x - y) - x^2 + y^2 is 0; over [1, 1.01]^2 the interval image is about 0.08 wide.
  const expr::Expr zero = expr::parse_expression("(x + y)*(x - y) - x*x + y*y", names, {});
  check::AffineEvaluator affine(zero, 64);
  std::vector<check::Mpfi> box(2, check::Mpfi(64));
  mpfi_interv_d(box[0].get(), 1.0, 1.01);
  mpfi_interv_d(box[1].get(), 1.0, 1.01);
  check::Mpfi out(64);
  REQUIRE(affine.evaluate(box, out));
  CHECK(mpfr_cmp_d(&out.get()->left, 0.0) <= 0);
  CHECK(mpfr_cmp_d(&out.get()->right, 0.0) >= 0);
  CHECK(mpfr_cmp_d(&out.get()->left, -1e-3) > 0);
  CHECK(mpfr_cmp_d(&out.get()->right, 1e-3) < 0);
  // An unsupported function leaves the form undecided rather than guessing.
  check::AffineEvaluator unsupported(expr::parse_expression("exp(x) - y", names, {}), 64);
  CHECK_FALSE(unsupported.evaluate(box, out));
}
