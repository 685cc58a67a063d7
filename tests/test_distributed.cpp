// `mpirun -n 3 sliver verify|pave ...` against the single-process run: the printed result, the JSON and
// pave.json are byte-identical (apart from the timing fields); a rank that dies fails the run with
// mpirun's message naming it and no result. Skipped when mpirun is missing, and in the sanitizer
// build (Open MPI's own allocations at MPI_Init are reported as leaks there).
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <regex>
#include <string>

#include "cli_run.hpp"
#include "verify/distributed_codec.hpp"
#include "verify/distributed_schedule.hpp"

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

TEST_CASE("distributed codec: outcomes round-trip bit for bit", "[distributed]") {
  using namespace sliver;
  using namespace sliver::verify;
  BoxOutcome o;
  o.verdict = BoxVerdict::split;
  o.sup = -0.0;
  o.split_dim = 3;
  o.children = {{Interval(0.1, 0.30000000000000004, true), Interval(-kInf, 2, true)}, {Interval(1e-310, 1e308, true)}};
  o.witness = Witness{{0.1, -0.0, 5e-324}, 0.0};
  std::vector<std::byte> bytes;
  distributed::ByteWriter w(bytes);
  distributed::encode(w, o);
  BoxOutcome back;
  distributed::ByteReader r(bytes);
  distributed::decode(r, back);
  CHECK(back.verdict == BoxVerdict::split);
  CHECK(std::signbit(back.sup));
  CHECK(back.split_dim == 3);
  REQUIRE(back.children.size() == 2);
  CHECK(back.children[0][0].lower() == 0.1);
  CHECK(back.children[0][0].upper() == 0.30000000000000004);
  CHECK(back.children[0][1].lower() == -kInf);
  CHECK(back.children[1][0].lower() == 1e-310);
  REQUIRE(back.witness);
  CHECK(back.witness->point == std::vector<double>{0.1, -0.0, 5e-324});
  CHECK(std::signbit(back.witness->point[1]));
  bytes.pop_back();  // a truncated message is an error, not a silently shorter box
  distributed::ByteReader cut(bytes);
  CHECK_THROWS(distributed::decode(cut, back));
}

TEST_CASE("distributed schedule: guided chunks, replay of unbalanced waves", "[distributed]") {
  using namespace sliver::verify::distributed;
  CHECK(next_chunk(1000, 2, 4) == 62);
  CHECK(next_chunk(10, 2, 4) == 4);
  CHECK(next_chunk(3, 2, 4) == 3);
  CHECK(next_chunk(0, 64, 1) == 0);
  SchedulePolicy policy;
  policy.min_chunk = 1;
  // One wave of 400 equal boxes: no latency, near perfect on 4 ranks.
  const std::vector<std::vector<double>> even{std::vector<double>(400, 1e-3)};
  const SimulatedRun e = simulate_schedule(even, 4, policy, 0.0);
  CHECK(e.work == Approx(0.4));
  CHECK(e.efficiency > 0.95);
  CHECK(e.imbalance < 1.05);
  CHECK(simulate_schedule(even, 1, policy, 0.0).makespan == Approx(0.4));
  // The costly boxes all in the first quarter: a static split leaves 3 ranks idle, chunks on demand
  // do not.
  std::vector<double> skewed(400, 1e-4);
  for (std::size_t i = 0; i < 100; ++i) skewed[i] = 1e-2;
  const SimulatedRun s = simulate_schedule({skewed}, 4, policy, 1e-6);
  CHECK(s.static_makespan == Approx(1.0));
  CHECK(s.makespan < 0.5 * s.static_makespan);
  CHECK(s.efficiency > 0.8);
  // Rank 0 deciding a big chunk of its own leaves the others idle once their queues run dry; one box
  // at a time between looks at its messages keeps them served.
  // With 160 boxes the other rank is sent boxes 0..18 first and rank 0's guided chunk would be 19..26:
  // make those the costly ones.
  std::vector<double> wave(160, 1e-2);
  for (std::size_t i = 0; i < 19; ++i) wave[i] = 1e-3;
  for (std::size_t i = 19; i < 27; ++i) wave[i] = 0.1;
  const std::vector<std::vector<double>> costly{wave};
  SchedulePolicy greedy = policy;
  greedy.root_chunk = 1000;
  const SimulatedRun g = simulate_schedule(costly, 2, greedy, 1e-6);
  const SimulatedRun b = simulate_schedule(costly, 2, policy, 1e-6);
  CHECK(g.efficiency < 0.8);
  CHECK(b.efficiency > 0.9);
  // Waves shorter than the minimum chunk stay on rank 0.
  policy.min_chunk = 8;
  const SimulatedRun tiny = simulate_schedule({{1.0, 1.0}}, 4, policy, 0.0);
  CHECK(tiny.busy[0] == Approx(2.0));
  CHECK(tiny.efficiency == Approx(0.25));
}
