// The paper-002 pendulum: model in Θ against the physical formula, the TSM / FTSM / SMC-DD formulas
// against hand-computed values, the singularity floor, the settling-time formulas, the integral
// chain differentiator's poles and derivative estimate, and the scenario entries.
#include <catch2/catch.hpp>
#include <cmath>

#include "plants/inverted_pendulum.hpp"
#include "runtime/integral_chain_differentiator.hpp"
#include "runtime/law_pendulum_smc.hpp"
#include "runtime/scenario.hpp"
#include "runtime/terminal_smc.hpp"

namespace plants = sliver::plants;
using namespace sliver::runtime;

TEST_CASE("pendulum model in theta equals the physical formula") {
  const plants::PendulumParams p;
  const auto theta = plants::pendulum_theta(p);
  CHECK(theta[0] == Approx(1.52));
  CHECK(theta[1] == Approx(18.62));
  CHECK(theta[2] == Approx(0.24));
  // Hand-computed from f, g in mc, m, l at x = (0.3, 0.5).
  const auto m = plants::pendulum_model(theta, 0.3, 0.5);
  CHECK(m.f == Approx(4.2166155210736065).epsilon(1e-12));
  CHECK(m.g == Approx(0.7343321010467472).epsilon(1e-12));
  const auto back = plants::pendulum_params_from_theta({1.5191, 18.6116, 0.2414});
  CHECK(back.cart_mass == Approx(1.4968).margin(1e-4));
  CHECK(back.pole_mass == Approx(0.4024).margin(1e-4));
  CHECK(back.half_length == Approx(0.5999).margin(1e-4));
}

TEST_CASE("FTSM surface and command (26) against hand-computed values") {
  PendulumSmcParams lp;  // p 9, q 7, alpha 0.5, beta 2, L_d 0.3, delta 3
  const auto c = lp.constants();
  CHECK(terminal_sliding_variable(c, 0.5, 0.0) == Approx(1.4165290395761165).epsilon(1e-13));
  const double s = terminal_sliding_variable(c, 0.2, -0.3);
  CHECK(s == Approx(0.37198765932349154).epsilon(1e-13));
  CHECK(terminal_smc_command(c, 1.0, 0.5, -0.1, 0.2, -0.3, s) == Approx(-7.165362128245187).epsilon(1e-13));
  // The signed power is odd: σ(−e1, −e2) = −σ(e1, e2).
  CHECK(terminal_sliding_variable(c, -0.2, 0.3) == Approx(-s).epsilon(1e-14));
}

TEST_CASE("TSM has no alpha term and SMC-DD no terminal term") {
  PendulumSmcParams lp;
  lp.law = "tsm";
  const auto t = lp.constants();
  CHECK(t.alpha == 0.0);
  CHECK(terminal_sliding_variable(t, 0.5, 0.0) == Approx(2 * std::pow(0.5, 7.0 / 9.0)));
  lp.law = "smc-dd";
  const auto l = lp.constants();
  CHECK(l.beta == 0.0);
  CHECK(terminal_sliding_variable(l, 0.2, -0.3) == Approx(-0.2));
  // u = (−f + ÿ_d − α e2 − K sign σ)/g with σ < 0: (−1 − 0.1 + 0.15 + 3.3)/0.5.
  CHECK(terminal_smc_command(l, 1.0, 0.5, -0.1, 0.2, -0.3, -0.2) == Approx(4.7));
  lp.law = "sliding";
  CHECK_THROWS(lp.constants());
}

TEST_CASE("the singular factor |e1|^(q/p - 1) is floored at epsilon") {
  PendulumSmcParams lp;
  const auto c = lp.constants();
  CHECK(terminal_derivative_factor(c, 0.0) == Approx(4.641588833612778).epsilon(1e-12));  // 1e-3^(-2/9)
  CHECK(terminal_derivative_factor(c, -1e-6) == terminal_derivative_factor(c, 0.0));
  CHECK(terminal_derivative_factor(c, 0.5) == Approx(std::pow(0.5, -2.0 / 9.0)));
  const double u = terminal_smc_command(c, 0.0, 1.0, 0.0, 0.0, 1.0, 1.0);
  CHECK(std::isfinite(u));
}

