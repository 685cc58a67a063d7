// The sampled-data simulator (runtime/simulator.hpp): integration accuracy, Itô noise statistics,
// reproducibility by seed, saturation, divergence handling, metrics, observers, scenario validation.
#include <catch2/catch.hpp>

#include <cfenv>
#include <cmath>

#include <oneapi/tbb/global_control.h>
#include <oneapi/tbb/task_arena.h>

#include "runtime/monte_carlo.hpp"
#include "runtime/observer_ismo.hpp"
#include "runtime/observer_least_squares.hpp"
#include "runtime/output.hpp"
#include "runtime/plant_adapters.hpp"
#include "runtime/scenario.hpp"

using namespace sliver::runtime;
using nlohmann::json;

namespace {

SimResult run_json(const json& j, Scenario* keep = nullptr) {
  Scenario sc = build_scenario(j);
  SimResult r = simulate(*sc.plant, *sc.controller, sc.monitor_pointers(), sc.options);
  if (keep) *keep = std::move(sc);
  return r;
}

json decay(double p, const std::string& integrator = "rk4") {
  return {{"plant", {{"name", "ito-scalar"}, {"p", p}, {"x0", 1.0}}}, {"law", "none"}, {"Ts", 0.01},
          {"horizon", 2.0}, {"integrator", integrator}, {"substeps", 2}};
}

json motor(const json& law, double horizon = 16.0) {
  return {{"plant", {{"name", "motor-rig"}}}, {"law", law}, {"Ts", 1e-3}, {"horizon", horizon}, {"seed", 3}};
}

const json kSf = {{"name", "state-feedback"}, {"k", {4.0909090909090908, 0.53090909090909089}}};

}  // namespace

TEST_CASE("deterministic drift is integrated accurately by RK4 and by dopri5", "[runtime]") {
  for (const char* method : {"rk4", "dopri5"}) {
    const SimResult r = run_json(decay(0.0, method));
    REQUIRE(r.steps == 200);
    CHECK(r.final_state[0] == Approx(std::exp(-2.0)).epsilon(1e-8));
    // RMS of x = e^{-t} sampled at t_k: sqrt(mean(e^{-2 t_k})).
    double s = 0;
    for (int k = 0; k < 200; ++k) s += std::exp(-2.0 * 0.01 * k);
    CHECK(r.metrics.rms_tracking_error == Approx(std::sqrt(s / 200)).epsilon(1e-8));
    CHECK(r.metrics.control_energy == 0.0);
    CHECK(r.metrics.chattering_index == 0.0);
  }
}

TEST_CASE("same seed gives identical runs, another seed a different one", "[runtime]") {
  const json j = motor(kSf, 2.0);
  const SimResult a = run_json(j), b = run_json(j);
  CHECK(csv_text(a) == csv_text(b));
  json other = j;
  other["seed"] = 4;
  CHECK(csv_text(run_json(other)) != csv_text(a));
}

TEST_CASE("Itô noise: E[x^2] of dx = -x dt + p x dw grows like exp((p^2 - 2) t)", "[runtime]") {
  for (double p : {0.8, 1.8}) {
    ItoScalarPlant plant(sliver::plants::ItoScalarParams{p, 1.0});
    SimOptions o;
    o.sample_time = 1e-3;
    o.horizon = 0.3;
    o.substeps = 1;
    const auto r = monte_carlo_mean_square(plant, [] { return std::make_unique<ZeroController>(); }, o, 20000);
    const double rate = mean_square_growth_rate(r, 0.0, 0.3);
    CHECK(std::abs(rate - (p * p - 2.0)) < 0.2);
    CHECK((rate < 0) == (p * p < 2.0));
  }
}

TEST_CASE("Monte Carlo does not depend on the number of threads (fixed blocks)", "[runtime]") {
  ItoScalarPlant plant(sliver::plants::ItoScalarParams{1.3, 1.0});
  SimOptions o;
  o.sample_time = 1e-2;
  o.horizon = 0.1;
  o.substeps = 1;
  // One worker thread, then four (an explicit arena, so even a one-core machine runs four threads).
  auto run_with = [&](int threads) {
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism, static_cast<std::size_t>(threads));
    tbb::task_arena arena(threads);
    MeanSquareResult r;
    arena.execute([&] {
      CHECK(tbb::this_task_arena::max_concurrency() == threads);
      r = monte_carlo_mean_square(plant, [] { return std::make_unique<ZeroController>(); }, o, 1000);
    });
    return r;
  };
  const MeanSquareResult a = run_with(1);
  const MeanSquareResult b = run_with(4);
  REQUIRE(a.paths == 1000);
  CHECK(a.mean_square == b.mean_square);
  CHECK(a.std_error == b.std_error);
}

