// The sliver command line end to end: eval (single and batch), verify exit codes, pave outputs,
// one-line errors for bad input.
#include <catch2/catch.hpp>

#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "cli_run.hpp"

namespace {

struct Run {
  int code;
  std::string out;
};

Run run(const std::string& args, const std::string& input = "") {
  std::string command = std::string(SLIVER_BINARY) + " " + args + " 2>&1";
  if (!input.empty()) {
    const std::string path = sliver_test::cli_scratch_dir() / "input.txt";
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
                                 "eval x --var x=[0,1] --arith fancy", "eval x --var x=[inf,inf]",
                                 "eval x --var x=-inf"}) {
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
  const Run directory = run("eval --batch " + std::filesystem::temp_directory_path().string());
  REQUIRE(directory.code == 2);
  REQUIRE(count_lines(directory.out) == 1);
}

TEST_CASE("eval --batch survives hostile bytes: one answer per line, errors carry the line number") {
  std::string input;
  input += "{\"id\": 1, \"expr\": \"x\", \"vars\": {\"x\": [0, 1]}}\n";
  const std::string nul(1, '\0');
  input += "{\"id\": 2, \"expr\": \"x" + nul + "\", \"vars\": {\"x\": [0, 1]}}\n";  // a raw NUL in a string
  input += "\xff\xfe" + nul + "\x01 not json\n";
  input += "{\"id\": 4, \"expr\": \"x\", \"vars\": {\"x\": [0, 1]}, \"extra\": 1}\n";
  input += "{\"id\": 5, \"expr\": \"x\", \"vars\": {\"x\": [2, 1]}}\n";
  input += "\n";  // blank: no answer, but it counts as line 6
  input += "{\"id\": 7, \"expr\": \"\xff\xc0\", \"vars\": {}}\n";
  input += "{\"id\": 8, \"expr\": \"x\", \"vars\": {\"x\": [0, 1]}, \"id\": 9}\n";
  input += "{\"id\": " + std::string(5000, '[') + std::string(5000, ']') + ", \"expr\": \"x\"}\n";
  input += "{\"id\": 10, \"expr\": \"\\u0000x\", \"vars\": {\"x\": [0, 1]}}\n";
  input += "{\"id\": 11, \"expr\": \"0/0\"}\n";
  input += "{\"id\": 12, \"expr\": \"x - 1\", \"vars\": {\"x\": [0, 1]}}";  // no final newline
  REQUIRE(input.find('\0') != std::string::npos);
  const auto path = sliver_test::write_scratch_file(input, ".jsonl");
  const auto r = sliver_test::run_sliver("eval --batch '" + path + "'");
  REQUIRE(r.code == 0);
  std::istringstream lines(r.out);
  std::vector<nlohmann::json> out;
  for (std::string line; std::getline(lines, line);) {
    INFO(line);
    out.push_back(nlohmann::json::parse(line));  // also checks that the output is valid UTF-8
  }
  REQUIRE(out.size() == 11);
  // Input line of each answer, and which answers are errors.
  const std::vector<int> line_of = {1, 2, 3, 4, 5, 7, 8, 9, 10, 11, 12};
  const std::vector<bool> is_error = {false, true, true, true, true, true, true, true, true, false, false};
  REQUIRE(out[0]["interval"] == nlohmann::json::array({0, 1}));
  for (std::size_t k = 1; k < line_of.size(); ++k) {
    INFO(out[k].dump());
    REQUIRE(out[k].contains("error") == is_error[k]);
    if (is_error[k]) REQUIRE(out[k]["line"] == line_of[k]);
  }
  REQUIRE(out[3]["error"].get<std::string>().find("extra") != std::string::npos);
  REQUIRE(out[3]["id"] == 4);
  REQUIRE(out[4]["error"].get<std::string>().find("'x'") != std::string::npos);
  REQUIRE(out[6]["error"].get<std::string>().find("duplicate key 'id'") != std::string::npos);
  REQUIRE(out[9]["interval"] == "empty");  // 0/0 is defined nowhere
  REQUIRE(out[10]["interval"] == nlohmann::json::array({-1, 0}));
}

TEST_CASE("eval --batch: a line with 40 000 variables is answered exactly") {
  std::string expr, vars;
  for (int i = 0; i < 40000; ++i) {
    expr += (i ? "+x" : "x") + std::to_string(i);
    vars += (i ? ", \"x" : "\"x") + std::to_string(i) + "\": [0, 1]";
  }
  const std::string line = "{\"id\": \"wide\", \"expr\": \"" + expr + "\", \"vars\": {" + vars + "}}\n";
  const auto r = sliver_test::run_sliver("eval --batch '" + sliver_test::write_scratch_file(line + line, ".jsonl") + "'");
  REQUIRE(r.code == 0);
  std::istringstream lines(r.out);
  int answered = 0;
  for (std::string l; std::getline(lines, l); ++answered) {
    const auto j = nlohmann::json::parse(l);
    INFO(l.substr(0, 200));
    REQUIRE(j["interval"] == nlohmann::json::array({0, 40000}));
    REQUIRE(j["affine"] == nlohmann::json::array({0, 40000}));
  }
  REQUIRE(answered == 2);
}

TEST_CASE("eval 0/0 is the empty set, 0*log(x) keeps the domain of log") {
  const Run r = run("eval \"0/0\" --json");
  REQUIRE(r.code == 0);
  const auto j = nlohmann::json::parse(r.out);
  REQUIRE(j["interval"] == "empty");
  REQUIRE(j["affine"] == "empty");
  const auto k = nlohmann::json::parse(run("eval \"0*log(x - 20)\" --var x=[-1,1] --json").out);
  REQUIRE(k["interval"] == "empty");
  const auto d = nlohmann::json::parse(run("eval \"x/y\" --var x=[-1,0] --var y=[0,1] --json").out);
  REQUIRE(d["interval"] == nlohmann::json::array({"-inf", 0}));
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
  const std::filesystem::path dir = sliver_test::cli_scratch_dir() / "pave";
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
