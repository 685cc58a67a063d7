// `sliver tune SPEC.json [--json] [--quiet] [--seed N] [--out FILE]`: exit codes (0 certified,
// 20 none certified, 2 bad input, 1 output not written), JSON fields, determinism, one-line errors.
#include <catch2/catch.hpp>

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "cli_run.hpp"

namespace fs = std::filesystem;

namespace {

using sliver_test::CliRun;
using sliver_test::read_text;

CliRun sliver(const std::string& args) { return sliver_test::run_sliver(args); }
std::string write_spec(const std::string& text) { return sliver_test::write_scratch_file(text); }
bool one_line(const std::string& s) { return sliver_test::is_one_line(s); }
fs::path scratch_dir() { return sliver_test::cli_scratch_dir(); }

const char* kItoProblem = R"({"states": {"x": [-10, 10]}, "exclude": {"x": [-0.01, 0.01]},
  "params": {"p": [-1.2, 1.2]}, "constants": {"a": 1}, "drift": ["-a*x"], "diffusion": [["p*x"]], "V": "0.5*x^2"})";

std::string ito_spec(const std::string& extra) {
  return std::string(R"({"problem": )") + kItoProblem + R"(, "gains": {"a": [0, 3]},
    "objective": {"kind": "amplitude", "expr": "a*x"})" + extra + "}";
}

}  // namespace

TEST_CASE("tune: the Itô example gives the certified closed-form threshold", "[tune-cli]") {
  const CliRun r = sliver("tune builtin:ito-scalar-gain --json --quiet");
  REQUIRE(r.code == 0);
  CHECK(r.err.empty());
  const auto j = nlohmann::json::parse(r.out);
  CHECK(j["certified"] == true);
  const double a = j["gains"]["a"].get<double>();
  CHECK(a > 0.72);
  CHECK(a < 0.7201);
  CHECK(j["objective"]["kind"] == "amplitude");
  CHECK(j["objective"]["value"].get<double>() >= 10 * a);
  CHECK(j["best_certified"]["verification"]["status"] == "proved");
  CHECK(j["search"]["global"] == "GN_ISRES");
  CHECK(j["search"]["local"] == "ipopt");
  CHECK(j["candidates"].size() >= 1);
  // Human-readable form and progress lines.
  const CliRun h = sliver("tune builtin:ito-scalar-gain");
  CHECK(h.code == 0);
  CHECK(h.out.find("best certified:   a = ") != std::string::npos);
  CHECK(h.err.find("tune: global search GN_ISRES") != std::string::npos);
}

TEST_CASE("tune: a sliding-mode law's switching amplitude meets its closed-form optimum", "[tune-cli]") {
  // Every optimal (k, eta) has 10 k + eta = 20.55 (builtin_specs: the worst case a = 2, b = 1, d = 0.5).
  const CliRun r = sliver("tune builtin:smc-scalar-amplitude --json --quiet");
  REQUIRE(r.code == 0);
  const auto j = nlohmann::json::parse(r.out);
  const double k = j["gains"]["k"].get<double>(), eta = j["gains"]["eta"].get<double>();
  CHECK(10 * k + eta >= 20.55 - 1e-9);  // below it the condition fails at x = 10 or x = 0.01
  CHECK(j["objective"]["value"].get<double>() >= 10 * k + eta);
  CHECK(j["objective"]["value"].get<double>() <= 20.55 * 1.001);
}

TEST_CASE("tune: same seed gives the same answer and --out writes the JSON atomically", "[tune-cli]") {
  const std::string spec = write_spec(ito_spec(R"(, "search": {"global": "GN_CRS2_LM", "evaluations": 300})"));
  const fs::path out = scratch_dir() / "tuned.json";
  const CliRun a = sliver("tune '" + spec + "' --json --quiet --seed 3 --threads 2 --out '" + out.string() + "'");
  const CliRun b = sliver("tune '" + spec + "' --json --quiet --seed 3 --threads 1");
  REQUIRE(a.code == 0);
  REQUIRE(b.code == 0);
  auto ja = nlohmann::json::parse(a.out), jb = nlohmann::json::parse(b.out);
  ja.erase("seconds");
  jb.erase("seconds");
  CHECK(ja == jb);
  CHECK(ja["search"]["seed"] == 3);
  auto jf = nlohmann::json::parse(read_text(out));
  jf.erase("seconds");
  CHECK(jf == ja);
  const CliRun bad_out = sliver("tune '" + spec + "' --json --quiet --out /nonexistent-dir/x.json");
  CHECK(bad_out.code == 1);
  CHECK(one_line(bad_out.err));
}

