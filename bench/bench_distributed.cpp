// bench_distributed: how a distributed pave would spread over 1..64 ranks. Paves the motor-rig gains
// (k1, k2) at a tolerance (argument 1, default 0.03 = the CLI default, ~10 s on one core), timing every
// paver box on one thread, then replays the recorded waves of per-box costs through the scheduler of
// verify/distributed_schedule.hpp (guided chunks handed out by rank 0, which works too) with a
// one-way message latency per chunk (argument 2, seconds, default 2e-5). Prints, per rank count, the
// parallel efficiency (work / (ranks x makespan)), the load imbalance (max / mean busy time) and the
// efficiency of a static split of each wave into equal blocks, for comparison.
// The measured 1- and 2-rank runs: bench/bench_distributed.sh.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "app/builtin_specs.hpp"
#include "numerics/json_decimal.hpp"
#include "verify/distributed_schedule.hpp"
#include "verify/paver.hpp"
#include "verify/spec_json.hpp"

using namespace sliver;

int main(int argc, char** argv) {
  const double tolerance = argc > 1 ? std::atof(argv[1]) : 0.03;
  const double latency = argc > 2 ? std::atof(argv[2]) : 2e-5;
  const verify::ItoProblem problem =
      verify::problem_from_json(parse_json_keeping_decimals(app::builtin_spec_text("motor-rig-gains")));
  const verify::CompiledCondition condition = verify::compile_condition(problem);
  verify::PaveOptions options;
  const auto names = problem.variable_names();
  for (const char* name : {"k1", "k2"})
    options.paved.push_back(static_cast<std::size_t>(std::find(names.begin(), names.end(), name) - names.begin()));
  options.tolerance = tolerance;
  options.min_width = problem.min_width;
  options.threads = 1;
  options.quiet = true;

  std::vector<std::vector<double>> waves;
  verify::distributed::box_cost_recorder() = &waves;
  const auto t0 = std::chrono::steady_clock::now();
  const verify::PaveResult r = verify::pave_parameters(problem, condition, options);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  verify::distributed::box_cost_recorder() = nullptr;

  std::size_t boxes = 0;
  double widest = 0, costliest = 0;
  for (const auto& w : waves) {
    boxes += w.size();
    widest = std::max(widest, static_cast<double>(w.size()));
    for (double c : w) costliest = std::max(costliest, c);
  }
  std::printf("motor-rig-gains pave, tolerance %g: %zu paver boxes in %zu waves (widest %g), %zu leaves "
              "(%zu certified), %.2f s on one thread, costliest box %.2f ms\n",
              tolerance, boxes, waves.size(), widest, r.boxes.size(), r.certified, seconds, costliest * 1e3);
  std::printf("simulated, one thread per rank, latency %g s per message (pave: chunks of at least one box, rank 0 one box at a time)\n", latency);
  std::printf("%6s %12s %11s %10s %17s\n", "ranks", "makespan s", "efficiency", "imbalance", "static efficiency");
  verify::distributed::SchedulePolicy policy;
  policy.min_chunk = 1;   // pave's (verify/paver.cpp)
  policy.root_chunk = 1;  // one thread on rank 0 (verify/distributed_wave.hpp)
  for (int ranks : {1, 2, 4, 8, 16, 32, 64}) {
    const auto s = verify::distributed::simulate_schedule(waves, ranks, policy, latency);
    std::printf("%6d %12.3f %11.3f %10.3f %17.3f\n", ranks, s.makespan, s.efficiency, s.imbalance,
                s.work / (ranks * s.static_makespan));
  }
  return 0;
}
