// The command line's verdicts and outputs: "lyapunov" and "decrease condition only", vacuous (exit
// 30), the memory budget (exit 20), simulate's "certified", SIGINT/SIGTERM (exit 130/143, no partial
// output: a killed pave leaves the previous output set), gnuplot without a shell.
#include <catch2/catch.hpp>

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <map>
#include <thread>

#include "cli_run.hpp"
#include "numerics/json_input.hpp"
#include "runtime/child_process.hpp"

using namespace sliver_test;
namespace fs = std::filesystem;

extern char** environ;

namespace {

const char* kUnstable = R"J({"states": {"x": [-1, 1]}, "exclude": {"x": [-0.1, 0.1]}, "drift": ["x"], "V": "-x^2/2"})J";
const char* kStable = R"J({"states": {"x": [-1, 1]}, "exclude": {"x": [-0.1, 0.1]}, "drift": ["-x"], "V": "x^2/2"})J";
const char* kEmpty = R"J({"states": {"x": [-1, 1]}, "drift": ["x"], "V": "x^2", "constraints": ["2 - x^2"]})J";
// Two parameters, thousands of parameter boxes at a fine tolerance: a pave of several seconds.
const char* kSlowPave = R"J({"states": {"x1": [-2, 2], "x2": [-2, 2]},
  "exclude": {"x1": [-0.05, 0.05], "x2": [-0.05, 0.05]}, "params": {"a": [-1, 1], "b": [-1, 1]},
  "drift": ["x2", "-x1 - (1 + a)*x2 + b*x1^3/10"], "V": "1.5*x1^2 + x1*x2 + x2^2", "min_width": 0.01})J";

sliver::Json json_of(const std::string& text) { return sliver::parse_json_keeping_decimals(text); }

// Starts sliver with argv (no shell), stdout/stderr to files; sends `signal_number` after `delay`.
struct Killed {
  int code;  // exit status, or -1
  std::string out;
};
Killed run_and_signal(const std::vector<std::string>& args, int signal_number, std::chrono::milliseconds delay) {
  static int counter = 0;
  const fs::path out = cli_scratch_dir() / ("killed_out" + std::to_string(counter)),
                 err = cli_scratch_dir() / ("killed_err" + std::to_string(counter++));
  std::vector<std::string> argv{SLIVER_BINARY};
  argv.insert(argv.end(), args.begin(), args.end());
  std::vector<char*> c;
  for (auto& a : argv) c.push_back(a.data());
  c.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 1, out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_addopen(&actions, 2, err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  pid_t pid = 0;
  REQUIRE(posix_spawn(&pid, c[0], &actions, nullptr, c.data(), environ) == 0);
  posix_spawn_file_actions_destroy(&actions);
  std::this_thread::sleep_for(delay);
  ::kill(pid, signal_number);
  int status = 0;
  ::waitpid(pid, &status, 0);
  return Killed{WIFEXITED(status) ? WEXITSTATUS(status) : -1, read_text(out)};
}

std::map<std::string, std::string> snapshot(const fs::path& dir) {
  std::map<std::string, std::string> files;
  for (const auto& e : fs::directory_iterator(dir)) files[e.path().filename().string()] = read_text(e.path());
  return files;
}

}  // namespace

TEST_CASE("verify: a decrease proof with V not positive definite is not a Lyapunov certificate") {
  const CliRun text = run_sliver("verify '" + write_scratch_file(kUnstable) + "' --quiet");
  CHECK(text.code == 0);
  CHECK(text.out.find("decrease condition only (V not proved positive definite") != std::string::npos);
  CHECK(text.out.find("Lyapunov certificate") == std::string::npos);
  const CliRun json = run_sliver("verify '" + write_scratch_file(kUnstable) + "' --quiet --json");
  REQUIRE(json.code == 0);
  CHECK(json_of(json.out)["status"] == "proved");
  CHECK(json_of(json.out)["lyapunov"] == false);

  const CliRun stable = run_sliver("verify '" + write_scratch_file(kStable) + "' --quiet --json");
  REQUIRE(stable.code == 0);
  CHECK(json_of(stable.out)["lyapunov"] == true);
  CHECK(run_sliver("verify '" + write_scratch_file(kStable) + "' --quiet").out.find("Lyapunov certificate") !=
        std::string::npos);
}