TEST_CASE("tune: no certified gain exits 20 and reports the best uncertified one", "[tune-cli]") {
  // a in [0, 0.7]: every a is below the threshold 0.72, so every candidate is refuted.
  const std::string spec = write_spec(std::string(R"({"problem": )") + kItoProblem + R"(, "gains": {"a": [0, 0.7]},
    "objective": {"kind": "amplitude", "expr": "a*x"}, "search": {"rounds": 2}})");
  const CliRun r = sliver("tune '" + spec + "' --json --quiet");
  REQUIRE(r.code == 20);
  const auto j = nlohmann::json::parse(r.out);
  CHECK(j["certified"] == false);
  CHECK(j["best_certified"].is_null());
  CHECK(j["best_uncertified"]["verification"]["status"] == "refuted");
  CHECK(j["best_uncertified"]["verification"].contains("witness"));
  CHECK(j["gains"]["a"].get<double>() <= 0.7);
}

TEST_CASE("tune: a simulation cost through the runtime", "[tune-cli]") {
  const std::string spec = write_spec(R"({
    "problem": "builtin:motor-rig-gains",
    "gains": {"k1": [0.5, 3], "k2": [0.5, 3]},
    "objective": {"kind": "simulation",
      "scenario": {"plant": {"name": "motor-rig"}, "law": {"name": "state-feedback", "k": [1, 1]},
                   "Ts": 0.001, "horizon": 2, "seed": 1},
      "bind": {"k1": "/law/k/0", "k2": "/law/k/1"},
      "metric": "rms_tracking_error + 0.02*chattering_index"},
    "search": {"evaluations": 40, "local_evaluations": 20, "rounds": 1}})");
  const CliRun r = sliver("tune '" + spec + "' --json --quiet");
  REQUIRE((r.code == 0 || r.code == 20));
  const auto j = nlohmann::json::parse(r.out);
  CHECK(j["objective"]["kind"] == "simulation");
  CHECK(j["search"]["local"] == "LN_COBYLA");
  for (const auto& c : j["candidates"]) {
    CHECK(c["objective"].get<double>() > 0);
    CHECK(c["gains"]["k1"].get<double>() >= 0.5);
    CHECK(c["gains"]["k2"].get<double>() <= 3);
  }
  CHECK(j["certified"] == (r.code == 0));
}

TEST_CASE("tune: constraints that depend on the gains move the region and empty regions are not certified", "[tune-cli]") {
  // x <= 3a with the drift -a x + 0.5 (x + |x|): on x > 0, F = x^2 (1 - a + p^2/2) needs a > 1.72.
  const CliRun moving = sliver("tune '" + write_spec(R"json({"problem": {"states": {"x": [-10, 10]},
    "exclude": {"x": [-0.01, 0.01]}, "params": {"p": [-1.2, 1.2]}, "constants": {"a": 1},
    "drift": ["-a*x + 0.5*(x+abs(x))"], "diffusion": [["p*x"]], "V": "0.5*x^2", "constraints": ["x - 3*a"]},
    "gains": {"a": [0.1, 3]}, "objective": {"kind": "amplitude", "expr": "a*x"}})json") + "' --json --quiet");
  REQUIRE(moving.code == 0);
  const auto m = nlohmann::json::parse(moving.out);
  CHECK(m["gains"]["a"].get<double>() > 1.72);
  CHECK(m["gains"]["a"].get<double>() < 1.73);
  // c -> 1 shrinks {x^2 <= 100 (1 - c)} into the exclude box: proofs there are vacuous.
  const CliRun vacuous = sliver("tune '" + write_spec(R"json({"problem": {"states": {"x": [-10, 10]},
    "exclude": {"x": [-0.01, 0.01]}, "params": {"p": [-1.2, 1.2]}, "constants": {"a": 1, "c": 0},
    "drift": ["-a*x"], "diffusion": [["p*x"]], "V": "0.5*x^2", "constraints": ["x^2 - 100*(1-c)"]},
    "gains": {"a": [0, 3], "c": [0, 1]}, "objective": {"kind": "amplitude", "expr": "a*x*(1-c)"}})json") +
                                      "' --json --quiet");
  const auto v = nlohmann::json::parse(vacuous.out);
  for (const auto& c : v["candidates"])
    if (c["verification"].contains("vacuous")) CHECK(c["verification"]["boxes"]["proved"] == 0);
  if (vacuous.code == 0) {
    CHECK(v["best_certified"]["verification"]["boxes"]["proved"].get<int>() > 0);
    CHECK_FALSE(v["best_certified"]["verification"].contains("vacuous"));
  }
  // An amplitude undefined on part of the box (sqrt of negative x) has no finite bound.
  const CliRun undefined = sliver("tune '" + write_spec(std::string(R"({"problem": )") + kItoProblem +
                                                        R"json(, "gains": {"a": [0, 3]}, "objective": {"kind": "amplitude", "expr": "a*sqrt(x)"}})json") +
                                  "' --json --quiet");
  const auto u = nlohmann::json::parse(undefined.out);
  CHECK(u["objective"]["value"] == "inf");
}

