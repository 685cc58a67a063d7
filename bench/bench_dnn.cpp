// DNN observer benchmarks (plain chrono timing, best of 3 runs):
//  1. The observer of the ozonation experiment with its σ layer widened to 6 state-dependent neurons
//     (4 states, 6 σ and 1 φ neurons; the experiment itself uses one bias neuron) with the learning
//     law on (both layers, adaptive step sizes): observer Euler steps per second. Target ≥ 1e5 steps/s.
//  2. The closed loops of `reproduce dnn-furuta` (20 s, Ts = 1 ms) and `dnn-ozonation` (600 s,
//     Ts = 10 ms) without rows: samples per second, training and Riccati decisions excluded.
// Build: add_executable(bench_dnn bench_dnn.cpp), linked to sliver_all.
#include <chrono>
#include <cmath>
#include <cstdio>

#include "runtime/dnn_experiments.hpp"
#include "runtime/scenario.hpp"

using namespace sliver::runtime;
using Clock = std::chrono::steady_clock;

namespace {

double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

}  // namespace

int main() {
  const DnnExperiment e = ozonation_experiment(10.0);
  const DnnLoop loop = build_dnn_loop(e, nlohmann::json{{"k1", 1e-3}, {"k2", 1e-3}});
  DnnObserverParams p = loop.law->observer().params();
  Eigen::MatrixXd c(6, 4);
  c << 0, 0, 0, 0, 0, 0.5, 0, 0, 0, 0, 0.5, 0, 0, 0, 0, 0.5, 0, 0.3, 0.3, 0, 0, 0.3, 0, 0.3;
  p.nominal.sigma = SigmoidLayer::uniform(2.0, 1.0, c);
  p.nominal.W1 = Eigen::MatrixXd::Constant(4, 6, 0.01);
  const int steps = 1000000;
  double best = 1e300, checksum = 0;
  for (int run = 0; run < 3; ++run) {
    DnnObserver obs(p);
    const auto t0 = Clock::now();
    for (int i = 0; i < steps; ++i) obs.step(1.0 + 0.1 * std::sin(1e-3 * i), 1.0, 1e-3);
    best = std::min(best, seconds_since(t0));
    checksum += obs.estimate().sum();
  }
  std::printf("dnn observer (4 states, 6 + 1 neurons, learning on): %.3g steps/s (%d steps in %.3f s; checksum %.6g)\n",
              steps / best, steps, best, checksum);
  for (const auto& [plant, Ts, horizon] : {std::tuple{"furuta", 1e-3, 20.0}, std::tuple{"ozonation", 1e-2, 600.0}}) {
    double loop_best = 1e300;
    std::size_t samples = 0;
    for (int run = 0; run < 3; ++run) {
      Scenario sc = build_scenario({{"plant", plant}, {"law", {{"name", "hosm-neuro"}}}, {"Ts", Ts}, {"horizon", horizon}});
      sc.options.keep_rows = false;
      const auto t0 = Clock::now();
      const SimResult r = simulate(*sc.plant, *sc.controller, {}, sc.options);
      loop_best = std::min(loop_best, seconds_since(t0));
      samples = r.steps;
    }
    std::printf("closed loop %s: %.3g samples/s (%zu samples, 4 plant and 4 observer steps each, %.3f s)\n", plant,
                samples / loop_best, samples, loop_best);
  }
}
