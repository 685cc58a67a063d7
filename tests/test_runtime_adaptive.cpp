// Adaptive-gain SMC of paper 004: the gain laws' update rules, Algorithm 2 keeping |σ| within δ after
// convergence, K following |Ψ| without large over-estimation, Huang's gain growing forever, and the
// electropneumatic loop staying inside its voltage range while tracking.
#include <catch2/catch.hpp>

#include <cmath>

#include "plants/adaptive_tutorial.hpp"
#include "runtime/adaptive_smc.hpp"
#include "runtime/scenario.hpp"

using namespace sliver::runtime;
using nlohmann::json;

namespace {

struct Trace {
  double reach = -1, max_sigma_after = 0, max_eps = 0, int_k = 0, int_psi = 0, k_min_after = 1e300;
  double k_first = -1, k_last = 0;
  bool k_monotone = true;
};

Trace run_tutorial(const json& law, double horizon) {
  Scenario sc = build_scenario({{"plant", "adaptive-tutorial"}, {"law", law}, {"Ts", 1e-4}, {"horizon", horizon},
                                {"substeps", 1}, {"seed", 1}});
  sc.options.keep_rows = false;
  auto* c = dynamic_cast<AdaptiveSmcController*>(sc.controller.get());
  const sliver::plants::AdaptiveTutorialParams tp;
  Trace tr;
  double k_prev = -1;
  sc.options.on_sample = [&](double t, const double*, double) {
    const double s = std::abs(c->sliding_variable()), k = c->gain();
    if (k_prev >= 0 && k < k_prev) tr.k_monotone = false;
    k_prev = k;
    if (tr.reach < 0 && s <= c->epsilon()) tr.reach = t;
    if (tr.reach < 0) return;
    if (tr.k_first < 0) tr.k_first = k;
    tr.k_last = k;
    if (t > tr.reach + 1.0) {
      tr.max_sigma_after = std::max(tr.max_sigma_after, s);
      tr.max_eps = std::max(tr.max_eps, c->epsilon());
      tr.k_min_after = std::min(tr.k_min_after, k);
    }
    if (t >= 10.0) {
      tr.int_k += k * 1e-4;
      tr.int_psi += std::abs(sliver::plants::tutorial_psi(tp, t)) * 1e-4;
    }
  };
  const SimResult r = simulate(*sc.plant, *sc.controller, {}, sc.options);
  REQUIRE(!r.diverged);
  return tr;
}

}  // namespace

TEST_CASE("gain laws follow their update rules", "[adaptive]") {
  PlestanAlgorithm2Gain g2(1.0, 100.0, 0.5);
  g2.update(2.0, 1.0, 0.01);  // |σ| > ε: K grows by Te K̄ |σ|
  CHECK(g2.gain() == Approx(3.0));
  g2.update(0.5, 1.0, 0.01);  // |σ| < ε: K decreases by Te K̄ |σ|
  CHECK(g2.gain() == Approx(2.5));
  PlestanAlgorithm2Gain low(0.2, 100.0, 0.5);
  low.update(0.0, 1.0, 0.01);  // K ≤ μ: K̇ = μ
  CHECK(low.gain() == Approx(0.205));
  HuangGain h(1.0, 10.0);
  h.update(-0.5, 0.0, 0.1);
  CHECK(h.gain() == Approx(1.5));
  PlestanAlgorithm1Gain g1(5.0, 100.0, 1.0, 0.1);
  g1.update(1.0, 0.1, 0.01);  // reaching: K̇ = K̄1|σ|, τ moves towards sign σ
  CHECK(g1.gain() == Approx(6.0));
  CHECK(g1.filter_state() == Approx(0.1));
  g1.update(0.05, 0.1, 0.01);  // |σ| ≤ ε: K = K(t*)|τ| + K̄3 with K(t*) = 6
  CHECK(g1.sliding());
  CHECK(g1.gain() == Approx(6.0 * 0.19 + 1.0));
  LeeUtkinGain lu(50.0, 1.0, 0.1);
  lu.update(1.0, 0.0, 0.01);
  CHECK(lu.gain() == Approx(50.0 * 0.1 + 1.0));
}

TEST_CASE("Algorithm 2 keeps |sigma| within delta after convergence and K follows |Psi|", "[adaptive]") {
  const double k_bar = 1000.0;
  const Trace tr = run_tutorial({{"name", "plestan-2"}, {"K0", 10}, {"Kbar", k_bar}, {"mu", 0.1}}, 40.0);
  REQUIRE(tr.reach >= 0);
  CHECK(tr.reach < 1.0);
  const double psi_m = sliver::plants::AdaptiveTutorialParams{}.psi_bound();
  const double delta = std::sqrt(tr.max_eps * tr.max_eps + psi_m * psi_m / k_bar);
  CHECK(tr.max_sigma_after <= delta);
  CHECK(tr.max_sigma_after < 0.2);  // in fact far inside δ ≈ 9.5
  const double ratio = tr.int_k / tr.int_psi;
  CHECK(ratio > 0.95);  // K must dominate |Ψ| on average to keep sliding
  CHECK(ratio < 1.3);   // and does not over-estimate it much
}

TEST_CASE("Algorithm 1 reaches sliding and adapts its gain down", "[adaptive]") {
  const Trace tr =
      run_tutorial({{"name", "plestan-1"}, {"K0", 10}, {"Kbar1", 1000}, {"Kbar3", 1}, {"Tf", 0.1}}, 40.0);
  REQUIRE(tr.reach >= 0);
  CHECK(tr.int_k / tr.int_psi < 2.0);
  CHECK(tr.k_min_after < 0.8 * sliver::plants::AdaptiveTutorialParams{}.psi_bound());
}

TEST_CASE("Huang's gain never decreases and keeps growing in discrete-time sliding", "[adaptive]") {
  const Trace tr = run_tutorial({{"name", "huang"}, {"K0", 10}, {"Kbar", 1000}}, 40.0);
  CHECK(tr.k_monotone);
  CHECK(tr.k_last > 1.5 * tr.k_first);
  const Trace p2 = run_tutorial({{"name", "plestan-2"}, {"K0", 10}, {"Kbar", 1000}, {"mu", 0.1}}, 40.0);
  CHECK(tr.k_last > p2.k_last);
}

TEST_CASE("electropneumatic actuator: both algorithms track within the voltage range", "[adaptive]") {
  for (const json& law : {json{{"name", "plestan-1"}, {"K0", 1}, {"Kbar1", 50}, {"Kbar3", 1}, {"Tf", 0.1}},
                          json{{"name", "plestan-2"}, {"K0", 1}, {"Kbar", 250}, {"mu", 0.1}}}) {
    Scenario sc = build_scenario({{"plant", "electropneumatic"}, {"law", law}, {"Ts", 1e-3}, {"horizon", 2.0},
                                  {"substeps", 20}});
    const SimResult r = simulate(*sc.plant, *sc.controller, {}, sc.options);
    REQUIRE(!r.diverged);
    CHECK(r.metrics.max_abs_input <= 10.0);
    CHECK(r.metrics.rms_tracking_error < 2e-3);  // m, on a ±0.2 m trajectory
    CHECK(r.metrics.reaching_time < 0.5);
  }
}