TEST_CASE("tune: bad input is one line and exit 2", "[tune-cli]") {
  const std::string ok_objective = R"("objective": {"kind": "amplitude", "expr": "a*x"})";
  const std::vector<std::string> bad = {
      "{",                                                                                   // malformed JSON
      std::string(R"({"problem": )") + kItoProblem + R"(, "gains": {"a": [0, 3]}, "objective": {"kind": "amplitude", "expr": "a*x"}, "colour": 1})",
      std::string(R"({"problem": )") + kItoProblem + R"(, "gains": {"b": [0, 3]}, )" + ok_objective + "}",
      std::string(R"({"problem": )") + kItoProblem + R"(, "gains": {"a": [3, 0]}, )" + ok_objective + "}",
      std::string(R"({"problem": )") + kItoProblem + R"(, "gains": {"a": [0, "nan"]}, )" + ok_objective + "}",
      std::string(R"({"problem": )") + kItoProblem + R"(, "gains": {"a": [0, 3]}, "objective": {"kind": "fastest"}})",
      std::string(R"({"problem": )") + kItoProblem + R"(, "gains": {"a": [0, 3]}, "objective": {"kind": "amplitude", "expr": "a*y"}})",
      ito_spec(R"(, "search": {"global": "GN_MAGIC"})"),
      ito_spec(R"(, "search": {"local": "LN_MAGIC"})"),
      ito_spec(R"(, "search": {"evaluations": 0})"),
      ito_spec(R"(, "search": {"evaluations": 4294967295})"),
      ito_spec(R"(, "search": {"samples": 1000000000000})"),
      ito_spec(R"(, "search": {"global": "GN_CRS2_LM", "population": 1})"),  // NLopt: population >= n + 1
      std::string(R"({"problem": )") + kItoProblem + R"(, "gains": {"a": [0, 3]}, "objective": {"kind": "certified-box", "over": ["p"]}, "search": {"local": "ipopt"}})",
      std::string(R"({"problem": )") + kItoProblem + R"(, "gains": {"a": [0, 3]}, "objective": {"kind": "certified-box", "over": ["a"]}})",
      std::string(R"({"problem": )") + kItoProblem + R"(, "gains": {"a": [0, 3]}, "objective": {"kind": "simulation", "scenario": {"plant": "motor-rig"}, "bind": {"a": "/law/k/0"}}})",
      R"({"problem": "builtin:nope", "gains": {"a": [0, 3]}, "objective": {"kind": "amplitude", "expr": "a"}})",
  };
  for (const auto& text : bad) {
    const CliRun r = sliver("tune '" + write_spec(text) + "' --json --quiet");
    INFO(text);
    CHECK(r.code == 2);
    CHECK(one_line(r.err));
    CHECK(r.out.empty());
  }
  const CliRun missing = sliver("tune /nonexistent/spec.json --json");
  CHECK(missing.code == 2);
  CHECK(one_line(missing.err));
  for (const char* flag : {"--seed -5", "--threads -1", "--threads 100000"}) {
    const CliRun r = sliver(std::string("tune builtin:ito-scalar-gain --json --quiet ") + flag);
    INFO(flag);
    CHECK(r.code == 2);
    CHECK(one_line(r.err));
  }
  const CliRun unknown = sliver("tune builtin:nope --json");
  CHECK(unknown.code == 2);
  CHECK(unknown.err.find("motor-rig-input") != std::string::npos);
}
