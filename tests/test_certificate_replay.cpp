// The replayable certificates that `sliver reproduce` commits beside its problem files
// (docs/reproduce/NAME/certificate_*.cert.json): the independent checker confirms each one, with the
// verdict the experiment's summary reports for the matching problem file.
#include <catch2/catch.hpp>

#include <algorithm>
#include <filesystem>
#include <set>
#include <string>
#include <vector>

#include "cli_run.hpp"
#include "numerics/json_input.hpp"

namespace fs = std::filesystem;

namespace {

const std::string kSuffix = ".cert.json";

#if defined(__SANITIZE_ADDRESS__)
constexpr bool kSanitized = true;
#else
constexpr bool kSanitized = false;
#endif
// Certificates named by experiment folder and file. Left out under the sanitizers (several times
// slower): the replays that take more than a second in Release. The Release run replays them.
const std::set<std::string> kSlowUnderSanitizer = {"boundary-layer-cart/certificate_state_dependent.cert.json",
                                                   "boundary-layer-cart/certificate_state_dependent_too_small.cert.json",
                                                   "ismc-motor/certificate_ismc.cert.json",
                                                   "ftsmc-pendulum/certificate_ftsm_reaching_positive.cert.json",
                                                   "ftsmc-pendulum/certificate_ftsm_reaching_negative.cert.json",
                                                   "hosm-controllers/certificate_st_gain_paving.cert.json"};

bool is_bundle(const sliver::Json& cert) { return cert.at("format") == "sliver-certificate-bundle"; }

std::string key_of(const fs::path& f) {
  return f.parent_path().filename().string() + "/" + f.filename().string();
}

std::vector<fs::path> replay_files() {
  std::vector<fs::path> out;
  for (const auto& dir : fs::directory_iterator(fs::path(SLIVER_SOURCE_DIR) / "docs" / "reproduce")) {
    if (!dir.is_directory()) continue;
    for (const auto& f : fs::directory_iterator(dir.path())) {
      const std::string name = f.path().filename().string();
      if (name.size() > kSuffix.size() && name.compare(name.size() - kSuffix.size(), kSuffix.size(), kSuffix) == 0)
        out.push_back(f.path());
    }
  }
  std::sort(out.begin(), out.end());
  return out;
}

}  // namespace

TEST_CASE("every committed reproduce certificate names its problem file and the summary's verdict") {
  const auto files = replay_files();
  // ismc-motor, ismo-motor: two each; hosm-controllers: eight; ftsmc-pendulum: four; boundary-layer-cart: five
  REQUIRE(files.size() >= 21);
  for (const auto& f : files) {
    INFO(f.string());
    const std::string name = f.filename().string();
    const std::string problem = name.substr(0, name.size() - kSuffix.size()) + ".json";
    REQUIRE(fs::exists(f.parent_path() / problem));
    const sliver::Json summary = sliver::read_json_file((f.parent_path() / "summary.json").string());
    const sliver::Json cert = sliver::read_json_file(f.string());
    // A row's note tells the reader how to replay it.
    bool noted = false;
    for (const auto& row : summary.at("rows")) {
      const std::string note = row.at("note").get<std::string>();
      const auto at = note.find("replay: sliver check ");
      noted = noted || (at != std::string::npos && note.find(name, at) != std::string::npos);
    }
    CHECK(noted);
    // The verifier's verdict on that problem, where the summary keeps it alone (a quartic row's details
    // combine its positivity and decrease files).
    const auto& details = summary.at("details");
    if (is_bundle(cert)) continue;
    if (cert.at("command") == "verify" && details.contains(problem) && !details.at(problem).contains("positivity"))
      CHECK(cert.at("claim").at("status") == details.at(problem).at("status"));
  }
}

TEST_CASE("sliver check confirms the committed reproduce certificates") {
  std::size_t replayed = 0;
  for (const auto& f : replay_files()) {
    if (kSanitized && kSlowUnderSanitizer.count(key_of(f))) continue;
    INFO(f.string());
    const sliver::Json cert = sliver::read_json_file(f.string());
    if (is_bundle(cert)) continue;  // the next test case
    const std::string expected =
        cert.at("command") == "pave"
            ? "certificate: confirmed (pave: " + std::to_string(cert.at("claim").at("certified").get<std::size_t>()) +
                  " certified, " + std::to_string(cert.at("claim").at("refuted").get<std::size_t>()) + " refuted"
            : "certificate: confirmed (verify: " + cert.at("claim").at("status").get<std::string>() + ")";
    const auto r = sliver_test::run_sliver("check '" + f.string() + "'");
    CHECK(r.code == 0);
    CHECK(r.out.find(expected) != std::string::npos);
    ++replayed;
  }
  CHECK(replayed >= (kSanitized ? 15u : 21u));
}

// A bundle replays hundreds of certificates (about 30 s of Release CPU for the quartic gain paving):
// its own test case, so that CTest runs it beside the others; left out under the sanitizers.
TEST_CASE("sliver check confirms the committed reproduce certificate bundles") {
  std::size_t replayed = 0;
  for (const auto& f : replay_files()) {
    const sliver::Json cert = sliver::read_json_file(f.string());
    if (!is_bundle(cert) || kSanitized) continue;
    INFO(f.string());
    const std::string expected = "certificate: confirmed (bundle " + cert.at("kind").get<std::string>() + ": " +
                                 std::to_string(cert.at("claim").at("members").get<std::size_t>()) + " members";
    const auto r = sliver_test::run_sliver("check '" + f.string() + "'");
    CHECK(r.code == 0);
    CHECK(r.out.find(expected) != std::string::npos);
    ++replayed;
  }
  CHECK(replayed == (kSanitized ? 0u : 1u));
}
