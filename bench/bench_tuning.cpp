// bench_tuning: the built-in tuning specs in-process (parsing not counted): time of the whole
// certified tuning, and as a baseline in the same run the global search alone with the same budget
// (what an uncertified tuner would spend) and one verification of the certified answer.
// Run: build/bench/bench_tuning --benchmark_repetitions=3 --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include <string>

#include "app/tune_spec.hpp"
#include "synthesis/certified_tuning.hpp"

using namespace sliver;

namespace {

app::TuneSpec load(const std::string& name) {
  std::string dir;
  return app::tune_spec_from_json(app::load_tune_spec("builtin:" + name, dir), dir);
}

void tune(benchmark::State& state, const std::string& name) {
  const app::TuneSpec t = load(name);
  synthesis::TuningResult r;
  for (auto _ : state) {
    r = synthesis::tune_certified_gains(t.problem, t.gains, t.objective, t.options);
    benchmark::DoNotOptimize(r.evaluations);
  }
  state.counters["certified"] = r.best_certified ? 1 : 0;
  state.counters["candidates"] = static_cast<double>(r.candidates.size());
  state.counters["evaluations"] = r.evaluations;
  if (r.best_certified) state.counters["objective"] = r.candidates[*r.best_certified].objective;
}

// The same problem with no counterexample rounds, no bisection and one candidate: the global search
// plus a single verification, the floor of what certification can cost.
void global_only(benchmark::State& state, const std::string& name) {
  app::TuneSpec t = load(name);
  t.options.rounds = 0;
  t.options.tighten_steps = 0;
  synthesis::TuningResult r;
  for (auto _ : state) {
    r = synthesis::tune_certified_gains(t.problem, t.gains, t.objective, t.options);
    benchmark::DoNotOptimize(r.evaluations);
  }
  state.counters["evaluations"] = r.evaluations;
}

void BM_Tune_ItoScalarGain(benchmark::State& s) { tune(s, "ito-scalar-gain"); }
void BM_Global_ItoScalarGain(benchmark::State& s) { global_only(s, "ito-scalar-gain"); }
void BM_Tune_MotorRigInput(benchmark::State& s) { tune(s, "motor-rig-input"); }
void BM_Global_MotorRigInput(benchmark::State& s) { global_only(s, "motor-rig-input"); }
void BM_Tune_MotorRigRobust(benchmark::State& s) { tune(s, "motor-rig-robust"); }

}  // namespace

BENCHMARK(BM_Tune_ItoScalarGain)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Global_ItoScalarGain)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Tune_MotorRigInput)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Global_MotorRigInput)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Tune_MotorRigRobust)->Unit(benchmark::kMillisecond)->Iterations(1);

BENCHMARK_MAIN();