TEST_CASE("input saturation bounds the applied torque", "[runtime]") {
  const SimResult r = run_json(motor({{"name", "classical-smc"}, {"lambda", 10}, {"eta", 50}}, 2.0));
  CHECK(r.metrics.max_abs_command > 3.0);
  CHECK(r.metrics.max_abs_input <= 3.0);
  CHECK(r.metrics.saturated_fraction > 0.5);
}

TEST_CASE("a diverging run stops with a message and keeps its rows", "[runtime]") {
  json j = motor({{"name", "state-feedback"}, {"k", {-5.0, -1.0}}}, 100.0);
  j["divergence_bound"] = 1e4;
  j["saturation"] = {-1e9, 1e9};
  const SimResult r = run_json(j);
  CHECK(r.diverged);
  CHECK(r.divergence_message.find("divergence bound") != std::string::npos);
  CHECK(r.final_time < 100.0);
  CHECK(r.row_count() > 0);
}

TEST_CASE("state feedback tracks the driving cycle and the rounding mode is restored", "[runtime]") {
  const SimResult r = run_json(motor(kSf));
  CHECK(!r.diverged);
  CHECK(r.metrics.rms_tracking_error < 0.05);  // rad, against a 20 rad/s cycle
  REQUIRE(!r.metrics.estimation.empty());
  CHECK(r.metrics.estimation[0].rms[0] < 1e-3);  // extended-state observer, angle
  CHECK(std::fegetround() == FE_TONEAREST);
}

TEST_CASE("ISMO and least squares: bounded estimation errors, ISMO better, estimates in the box", "[runtime]") {
  json j = motor(kSf, 24.0);
  j["monitors"] = {{{"name", "ismo"}}, {{"name", "least-squares"}}};
  Scenario sc;
  const SimResult r = run_json(j, &sc);
  const EstimationError *ismo = nullptr, *lsq = nullptr;
  for (const auto& e : r.metrics.estimation) {
    if (e.monitor == "ismo") ismo = &e;
    if (e.monitor == "lsq") lsq = &e;
  }
  REQUIRE(ismo);
  REQUIRE(lsq);
  CHECK(ismo->rms[0] < lsq->rms[0]);
  CHECK(ismo->rms[1] < lsq->rms[1]);
  CHECK(ismo->rms[0] < 2e-3);
  const auto* m = dynamic_cast<IsmoMonitor*>(sc.monitors[0].get());
  const auto* l = dynamic_cast<LeastSquaresMonitor*>(sc.monitors[1].get());
  CHECK(m->alpha_hat() >= -1.5);
  CHECK(m->alpha_hat() <= 4.5);
  CHECK(m->beta_hat() >= 30.0);
  CHECK(m->beta_hat() <= 90.0);
  // The batch least squares adapts once per cycle and lands near the truth (α, β) = (−1, 50).
  CHECK(l->updates() == 3);
  CHECK(l->alpha_hat() == Approx(-1.0).margin(0.15));
  CHECK(l->beta_hat() == Approx(50.0).epsilon(0.03));
}

TEST_CASE("scenario validation names the problem", "[runtime]") {
  auto message = [](const json& j) {
    try {
      build_scenario(j);
    } catch (const ScenarioError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  const json good = motor(kSf, 1.0);
  REQUIRE(message(good).empty());
  json j = good;
  j["law"] = "warp-drive";
  CHECK(message(j).find("unknown law") != std::string::npos);
  j = good;
  j["plant"] = "teapot";
  CHECK(message(j).find("unknown plant") != std::string::npos);
  j = good;
  j["law"] = {{"name", "ismc"}, {"q", {0.1, 0.1}}};
  CHECK(message(j).find("missing \"k\"") != std::string::npos);
  j = good;
  j["Ts"] = 0.0;
  CHECK(message(j).find("Ts") != std::string::npos);
  j = good;
  j["Ts"] = -1e-3;
  CHECK(!message(j).empty());
  j = good;
  j["horizon"] = std::numeric_limits<double>::infinity();
  CHECK(message(j).find("not finite") != std::string::npos);
  j = good;
  j["law"]["k"] = {1.0, "two"};
  CHECK(message(j).find("must be a number") != std::string::npos);
  j = good;
  j["law"]["kp"] = 1.0;
  CHECK(message(j).find("unknown key") != std::string::npos);
  j = good;
  j["law"] = {{"name", "plestan-2"}, {"K0", 1}, {"Kbar", 1}, {"mu", 0.1}};
  CHECK(message(j).find("needs plant") != std::string::npos);
}
