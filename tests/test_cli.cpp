// The sliver command line end to end: eval (single and batch), verify exit codes, pave outputs,
// one-line errors for bad input.
#include <catch2/catch.hpp>

#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

namespace {

struct Run {
  int code;
  std::string out;
};

Run run(const std::string& args, const std::string& input = "") {
  std::string command = std::string(SLIVER_BINARY) + " " + args + " 2>&1";
  if (!input.empty()) {
    const std::string path = std::filesystem::temp_directory_path() / "sliver_cli_input.txt";
    std::ofstream(path) << input;
    command = std::string(SLIVER_BINARY) + " " + args + " < " + path + " 2>&1";
  }
  FILE* pipe = popen(command.c_str(), "r");
  REQUIRE(pipe != nullptr);
  std::string out;
  std::array<char, 4096> buf{};
  while (std::size_t n = std::fread(buf.data(), 1, buf.size(), pipe)) out.append(buf.data(), n);
  const int status = pclose(pipe);
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, out};
}

std::size_t count_lines(const std::string& s) { return static_cast<std::size_t>(std::count(s.begin(), s.end(), '\n')); }

}  // namespace

TEST_CASE("eval prints interval and affine enclosures") {
  const Run r = run("eval \"x*(1-x)\" --var x=[0,1] --json");
  REQUIRE(r.code == 0);
  const auto j = nlohmann::json::parse(r.out);
  REQUIRE(j["interval"][0].get<double>() <= 0);
  REQUIRE(j["interval"][1].get<double>() >= 1);
  REQUIRE(j["affine"][1].get<double>() < 0.3);  // affine keeps the dependency
  REQUIRE(j["affine"][1].get<double>() >= 0.25);
}

TEST_CASE("eval encloses decimal literals and bounds outward") {
  const Run r = run("eval \"x*3\" --var x=[0.1,0.1] --arith interval --json");
  REQUIRE(r.code == 0);
  const auto j = nlohmann::json::parse(r.out);
  REQUIRE(j["interval"][0].get<double>() < 0.3);
  REQUIRE(j["interval"][1].get<double>() > 0.3);
  REQUIRE_FALSE(j.contains("affine"));
}

TEST_CASE("eval reports bad input on one line with exit code 2") {
  for (const std::string args : {"eval \"sine(x)\" --var x=[0,1]", "eval \"x+\" --var x=[0,1]", "eval \"x+z\" --var x=[0,1]",
                                 "eval x --var x=[2,1]", "eval x --var x=[nan,1]", "eval \"min(x)\" --var x=[0,1]",
                                 "eval x --var x=[0,1] --arith fancy"}) {
    const Run r = run(args);
    INFO(args << " -> " << r.out);
    REQUIRE(r.code == 2);
    REQUIRE(count_lines(r.out) == 1);
  }
  REQUIRE(run("eval \"sine(x)\" --var x=[0,1]").out.find("column 1") != std::string::npos);
}

TEST_CASE("eval --batch answers every line in order, errors included") {
  const std::string input =
      "{\"id\": 1, \"expr\": \"x+y\", \"vars\": {\"x\": [1, 2], \"y\": [\"0x1p-1\", 0.5]}}\n"
      "{\"id\": \"two\", \"expr\": \"log(x)\", \"vars\": {\"x\": [-2, -1]}, \"arith\": \"interval\"}\n"
      "{\"id\": [3], \"expr\": \"bogus(x)\", \"vars\": {\"x\": [0, 1]}}\n"
      "not json\n"
      "{\"id\": 5.5, \"expr\": \"1/x\", \"vars\": {\"x\": [0, 4]}, \"arith\": \"interval\"}\n";
  const Run r = run("eval --batch -", input);
  REQUIRE(r.code == 0);
  std::istringstream lines(r.out);
  std::vector<nlohmann::json> out;
  for (std::string line; std::getline(lines, line);) out.push_back(nlohmann::json::parse(line));
  REQUIRE(out.size() == 5);
  REQUIRE(out[0]["id"] == 1);
  REQUIRE(out[0]["interval"][0].get<double>() == 1.5);
  REQUIRE(out[0]["interval"][1].get<double>() == 2.5);
  REQUIRE(out[0].contains("affine"));
  REQUIRE(out[1]["id"] == "two");
  REQUIRE(out[1]["interval"] == "empty");
  REQUIRE(out[2]["id"] == nlohmann::json::array({3}));
  REQUIRE(out[2].contains("error"));
  REQUIRE(out[3].contains("error"));
  REQUIRE(out[4]["id"] == 5.5);
  REQUIRE(out[4]["interval"][0].get<double>() == 0.25);
  REQUIRE(out[4]["interval"][1] == "inf");
  REQUIRE(run("eval --batch /nonexistent/file").code == 2);
}

TEST_CASE("verify exit codes: 0 proved, 10 refuted, 2 bad input") {
  const Run proved = run("verify builtin:ito-scalar --json --quiet");
  REQUIRE(proved.code == 0);
  const auto j = nlohmann::json::parse(proved.out);
  REQUIRE(j["status"] == "proved");
  for (const char* key : {"boxes", "volume_fraction", "margin", "seconds"}) REQUIRE(j.contains(key));
  const Run refuted = run("verify builtin:ito-scalar-wide --json --quiet");
  REQUIRE(refuted.code == 10);
  const auto w = nlohmann::json::parse(refuted.out);
  REQUIRE(w["status"] == "refuted");
  REQUIRE(w["witness"].contains("x"));
  REQUIRE(w["witness"].contains("p"));
  REQUIRE(w["witness"]["value"].get<double>() >= 0);
  const Run missing = run("verify /nonexistent.json");
  REQUIRE(missing.code == 2);
  REQUIRE(count_lines(missing.out) == 1);
}

TEST_CASE("verify returns 20 when the budget runs out") {
  const Run r = run("verify builtin:vanderpol --max-boxes 5 --json --quiet");
  REQUIRE(r.code == 20);
  REQUIRE(nlohmann::json::parse(r.out)["status"] == "unknown");
}

TEST_CASE("pave writes JSON and pictures") {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / "sliver_cli_pave";
  std::filesystem::remove_all(dir);
  const Run r = run("pave builtin:ito-scalar-pave --over p --min-width 1e-3 --quiet --json --out " + dir.string());
  INFO(r.out);
  REQUIRE(r.code == 0);
  const auto j = nlohmann::json::parse(r.out);
  REQUIRE(j["counts"]["certified"].get<int>() > 0);
  REQUIRE(j["counts"]["refuted"].get<int>() > 0);
  for (const char* f : {"pave.json", "pave.png", "pave.svg"}) {
    REQUIRE(std::filesystem::exists(dir / f));
    REQUIRE(std::filesystem::file_size(dir / f) > 100);
  }
  REQUIRE(run("pave builtin:ito-scalar-pave --over x").code == 2);
  REQUIRE(run("pave builtin:ito-scalar-pave --over nope").code == 2);
}
