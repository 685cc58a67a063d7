// Runtime benchmarks (plain chrono timing, best of 3 runs):
//  1. ISMC on the motor rig: closed-loop samples per second, interval η every sample, including the
//     plant integration (RK4, 4 substeps) and the observer. Target ≥ 1e5 steps/s.
//  2. The 004 tutorial with Plestan Algorithm 2 at Te = 1e−4 over 300 s (3·10^6 samples), rows not
//     kept. Target < 5 s.
//  3. The interval η computation alone (µs per evaluation).
//  4. The loop certificates of ismc-motor on one core (verifier in process): state feedback with the
//     robust P (proved), and the ISMC certificate over the whole ê × t box, median of 3 runs: the strip
//     branch and bound and the paving that measures the region R (seconds, verdict, fractions).
// Build: add_executable(bench_runtime bench_runtime.cpp), linked to sliver_all.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <vector>

#include "runtime/certificate.hpp"
#include "runtime/ismc_region.hpp"
#include "runtime/law_ismc.hpp"
#include "runtime/reproduce.hpp"
#include "runtime/scenario.hpp"

using namespace sliver::runtime;
using Clock = std::chrono::steady_clock;

namespace {

double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

double run_once(const nlohmann::json& scenario, std::size_t& steps) {
  Scenario sc = build_scenario(scenario);
  sc.options.keep_rows = false;
  const auto t0 = Clock::now();
  const SimResult r = simulate(*sc.plant, *sc.controller, sc.monitor_pointers(), sc.options);
  const double s = seconds_since(t0);
  steps = r.steps;
  return s;
}

double best_of(const nlohmann::json& scenario, int runs, std::size_t& steps) {
  double best = 1e300;
  for (int i = 0; i < runs; ++i) best = std::min(best, run_once(scenario, steps));
  return best;
}

}  // namespace

int main() {
  const nlohmann::json ismc = nlohmann::json::parse(R"({
    "plant": {"name": "motor-rig"},
    "law": {"name": "ismc", "k": [4.0909090909090908, 0.53090909090909089], "q": [0.1, 0.1],
            "Q": [[100, 0], [0, 1]]},
    "Ts": 0.001, "horizon": 40, "seed": 1})");
  const nlohmann::json tutorial = nlohmann::json::parse(R"({
    "plant": {"name": "adaptive-tutorial"},
    "law": {"name": "plestan-2", "K0": 10, "Kbar": 1000, "mu": 0.1},
    "Ts": 0.0001, "horizon": 300, "substeps": 1, "seed": 1})");
  std::size_t steps = 0;
  const double t_ismc = best_of(ismc, 3, steps);
  std::printf("ismc motor rig: %zu samples in %.3f s = %.0f closed-loop steps/s (target >= 1e5)\n", steps, t_ismc,
              static_cast<double>(steps) / t_ismc);
  const double t_tut = best_of(tutorial, 3, steps);
  std::printf("004 tutorial, Algorithm 2, Te = 1e-4, 300 s: %zu samples in %.3f s (target < 5 s)\n", steps, t_tut);

  // The interval η computation alone.
  Scenario sc = build_scenario(ismc);
  auto* law = dynamic_cast<IsmcLaw*>(sc.controller.get());
  const IsmcProblem pr = law->problem_at(3.0, Eigen::Vector2d(10.0, 18.0));
  const int reps = 200000;
  double sink = 0;
  const auto t0 = Clock::now();
  for (int i = 0; i < reps; ++i) sink += ismc_amplitudes(pr).u_switch;
  const double t_eta = seconds_since(t0);
  std::printf("interval eta (three-case rule, n = 2): %.3f us per evaluation (checksum %g)\n", 1e6 * t_eta / reps, sink);

  nlohmann::json sf = ismc;
  sf["law"] = {{"name", "state-feedback"}, {"k", ismc["law"]["k"]}, {"q", ismc["law"]["q"]}};
  {
    const Scenario s = build_scenario(sf);
    const auto t1 = Clock::now();
    const Certificate c = certify_loop(s.certificate(), {200000, 1, {}});
    std::printf("certificate state-feedback on one core: %.2f s, %s\n", seconds_since(t1), verdict_text(c).c_str());
  }
  // The ISMC certificate of `reproduce ismc-motor` over the whole ê × t box, median of 3 runs: the strip
  // branch and bound, and the paving that measures the region R (the law's rule on endpoint enclosures).
  const Scenario rs = build_scenario(ismc_motor_scenario());
  const auto& rlaw = dynamic_cast<const IsmcLaw&>(*rs.controller);
  std::vector<double> strip_s, paving_s;
  for (int run = 0; run < 3; ++run) {
    LoopProblem strip = rs.certificate();
    strip.region = nullptr;
    const auto t1 = Clock::now();
    const Certificate c = certify_loop(strip, {200000, 1, {}});
    strip_s.push_back(seconds_since(t1));
    const auto t2 = Clock::now();
    const IsmcRegion region = pave_ismc_region(rlaw.design(), rlaw.params(), IsmcRegionOptions{});
    paving_s.push_back(seconds_since(t2));
    if (run == 0)
      std::printf("ISMC strip: %s; paving: %zu boxes, R in [%.4f, %.4f], saturated %.4f\n", verdict_text(c).c_str(),
                  region.boxes, region.in_region_lower(), region.in_region_upper(), region.saturated);
  }
  std::sort(strip_s.begin(), strip_s.end());
  std::sort(paving_s.begin(), paving_s.end());
  std::printf("ISMC certificate on one core (median of 3): %.2f s = strip branch and bound %.2f s + region paving %.2f s "
              "(goal < 60 s)\n",
              strip_s[1] + paving_s[1], strip_s[1], paving_s[1]);
  return 0;
}