TEST_CASE("verify: an empty region is vacuous (exit 30), never proved") {
  const CliRun r = run_sliver("verify '" + write_scratch_file(kEmpty) + "' --quiet --json");
  CHECK(r.code == 30);
  CHECK(json_of(r.out)["status"] == "vacuous");
  CHECK(json_of(r.out)["lyapunov"] == false);
}

TEST_CASE("verify: --max-memory gives an unknown verdict when reached, and rejects bad sizes") {
  const CliRun r = run_sliver("verify builtin:vanderpol --quiet --json --max-memory 2K");
  CHECK(r.code == 20);
  CHECK(json_of(r.out)["budget_exhausted"] == "memory");
  CHECK(run_sliver("verify builtin:vanderpol --quiet --max-memory 64M").code == 0);
  for (const char* bad : {"0", "12Q", "-5", "1.5G"}) {
    const CliRun b = run_sliver(std::string("verify builtin:vanderpol --quiet --max-memory ") + bad);
    CHECK(b.code == 2);
    CHECK(is_one_line(b.err));
    CHECK(b.err.find("--max-memory") != std::string::npos);
  }
}

TEST_CASE("simulate: a diverging state feedback with an indefinite P is not certified") {
  const fs::path out = cli_scratch_dir() / "sf_diverging";
  const std::string scenario = write_scratch_file(
      R"J({"plant": "motor-rig", "law": {"name": "state-feedback", "k": [-100, -100]}, "Ts": 0.001, "horizon": 1})J");
  const CliRun r = run_sliver("simulate '" + scenario + "' --out '" + out.string() + "' --quiet");
  REQUIRE(fs::exists(out / "summary.json"));
  const sliver::Json summary = json_of(read_text(out / "summary.json"));
  // No P common to the parameter box exists for this gain: the loop runs uncertified.
  CHECK(summary["certified"] == false);
  (void)r;
  // The same loop with an indefinite P written in the scenario: the decrease may be checked, but the
  // loop is never certified because V is not positive definite.
  const fs::path out2 = cli_scratch_dir() / "sf_diverging_given_p";
  const std::string with_p = write_scratch_file(
      R"J({"plant": "motor-rig", "law": {"name": "state-feedback", "k": [-100, -100], "P": [[1, 0], [0, -1]]}, "Ts": 0.001, "horizon": 1})J");
  run_sliver("simulate '" + with_p + "' --out '" + out2.string() + "' --quiet");
  REQUIRE(fs::exists(out2 / "summary.json"));
  const sliver::Json summary2 = json_of(read_text(out2 / "summary.json"));
  CHECK(summary2["certified"] == false);
  CHECK(summary2["certification"]["lyapunov"] == false);
}

TEST_CASE("SIGINT stops a run with exit 130 and no output") {
  const std::string spec = write_scratch_file(kSlowPave);
  const Killed k = run_and_signal({"pave", spec, "--over", "a,b", "--min-width", "0.002", "--quiet", "--json"}, SIGINT,
                                  std::chrono::milliseconds(700));
  CHECK(k.code == 130);
  CHECK(k.out.empty());
}

TEST_CASE("a pave killed by SIGTERM leaves the previous output set, never a mix") {
  if (!sliver::runtime::program_on_path("gnuplot")) {
    WARN("gnuplot not installed: pave --out cannot draw, skipped");
    return;
  }
  const std::string spec = write_scratch_file(kSlowPave);
  const fs::path out = cli_scratch_dir() / "pave_set";
  const CliRun first = run_sliver("pave '" + spec + "' --over a,b --min-width 0.25 --quiet --out '" + out.string() + "'");
  REQUIRE(first.code == 0);
  const auto old_set = snapshot(out);
  REQUIRE(old_set.count("pave.json"));
  REQUIRE(old_set.count("pave.png"));
  const Killed k = run_and_signal({"pave", spec, "--over", "a,b", "--min-width", "0.002", "--quiet", "--out", out.string()},
                                  SIGTERM, std::chrono::milliseconds(1000));
  const auto now = snapshot(out);
  if (k.code == 143) {
    CHECK(now == old_set);  // also: no staging directory left behind
  } else {
    // It finished before the signal: then the whole new set is there.
    WARN("the pave finished before SIGTERM arrived (exit " << k.code << ")");
    REQUIRE(k.code == 0);
    CHECK(now.size() == old_set.size());
    CHECK(now.at("pave.json") != old_set.at("pave.json"));
  }
}

