// `mpirun -n 3 sliver verify|pave ...` against the single-process run: the printed result, the JSON and
// pave.json are byte-identical (apart from the timing fields); a rank that dies fails the run with
// mpirun's message naming it and no result. Skipped when mpirun is missing, and in the sanitizer
// build (Open MPI's own allocations at MPI_Init are reported as leaks there).
#include <catch2/catch.hpp>

#include <cstdlib>
#include <filesystem>
#include <regex>
#include <string>

#include "cli_run.hpp"

using sliver_test::read_text;
using sliver_test::run_sliver;

namespace {

#if defined(__SANITIZE_ADDRESS__)
constexpr bool kSanitized = true;
#else
constexpr bool kSanitized = false;
#endif

bool mpi_available() {
  if (kSanitized) return false;
  static const bool found = std::system("command -v mpirun > /dev/null 2>&1") == 0;
  return found;
}

// mpirun, allowed to run as root (CI containers), 3 ranks on 2 cores.
const std::string kMpirun =
    "env OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMPI_MCA_rmaps_base_oversubscribe=1 "
    "mpirun -n 3 --oversubscribe '" SLIVER_BINARY "' ";

sliver_test::CliRun run_mpi(const std::string& args, const std::string& env = "") {
  // run_sliver quotes the binary it is given; here the "binary" is mpirun with sliver after it.
  static int counter = 0;
  const auto dir = sliver_test::cli_scratch_dir();
  const std::string id = "mpi" + std::to_string(counter++);
  const auto out = dir / (id + ".out"), err = dir / (id + ".err");
  const std::string cmd = env + " " + kMpirun + args + " > '" + out.string() + "' 2> '" + err.string() + "'";
  const int status = std::system(cmd.c_str());
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, read_text(out), read_text(err)};
}

std::string without_seconds(const std::string& s) {
  static const std::regex json_seconds(R"(,?"seconds": ?[0-9.e+-]+)"), line_seconds(R"(seconds: [^\n]*\n)");
  return std::regex_replace(std::regex_replace(s, json_seconds, ""), line_seconds, "");
}

}  // namespace

TEST_CASE("mpirun verify: same result as one process", "[distributed]") {
  if (!mpi_available()) return;
  // The natural extension alone needs ~28k boxes in waves of thousands: every rank gets chunks.
  for (const std::string args : {"verify builtin:motor-rig --natural-only --json", "verify builtin:motor-rig-gains"}) {
    INFO(args);
    const auto one = run_sliver(args + " --quiet");
    const auto many = run_mpi(args + " --threads 2");
    CHECK(many.code == one.code);
    CHECK(without_seconds(many.out) == without_seconds(one.out));
    CHECK((one.out.find("status:") != std::string::npos || one.out.find("\"status\"") != std::string::npos));
    // Rank 0 reports the load per rank; every rank decided boxes in the big run.
    if (args.find("natural-only") != std::string::npos) {
      std::smatch m;
      REQUIRE(std::regex_search(many.err, m, std::regex(R"(verify: 3 ranks, boxes per rank (\d+) (\d+) (\d+))")));
      CHECK(std::stoul(m[2]) > 0);
      CHECK(std::stoul(m[3]) > 0);
    }
  }
}

TEST_CASE("mpirun pave: same pave.json and output as one process", "[distributed]") {
  if (!mpi_available()) return;
  const auto dir = sliver_test::cli_scratch_dir();
  const std::string args = "pave builtin:motor-rig-gains --over k1,k2 --min-width 0.2 --threads 1";
  const auto one = run_sliver(args + " --quiet --out '" + (dir / "pave1").string() + "'");
  const auto many = run_mpi(args + " --out '" + (dir / "pave3").string() + "'");
  REQUIRE(one.code == 0);
  CHECK(many.code == 0);
  // Every rank decided paver boxes.
  std::smatch m;
  REQUIRE(std::regex_search(many.err, m, std::regex(R"(pave: 3 ranks, boxes per rank (\d+) (\d+) (\d+))")));
  CHECK(std::stoul(m[2]) > 0);
  CHECK(std::stoul(m[3]) > 0);
  const std::string one_json = read_text(dir / "pave1" / "pave.json");
  CHECK(one_json.find("\"certified\"") != std::string::npos);
  CHECK(without_seconds(read_text(dir / "pave3" / "pave.json")) == without_seconds(one_json));
  auto printed = [&](const std::string& s) {  // the "wrote DIR/pave.png" line names each run's directory
    return std::regex_replace(without_seconds(s), std::regex("wrote [^\n]*\n"), "");
  };
  CHECK(printed(many.out) == printed(one.out));
}

TEST_CASE("mpirun pave: a rank that dies fails the run, no result", "[distributed]") {
  if (!mpi_available()) return;
  const auto out_dir = sliver_test::cli_scratch_dir() / "pave_killed";
  const auto r = run_mpi("pave builtin:motor-rig-gains --over k1,k2 --min-width 0.2 --quiet --threads 1 --out '" +
                             out_dir.string() + "'",
                         "SLIVER_TEST_KILL_RANK1_AFTER_BOXES=1");
  CHECK(r.code != 0);
  CHECK(r.out.empty());
  CHECK(!std::filesystem::exists(out_dir / "pave.json"));
  CHECK(std::regex_search(r.err, std::regex(R"(process rank 1 .* exited on signal 9)")));
}
