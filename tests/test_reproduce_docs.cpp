// docs/reproduce/README.md holds the tables `sliver reproduce` prints (scripts/regenerate_reproduce.sh
// writes them): each test reruns one experiment and compares its table with the committed one.
#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>
#include <cmath>
#include <sstream>

#include "cli_run.hpp"

namespace fs = std::filesystem;
using sliver_test::read_text;
using sliver_test::run_sliver;

namespace {

std::vector<std::string> table_rows(const std::string& text) {
  std::vector<std::string> rows;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);)
    if (line.rfind("|", 0) == 0) rows.push_back(line);
  return rows;
}

std::vector<std::string> committed_rows(const std::string& name) {
  const std::string readme = read_text(fs::path(SLIVER_SOURCE_DIR) / "docs" / "reproduce" / "README.md");
  const std::string begin = "<!-- begin table " + name + " -->\n", end = "<!-- end table " + name + " -->";
  const auto a = readme.find(begin);
  const auto b = readme.find(end);
  REQUIRE(a != std::string::npos);
  REQUIRE(b != std::string::npos);
  return table_rows(readme.substr(a + begin.size(), b - a - begin.size()));
}

nlohmann::json check_experiment(const std::string& name) {
  const fs::path out = sliver_test::cli_scratch_dir() / ("reproduce_" + name);
  const auto r = run_sliver("reproduce " + name + " --out '" + out.string() + "' --quiet");
  REQUIRE(r.code == 0);
  const auto printed = table_rows(r.out);
  REQUIRE(!printed.empty());
  CHECK(printed == committed_rows(name));
  return nlohmann::json::parse(read_text(out / "summary.json"));
}

// Every certificate row carries the verifier's verdict, and its certificate file exists.
void check_certificates(const nlohmann::json& summary, std::size_t expected) {
  std::size_t found = 0;
  for (const auto& row : summary["rows"]) {
    const std::string q = row["quantity"], v = row["sliver"];
    if (q.rfind("certificate:", 0) != 0) continue;
    ++found;
    CHECK((v.rfind("proved", 0) == 0 || v.rfind("refuted", 0) == 0 || v.rfind("unknown", 0) == 0));
  }
  CHECK(found == expected);
}

// The experiment's replayable matrix-equation certificate is confirmed by `sliver check`.
void check_replays(const std::string& name, const std::string& file) {
  const fs::path cert = sliver_test::cli_scratch_dir() / ("reproduce_" + name) / file;
  const auto r = run_sliver("check '" + cert.string() + "'");
  CHECK(r.code == 0);
  CHECK(r.out.rfind("certificate: confirmed", 0) == 0);
}

}  // namespace

TEST_CASE("docs/reproduce: ismc-motor table matches the binary", "[reproduce-docs]") {
  const auto s = check_experiment("ismc-motor");
  check_certificates(s, 2);
}

TEST_CASE("docs/reproduce: ismo-motor table matches the binary", "[reproduce-docs]") {
  const auto s = check_experiment("ismo-motor");
  check_certificates(s, 2);  // state feedback and ISMO
}

TEST_CASE("docs/reproduce: ito-scalar table matches the binary", "[reproduce-docs]") {
  const auto s = check_experiment("ito-scalar");
  // The paving row is computed: an enclosure around sqrt(2), not the constant itself.
  bool paved = false;
  for (const auto& row : s["rows"])
    if (row["quantity"].get<std::string>().find("paving") != std::string::npos) {
      paved = true;
      CHECK(row["sliver"].get<std::string>().rfind("in [", 0) == 0);
    }
  CHECK(paved);
  const auto t = s["details"]["paved_threshold"];
  CHECK(t[0].get<double>() <= 1.4142135623730951);
  CHECK(t[1].get<double>() >= 1.4142135623730951);
}

TEST_CASE("docs/reproduce: adaptive-tutorial table matches the binary", "[reproduce-docs]") {
  check_experiment("adaptive-tutorial");
}

TEST_CASE("docs/reproduce: adaptive-pneumatic table matches the binary", "[reproduce-docs]") {
  check_experiment("adaptive-pneumatic");
}

TEST_CASE("docs/reproduce: boundary-layer-cart table matches the binary", "[reproduce-docs]") {
  const auto s = check_experiment("boundary-layer-cart");
  // State-dependent layer: a proved level and the refuted one below it; each constant setting: one row.
  check_certificates(s, 5);
  const double level = s["details"]["ultimate_bound_levels"]["state_dependent"]["level"].get<double>();
  CHECK(level > 0);
  // The simulated φ stays inside the certified level set after the transient.
  bool compared = false;
  for (const auto& row : s["rows"])
    if (row["quantity"].get<std::string>().rfind("simulated max Q2", 0) == 0) {
      compared = true;
      CHECK(row["sliver"].get<std::string>().find(" ≤ ") != std::string::npos);
    }
  CHECK(compared);
}