TEST_CASE("gnuplot runs without a shell: an output directory named it's works") {
  if (!sliver::runtime::program_on_path("gnuplot")) {
    WARN("gnuplot not installed, skipped");
    return;
  }
  const fs::path out = cli_scratch_dir() / "it's; echo $HOME";
  fs::remove_all(out);
  std::string quoted = "\"";  // for the test's own shell: only $ needs escaping inside double quotes
  for (char ch : out.string()) quoted += ch == '$' ? std::string("\\$") : std::string(1, ch);
  quoted += "\"";
  const CliRun r = run_sliver("pave builtin:ito-scalar --over p --quiet --out " + quoted);
  INFO(r.err);
  REQUIRE(r.code == 0);
  CHECK(fs::file_size(out / "pave.png") > 0);
  CHECK(fs::exists(out / "pave.svg"));
  CHECK(fs::exists(out / "pave.json"));
}

TEST_CASE("an interrupted simulate writes no files and a finished one writes the whole set") {
  const fs::path out = cli_scratch_dir() / "simulate_interrupted";
  fs::remove_all(out);
  const std::string scenario = write_scratch_file(
      R"J({"plant": "motor-rig", "law": {"name": "state-feedback", "k": [1, 1]}, "Ts": 0.001, "horizon": 20})J");
  const Killed k = run_and_signal({"simulate", scenario, "--out", out.string(), "--quiet"}, SIGINT,
                                  std::chrono::milliseconds(150));
  // 130: the handler stopped it; -1: the signal came before the handler was installed (a slow
  // start-up, as under the sanitizers) and killed it. Either way nothing may be written.
  if (k.code == 130 || k.code == -1) {
    CHECK((!fs::exists(out) || fs::is_empty(out)));
  } else {
    WARN("simulate finished before SIGINT arrived (exit " << k.code << ")");
    CHECK(k.code == 0);
    CHECK(fs::exists(out / "summary.json"));
    CHECK(fs::exists(out / "trajectory.csv"));
  }
}

TEST_CASE("a search that would exhaust memory: the budget gives unknown, without it one line and exit 1") {
  // F = -(x - 0.3 y)^2 vanishes on a line that no double point lies on exactly: the boxes along it
  // are never proved nor refuted, and each wave doubles them down to min_width 1e-12.
  const std::string spec = write_scratch_file(
      R"J({"states": {"x": [-1, 2], "y": [-1, 2]}, "drift": ["-x + 0.3*y", "0"],
           "V": "x^2/2 - 0.3*x*y + 0.045*y^2", "min_width": 1e-12})J");
  const CliRun budget = run_sliver("verify '" + spec + "' --quiet --json --threads 1 --max-boxes 1000000000 --max-memory 2M");
  CHECK(budget.code == 20);
  CHECK(json_of(budget.out)["budget_exhausted"] == "memory");
  // With the budget out of reach and 150 MB of address space, std::bad_alloc: one line, exit 1.
  // (Not under AddressSanitizer, which reserves terabytes of address space at start-up.)
#if defined(__SANITIZE_ADDRESS__)
  return;
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
  return;
#endif
#endif
  const std::string limited = "sh -c \"ulimit -v 150000; exec '" + std::string(SLIVER_BINARY) + "' verify '" + spec +
                              "' --quiet --threads 1 --max-boxes 1000000000 --max-memory 1T\"";
  const fs::path err = cli_scratch_dir() / "oom_err";
  const int status = std::system((limited + " > /dev/null 2> '" + err.string() + "'").c_str());
  CHECK(WIFEXITED(status));
  CHECK(WEXITSTATUS(status) == 1);
  const std::string message = read_text(err);
  CHECK(is_one_line(message));
  CHECK(message.find("out of memory") != std::string::npos);
}
