// Certificate bundles (verify/certificate_bundle.hpp, check/bundle_replay.hpp): a small quartic
// super-twisting gain paving is recorded, bundled and replayed; tampered bundles are rejected with a
// message naming the first failing member.
#include <catch2/catch.hpp>

#include <functional>
#include <string>

#include "check/bundle_replay.hpp"
#include "runtime/super_twisting_paving.hpp"
#include "verify/certificate_bundle.hpp"
#include "verify/certificate_json.hpp"

namespace {

using sliver::Json;
using namespace sliver::runtime;

// A 2 x 2 grid of gain boxes of side 0.1171875 right of the stability boundary (each certified
// in the hosm-controllers paving), not split further.
const Json& small_bundle() {
  static const Json bundle = [] {
    QuarticPavingOptions o;
    o.k1_lo = 0.953125, o.k1_hi = 1.1875, o.k2_lo = 2.0078125, o.k2_hi = 2.2421875;
    o.initial = 2;
    o.min_side = 0.1;
    o.record_certificates = true;
    const QuarticPaving p = super_twisting_quartic_paving(o);
    return sliver::verify::certificate_bundle_json(quartic_paving_bundle(p, o, "test paving"));
  }();
  return bundle;
}

Json members_of(const Json& bundle) {
  const auto bytes = sliver::verify::unpack_bytes(bundle.at("members").at("data").get<std::string>());
  return Json::parse(bytes.begin(), bytes.end());
}

// The bundle with its members edited by `edit` and packed again.
Json tampered(const std::function<void(Json&)>& edit) {
  Json bundle = small_bundle();
  Json members = members_of(bundle);
  edit(members);
  const std::string text = members.dump();
  bundle["members"]["bytes"] = text.size();
  bundle["members"]["data"] = sliver::verify::pack_bytes(std::vector<std::uint8_t>(text.begin(), text.end()));
  return bundle;
}

std::string rejection(const Json& bundle) {
  const sliver::check::BundleReport r = sliver::check::replay_bundle(bundle);
  CHECK_FALSE(r.confirmed);
  return r.failure;
}

}  // namespace

TEST_CASE("a recorded quartic gain paving bundle replays") {
  const Json& bundle = small_bundle();
  REQUIRE(bundle.at("claim").at("members").get<std::size_t>() >= 2);
  const sliver::check::BundleReport r = sliver::check::replay_bundle(bundle);
  INFO(r.failure);
  REQUIRE(r.confirmed);
  CHECK(r.members == bundle.at("claim").at("members").get<std::size_t>());
  CHECK(r.certificates == 2 * r.members);
  CHECK(r.leaves > 0);
  CHECK(r.covered_fraction > 0);
  CHECK(r.covered_fraction <= 1);
  // Member certificates carry no timing, so the packed members are the same on every run.
  CHECK_FALSE(members_of(bundle).at(0).at("decrease").contains("proof_seconds"));
}

TEST_CASE("tampered certificate bundles are rejected naming the member") {
  SECTION("a member removed") {
    const std::string why = rejection(tampered([](Json& m) { m.erase(m.size() - 1); }));
    CHECK(why.find("claim:") != std::string::npos);
  }
  SECTION("a member's box widened") {
    const std::string why = rejection(tampered([](Json& m) { m[0]["box"][0][0] = "0.9"; }));
    CHECK(why.find("member 0") != std::string::npos);
    CHECK((why.find("not inside the paved box") != std::string::npos || why.find("not the member's box") != std::string::npos));
  }
  SECTION("a member's box changed inside the paved box") {
    const std::string why = rejection(tampered([](Json& m) { m[0]["box"][1][1] = "2.1"; }));
    CHECK(why.find("member 0") != std::string::npos);
    CHECK(why.find("not the member's box") != std::string::npos);
  }
  SECTION("a member repeated") {
    Json bundle = tampered([](Json& m) { m.push_back(m[0]); });
    bundle["claim"]["members"] = bundle["claim"]["members"].get<std::size_t>() + 1;
    const std::string why = rejection(bundle);
    CHECK(why.find("overlaps member 0") != std::string::npos);
  }
  SECTION("the positivity certificate about another W") {
    const std::string why = rejection(tampered([](Json& m) {
      Json& c = m[1]["positivity"]["problem"]["constants"]["c0"];
      c["value"] = "0x1p+0";
      c["enclosure"] = Json::array({"0x1p+0", "0x1p+0"});
    }));
    CHECK(why.find("member 1") != std::string::npos);
    CHECK(why.find("constant 'c0' differs") != std::string::npos);
  }
  SECTION("a positivity drift that is not -x/d") {
    const std::string why = rejection(tampered([](Json& m) { m[0]["positivity"]["problem"]["drift"][1] = "-0x1p-1*z2"; }));
    CHECK(why.find("drift[1] is not -z2/4") != std::string::npos);
  }
  SECTION("a W that is not homogeneous") {
    const std::string why = rejection(tampered([](Json& m) {
      for (const char* role : {"positivity", "decrease"}) {
        Json& v = m[0][role]["problem"]["V"];
        v = v.get<std::string>() + " + z1^2";
      }
    }));
    CHECK(why.find("not a homogeneous polynomial") != std::string::npos);
  }
  SECTION("a decrease proved on part of the region only") {
    const std::string why = rejection(tampered([](Json& m) {
      m[1]["decrease"]["problem"]["constraints"] = Json::array({"z1 - 0.9"});
    }));
    CHECK(why.find("member 1") != std::string::npos);
    CHECK(why.find("decrease: the problem has constraints") != std::string::npos);
  }
  SECTION("a decrease certificate whose claim the leaves do not carry") {
    const std::string why = rejection(tampered([](Json& m) {
      Json& rho = m[0]["decrease"]["problem"]["params"][2];
      REQUIRE(rho.at("name") == "rho");
      rho["range"] = Json::array({"-2", "2"});
      rho["enclosure"] = Json::array({"-0x1p+1", "0x1p+1"});
    }));
    CHECK(why.find("member 0") != std::string::npos);
    CHECK(why.find("decrease:") != std::string::npos);
  }
}

TEST_CASE("a malformed certificate bundle is refused") {
  Json bundle = small_bundle();
  bundle["version"] = 2;
  CHECK_THROWS_AS(sliver::check::replay_bundle(bundle), sliver::check::MalformedCertificate);
  bundle = small_bundle();
  bundle["members"]["data"] = "!!";
  CHECK_THROWS_AS(sliver::check::replay_bundle(bundle), sliver::check::MalformedCertificate);
  CHECK_FALSE(sliver::check::is_certificate_bundle(Json{{"format", "sliver-certificate"}}));
}