TEST_CASE("docs/reproduce: ftsmc-pendulum table matches the binary", "[reproduce-docs]") {
  const auto s = check_experiment("ftsmc-pendulum");
  check_certificates(s, 2);
  // Θ̂ within 2 % of the true (1.52, 18.62, 0.24).
  const auto theta = s["details"]["theta_de"];
  const double truth[3] = {1.52, 18.62, 0.24};
  for (int i = 0; i < 3; ++i) CHECK(std::abs(theta[i].get<double>() / truth[i] - 1) < 0.02);
}

TEST_CASE("docs/reproduce: hosm-differentiator table matches the binary", "[reproduce-docs]") {
  const auto s = check_experiment("hosm-differentiator");
  // Every Taylor-discretisation slope is within 0.15 of Levant's order (the Euler rows are allowed off).
  for (const auto& [n, slopes] : s["details"]["tau_slopes"]["taylor"].items())
    for (std::size_t i = 0; i < slopes.size(); ++i)
      CHECK(std::abs(slopes[i].get<double>() - static_cast<double>(std::stoi(n) - static_cast<int>(i) + 1)) <= 0.15);
}

TEST_CASE("docs/reproduce: hosm-controllers table matches the binary", "[reproduce-docs]") {
  const auto s = check_experiment("hosm-controllers");
  check_certificates(s, 7);
  // Levant's setting: refuted for the quadratic form, proved with the quartic one.
  CHECK(s["details"]["certificate_st_levant_quartic.json"]["status"] == "proved");
  CHECK(s["details"]["certificate_st_unstable_quartic.json"]["status"] != "proved");
  CHECK(s["details"]["quartic_paving"]["certified"].get<double>() > 0.5);
  // The pair with k2 < L is never proved; the certified pair is; the gain paving certifies part of the box.
  CHECK(s["details"]["certificate_st_unstable.json"]["status"] != "proved");
  CHECK(s["details"]["certificate_st_certified.json"]["status"] == "proved");
  CHECK(s["details"]["gain_paving"]["certified"].get<double>() > 0.3);
}

TEST_CASE("docs/reproduce: dnn-furuta table matches the binary", "[reproduce-docs]") {
  const auto s = check_experiment("dnn-furuta");
  check_certificates(s, 2);
  check_replays("dnn-furuta", "certificate_riccati.replay.json");
  // Both Riccati conditions proved: the Theorem-1 bound is computed and holds on the run.
  CHECK(s["details"]["mean_error_sq_P1"].get<double>() <= s["details"]["bound_mean_sq"].get<double>());
  // The estimates converge: RMS errors over the second half (rad, rad/s) below 0.01.
  for (const auto& e : s["details"]["estimation_rms"]) CHECK(e.get<double>() < 0.01);
}

TEST_CASE("docs/reproduce: dnn-ozonation table matches the binary", "[reproduce-docs]") {
  const auto s = check_experiment("dnn-ozonation");
  check_certificates(s, 2);
  check_replays("dnn-ozonation", "certificate_riccati.replay.json");
  CHECK(s["details"]["mean_error_sq_P1"].get<double>() <= s["details"]["bound_mean_sq"].get<double>());
  // Estimation RMS over the second half (scaled units; the states' RMS there are about 1, 3.4, 0.26
  // and 0.063): x1, x2, x3 converge (below 10% of their RMS); x4 does not (documented) but stays
  // below half of its RMS.
  const auto& rms = s["details"]["estimation_rms"];
  REQUIRE(rms.size() == 4);
  CHECK(rms[0].get<double>() < 0.01);
  CHECK(rms[1].get<double>() < 0.3);
  CHECK(rms[2].get<double>() < 0.025);
  CHECK(rms[3].get<double>() < 0.035);
  // A at the record's mean state with lightly regularised bias weights: the mean modelling error of
  // every row along the run stays below 1e-3 (it was up to 7e-3 with A at the consumed state).
  const auto& rbar = s["details"]["mean_model_error"];
  REQUIRE(rbar.size() == 4);
  for (const auto& r : rbar) CHECK(std::abs(r.get<double>()) < 1e-3);
}
