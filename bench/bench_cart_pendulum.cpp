// Paper 003 benchmarks (plain chrono timing, best of 3 runs):
//  1. The state-dependent boundary-layer law on the two-input cart pendulum: closed-loop samples per
//     second at 200 Hz with 5 RK4 steps per sample, rows not kept.
//  2. One evaluation of the law (u_L + u_NL, both inputs), ns.
//  3. The ultimate-bound certificate at Q2 ≥ 0.05 (proved) and 0.025 (refuted) on one core.
#include <chrono>
#include <cstdio>
#include <nlohmann/json.hpp>

#include "runtime/cart_certificates.hpp"
#include "runtime/certificate.hpp"
#include "runtime/scenario.hpp"

using namespace sliver;
using namespace sliver::runtime;
using Clock = std::chrono::steady_clock;

namespace {

double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

}  // namespace

int main() {
  const nlohmann::json scenario = nlohmann::json::parse(R"({
    "plant": {"name": "cart-pendulum"}, "law": {"name": "boundary-layer-smc"},
    "Ts": 0.005, "substeps": 5, "horizon": 200})");
  double best = 1e300;
  std::size_t steps = 0;
  for (int i = 0; i < 3; ++i) {
    Scenario sc = build_scenario(scenario);
    sc.options.keep_rows = false;
    const auto t0 = Clock::now();
    const SimResult r = simulate(*sc.plant, *sc.controller, {}, sc.options);
    best = std::min(best, seconds_since(t0));
    steps = r.steps;
  }
  std::printf("boundary-layer-smc cart pendulum: %zu samples in %.4f s = %.0f samples/s\n", steps, best,
              static_cast<double>(steps) / best);

  Eigen::Matrix2d omega_star;
  omega_star << -3.4, -3.4, 4.0, -4.0;
  const plants::CartPendulumParams plant;
  const BoundaryLayerDesign d =
      make_boundary_layer_design(plant, Eigen::Vector2d(-0.6, -0.6).asDiagonal(), omega_star, 0.1);
  plants::SymbolTable<double> sym;
  const auto n = boundary_layer_numbers(d, BoundaryLayerGains{}, sym);
  const int evals = 1000000;
  double sink = 0, law_best = 1e300;
  for (int rep = 0; rep < 3; ++rep) {
    const auto t0 = Clock::now();
    for (int i = 0; i < evals; ++i) {
      const double e = 1e-6 * i;
      const std::array<double, 2> s1{0.1 + e, -0.2}, phi{0.36, 0.28 - e};
      const auto ul = boundary_layer_linear(n, s1, phi);
      const auto un = boundary_layer_nonlinear(n, s1, phi);
      sink += ul[0] + un[0] + ul[1] + un[1];
    }
    law_best = std::min(law_best, seconds_since(t0));
  }
  std::printf("law evaluation: %.1f ns (checksum %.6g)\n", 1e9 * law_best / evals, sink);

  CertificateOptions o;
  o.max_boxes = 400000;
  o.threads = 1;
  for (const double level : {0.05, 0.025}) {
    const auto t0 = Clock::now();
    const Certificate c = certify_loop(ultimate_bound_problem(plant, d, BoundaryLayerGains{}, level, {}), o);
    std::printf("ultimate bound Q2 >= %g, one core: %.3f s, %s\n", level, seconds_since(t0), verdict_text(c).c_str());
  }
  return 0;
}
