// bench_pendulum: the paper-002 pieces of `sliver reproduce ftsmc-pendulum` in-process: the 10 s
// closed-loop simulation (FTSMC with the ICD), building the regression, least squares and DE/rand/1/bin
// (NP 90, G 200) on it, and one side of the reaching-condition certificate (docs/runtime.md).
// Run: build/bench/bench_pendulum --benchmark_repetitions=3 --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include "runtime/pendulum_certificates.hpp"
#include "runtime/pendulum_identification.hpp"
#include "runtime/scenario.hpp"

using namespace sliver::runtime;

namespace {

Scenario identification_scenario() {
  return build_scenario(parse_scenario_text(
      R"({"plant": {"name": "inverted-pendulum", "x0": [1, 0], "disturbance_amplitude": 0},
          "law": {"name": "ftsm", "theta_hat": [2.75, 27.5, 0.525]}, "Ts": 0.001, "horizon": 10, "record_interval": 0.001})"));
}

SimResult identification_record() {
  Scenario sc = identification_scenario();
  return simulate(*sc.plant, *sc.controller, {}, sc.options);
}

void BM_Simulate_Ftsmc10s(benchmark::State& state) {
  for (auto _ : state) {
    Scenario sc = identification_scenario();
    benchmark::DoNotOptimize(simulate(*sc.plant, *sc.controller, {}, sc.options).final_time);
  }
}

void BM_Regression(benchmark::State& state) {
  const SimResult run = identification_record();
  for (auto _ : state) benchmark::DoNotOptimize(pendulum_regression(run, 1e-3, RegressionOptions{}).tau.size());
}

void BM_LeastSquares(benchmark::State& state) {
  const PendulumRegression r = pendulum_regression(identification_record(), 1e-3, RegressionOptions{});
  for (auto _ : state) benchmark::DoNotOptimize(least_squares_theta(r)(0));
}

void BM_DifferentialEvolution_NP90_G200(benchmark::State& state) {
  const PendulumRegression r = pendulum_regression(identification_record(), 1e-3, RegressionOptions{});
  for (auto _ : state)
    benchmark::DoNotOptimize(identify_theta_de(r, {0.5, 5, 0.05}, {5, 50, 1}, {}).criterion);
}

void BM_ReachingCertificate_OneSide(benchmark::State& state) {
  PendulumSmcParams law;
  law.theta_hat = {1.5212, 18.6159, 0.2406};
  const LoopProblem loop = pendulum_reaching_problem(law, ReachingCertificateOptions{}, 1);
  for (auto _ : state)
    benchmark::DoNotOptimize(certify_reaching(loop, 200000, static_cast<int>(state.range(0))).result.margin);
}

}  // namespace

BENCHMARK(BM_Simulate_Ftsmc10s)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Regression)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_LeastSquares)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_DifferentialEvolution_NP90_G200)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ReachingCertificate_OneSide)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond);

BENCHMARK_MAIN();
