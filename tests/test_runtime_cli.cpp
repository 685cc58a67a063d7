// `sliver simulate` and `sliver reproduce` from the command line: outputs, exit codes for bad input
// (2) and divergence (3), reproducibility of the written trajectory, reproduce's summary format.
#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include "cli_run.hpp"

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

fs::path scratch(const std::string& name) {
  const fs::path p = sliver_test::cli_scratch_dir() / ("runtime_cli_" + name);
  fs::remove_all(p);
  fs::create_directories(p);
  return p;
}

int run(const std::string& args) {
  const std::string cmd = std::string(SLIVER_BINARY) + " " + args + " >/dev/null 2>&1";
  const int status = std::system(cmd.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

std::string run_stdout(const std::string& args, int& code) {
  const fs::path out = sliver_test::cli_scratch_dir() / "stdout";
  const std::string cmd = std::string(SLIVER_BINARY) + " " + args + " >" + out.string() + " 2>/dev/null";
  const int status = std::system(cmd.c_str());
  code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  std::ifstream in(out);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string read(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

fs::path write_scenario(const fs::path& dir, const std::string& name, const std::string& text) {
  const fs::path p = dir / name;
  std::ofstream(p) << text;
  return p;
}

const char* kIsmc = R"({"plant": {"name": "motor-rig"},
  "law": {"name": "ismc", "k": [4.09, 0.531], "q": [0.1, 0.1], "Q": [[100, 0], [0, 1]]},
  "Ts": 0.001, "horizon": 2, "seed": 5})";

}  // namespace

TEST_CASE("simulate writes trajectory, summary with metrics, and the verify spec", "[cli]") {
  const fs::path dir = scratch("ismc");
  const fs::path sc = write_scenario(dir, "scenario.json", kIsmc);
  REQUIRE(run("simulate " + sc.string() + " --out " + (dir / "out").string() + " --quiet --certify-boxes 2000") == 0);
  for (const char* f : {"trajectory.csv", "summary.json", "certify_spec.json", "scenario.json"})
    CHECK(fs::exists(dir / "out" / f));
  const json summary = json::parse(read(dir / "out" / "summary.json"));
  CHECK(summary["law"] == "ismc");
  CHECK(summary["diverged"] == false);
  CHECK(summary["metrics"]["rms_tracking_error"].is_number());
  CHECK(summary["metrics"]["chattering_index"].is_number());
  // The verifier ran on the spec: "certified" is true only for a proof.
  REQUIRE(summary.contains("certification"));
  REQUIRE(summary["certification"].contains("status"));
  CHECK(summary["certified"] == (summary["certification"]["status"] == "proved"));
  const json spec = json::parse(read(dir / "out" / "certify_spec.json"));
  CHECK(spec.contains("drift"));
  // No temporary files are left behind by the atomic writes.
  for (const auto& e : fs::directory_iterator(dir / "out")) CHECK(e.path().filename().string().find(".tmp") == std::string::npos);
}

TEST_CASE("simulate: same seed, same trajectory file", "[cli]") {
  const fs::path dir = scratch("seed");
  const fs::path sc = write_scenario(dir, "s.json", kIsmc);
  REQUIRE(run("simulate " + sc.string() + " --out " + (dir / "a").string() + " --quiet --certify-boxes 0") == 0);
  REQUIRE(run("simulate " + sc.string() + " --out " + (dir / "b").string() + " --quiet --certify-boxes 0") == 0);
  CHECK(!json::parse(read(dir / "a" / "summary.json")).contains("certified"));  // verifier skipped
  CHECK(read(dir / "a" / "trajectory.csv") == read(dir / "b" / "trajectory.csv"));
}

TEST_CASE("simulate: bad scenarios exit 2", "[cli]") {
  const fs::path dir = scratch("bad");
  const std::vector<std::string> bad = {
      R"({"plant": "motor-rig", "law": "warp", "Ts": 0.001, "horizon": 1})",
      R"({"plant": "teapot", "law": "none", "Ts": 0.001, "horizon": 1})",
      R"({"plant": "motor-rig", "law": {"name": "ismc", "q": [0.1, 0.1]}, "Ts": 0.001, "horizon": 1})",
      R"({"plant": "motor-rig", "law": {"name": "state-feedback", "k": [1, 1]}, "Ts": 0, "horizon": 1})",
      R"({"plant": "motor-rig", "law": {"name": "state-feedback", "k": [1, 1]}, "Ts": -0.1, "horizon": 1})",
      R"({"plant": "motor-rig", "law": {"name": "state-feedback", "k": [1e999, 1]}, "Ts": 0.001, "horizon": 1})",
      R"({"plant": "motor-rig", "law": {"name": "state-feedback", "k": [1, 1]}, "Ts": 0.001})",
      R"({"plant": "motor-rig", "law": )"};
  for (std::size_t i = 0; i < bad.size(); ++i) {
    const fs::path sc = write_scenario(dir, "bad" + std::to_string(i) + ".json", bad[i]);
    INFO(bad[i]);
    CHECK(run("simulate " + sc.string() + " --out " + (dir / "out").string()) == 2);
  }
  CHECK(run("simulate " + (dir / "missing.json").string() + " --out " + (dir / "out").string()) == 2);
  CHECK(run("simulate") == 2);
}

TEST_CASE("simulate: a diverging run exits 3 and keeps what it wrote", "[cli]") {
  const fs::path dir = scratch("diverge");
  const fs::path sc = write_scenario(dir, "d.json", R"({"plant": {"name": "motor-rig"},
    "law": {"name": "state-feedback", "k": [-5, -1]}, "saturation": [-1e9, 1e9],
    "divergence_bound": 1e4, "Ts": 0.001, "horizon": 100})");
  CHECK(run("simulate " + sc.string() + " --out " + (dir / "out").string() + " --quiet") == 3);
  const json summary = json::parse(read(dir / "out" / "summary.json"));
  CHECK(summary["diverged"] == true);
  CHECK(summary["final_time"].get<double>() < 100.0);
  CHECK(fs::file_size(dir / "out" / "trajectory.csv") > 100);
}

TEST_CASE("reproduce: unknown name exits 2 and an experiment prints its rows as JSON", "[cli]") {
  const fs::path dir = scratch("reproduce");
  CHECK(run("reproduce nonsense --out " + dir.string()) == 2);
  int code = -1;
  const std::string out = run_stdout("reproduce adaptive-pneumatic --json --quiet --out " + dir.string(), code);
  REQUIRE(code == 0);
  const json j = json::parse(out);
  CHECK(j["experiment"] == "adaptive-pneumatic");
  REQUIRE(j["rows"].is_array());
  REQUIRE(!j["rows"].empty());
  for (const auto& row : j["rows"])
    for (const char* key : {"quantity", "paper", "sliver", "note"}) CHECK(row.contains(key));
  const json summary = json::parse(read(dir / "summary.json"));
  CHECK(summary["experiment"] == "adaptive-pneumatic");
  CHECK(fs::exists(dir / "algorithm2.csv"));
}