TEST_CASE("settling-time formulas (8) and (32) at e1(0) = 0.5") {
  CHECK(tsm_settling_time(9, 7, 2, 0.5) == Approx(1.929).margin(5e-4));
  CHECK(ftsm_settling_time(9, 7, 0.5, 2, 0.5) == Approx(1.748).margin(5e-4));
  CHECK(ftsm_settling_time(9, 7, 0.5, 2, 0.5) < tsm_settling_time(9, 7, 2, 0.5));
}

TEST_CASE("ICD poles are -1398 and -51 +- 67j rad/s") {
  const auto poles = IntegralChainDifferentiator::poles(IcdParams{});
  CHECK(poles[0].real() == Approx(-1398).margin(1));
  CHECK(std::abs(poles[0].imag()) < 1e-6);
  CHECK(poles[1].real() == Approx(-51).margin(1));
  CHECK(poles[1].imag() == Approx(-67).margin(1));
  CHECK(poles[2].imag() == Approx(67).margin(1));
  // Product of the roots = −γ1/ω³.
  const auto prod = poles[0] * poles[1] * poles[2];
  CHECK(prod.real() == Approx(-1e7).epsilon(1e-9));
}

TEST_CASE("ICD estimates the derivatives of a sine (lag gamma2 omega / gamma1 = 15 ms)") {
  IntegralChainDifferentiator icd(IcdParams{}, {0.0, 0.1, 0.0});
  const double ts = 1e-3;
  double worst_rate = 0, worst_delayed = 0;
  for (int k = 0; k < 4000; ++k) {
    const double t = k * ts;
    if (t > 1.0) {
      worst_rate = std::max(worst_rate, std::abs(icd.estimate()[1] - 0.1 * std::cos(t)));
      worst_delayed = std::max(worst_delayed, std::abs(icd.estimate()[1] - 0.1 * std::cos(t - 0.015 - ts / 2)));
    }
    icd.advance(0.1 * std::sin(t), ts);
  }
  CHECK(worst_rate < 3e-3);       // the lag costs about 0.1 · 0.0155 rad/s
  CHECK(worst_rate > 1e-3);       // and it is there
  CHECK(worst_delayed < 2e-4);    // the delayed derivative is matched closely
}

TEST_CASE("pendulum scenario entries") {
  const auto sc = build_scenario(parse_scenario_text(
      R"({"plant": {"name": "inverted-pendulum", "x0": [0.5, 0]}, "law": {"name": "ftsm", "differentiator": false},
          "Ts": 0.001, "horizon": 3})"));
  auto result = simulate(*sc.plant, *sc.controller, {}, sc.options);
  REQUIRE(!result.diverged);
  CHECK(std::abs(result.final_state[0] - 0.1 * std::sin(3.0)) < 2e-3);
  CHECK(result.metrics.reaching_time < 1.0);
  CHECK_THROWS_AS(build_scenario(parse_scenario_text(
                      R"({"plant": "inverted-pendulum", "law": {"name": "ftsm", "p": 8}, "Ts": 0.001, "horizon": 1})")),
                  ScenarioError);
  CHECK_THROWS_AS(build_scenario(parse_scenario_text(
                      R"({"plant": {"name": "inverted-pendulum", "mass": 1}, "law": "ftsm", "Ts": 0.001, "horizon": 1})")),
                  ScenarioError);
  CHECK_THROWS_AS(build_scenario(parse_scenario_text(R"({"plant": "motor-rig", "law": "tsm", "Ts": 0.001, "horizon": 1})")),
                  ScenarioError);
  CHECK_THROWS_AS(build_scenario(parse_scenario_text(
                      R"({"plant": "inverted-pendulum", "law": {"name": "smc-dd", "beta": 2}, "Ts": 0.001, "horizon": 1})")),
                  ScenarioError);
}
