// The interval SMC of paper 000: the switching amplitudes η of the three-case rule are sound (a
// brute-force check on sample points of every box finds L V < −qᵀ|x̃| whenever the rule is active),
// the "else" case gives η = 0, the closed loop beats state feedback, and the verify specs are well
// formed.
#include <catch2/catch.hpp>

#include <cfenv>
#include <random>

#include "numerics/rounding.hpp"
#include "runtime/law_ismc.hpp"
#include "runtime/linear_tools.hpp"
#include "runtime/scenario.hpp"

using namespace sliver;
using namespace sliver::runtime;
using nlohmann::json;

namespace {

struct Box {
  double alo, ahi, blo, bhi, dlo, dhi;
};

IsmcProblem random_problem(std::mt19937_64& rng, Box& box) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  IsmcProblem pr;
  box.alo = -2.0 + u(rng);
  box.ahi = box.alo + 3.0 + 2.0 * u(rng);
  box.blo = 20.0 + 10.0 * u(rng);
  box.bhi = box.blo + 30.0 + 20.0 * u(rng);
  box.dlo = -0.1 + 0.05 * u(rng);
  box.dhi = 0.1 + 0.05 * u(rng);
  const double a_nom = 0.5 * (box.alo + box.ahi), b_nom = 0.5 * (box.blo + box.bhi);
  pr.k = place_motor_feedback(a_nom, b_nom, -10.0 - 5.0 * u(rng), -20.0 - 5.0 * u(rng));
  Eigen::Matrix2d Q = Eigen::Matrix2d::Identity();
  Q(0, 0) = 50.0 + 49.0 * u(rng);
  pr.P = lyapunov_AtP_PA(motor_A(a_nom) - motor_B(b_nom) * pr.k.transpose(), Q);
  pr.q = Eigen::Vector2d(0.05 + 0.04 * u(rng), 0.05 + 0.04 * u(rng));
  pr.epsilon = 0.01;
  pr.ito_trace = Interval(0.5 * pr.P(1, 1) * 0.05 * 0.05);
  pr.x_hat = Eigen::Vector2d(3.0 * u(rng), 20.0 * u(rng));
  pr.delta_xc = Eigen::Vector2d(1e-3 * (1.5 + u(rng)), 0.05 * (1.5 + u(rng)));
  pr.xd = pr.x_hat + Eigen::Vector2d(0.3 * u(rng), 3.0 * u(rng));
  pr.xd_dot = Eigen::Vector2d(pr.xd(1), 8.0 * u(rng));
  pr.u_ff = 2.0 * u(rng);
  {
    UpwardRounding up;
    pr.A.resize(2, 2);
    pr.A << Interval(0.0), Interval(1.0), Interval(0.0), Interval(box.alo, box.ahi);
    pr.B.resize(2);
    pr.B << Interval(0.0), Interval(box.blo, box.bhi);
    pr.matched_disturbance = Interval(box.dlo, box.dhi);
  }
  return pr;
}

}  // namespace

TEST_CASE("ISMC eta is sound: brute force over the parameter box and [x]", "[ismc]") {
  std::mt19937_64 rng(2024);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  int active = 0, checked = 0;
  for (int trial = 0; trial < 400; ++trial) {
    Box box;
    const IsmcProblem pr = random_problem(rng, box);
    const IsmcAmplitudes a = ismc_amplitudes(pr);
    REQUIRE(std::fegetround() == FE_TONEAREST);
    if (!a.active()) {
      CHECK(a.u_switch == 0.0);
      continue;
    }
    ++active;
    const double us = a.u_switch;
    for (int s = 0; s < 300; ++s) {
      const double alpha = box.alo + (box.ahi - box.alo) * unit(rng);
      const double beta = box.blo + (box.bhi - box.blo) * unit(rng);
      const double delta = box.dlo + (box.dhi - box.dlo) * unit(rng);
      // Corners are the most demanding points of a box: sample them too.
      const double r1 = s % 3 == 0 ? (s % 2 ? 1.0 : -1.0) : 2.0 * unit(rng) - 1.0;
      const double r2 = s % 5 == 0 ? (s % 2 ? -1.0 : 1.0) : 2.0 * unit(rng) - 1.0;
      const Eigen::Vector2d x = pr.x_hat + Eigen::Vector2d(r1 * pr.delta_xc(0), r2 * pr.delta_xc(1));
      const Eigen::Vector2d xt = x - pr.xd;
      const double input = pr.u_ff - pr.k.dot(pr.x_hat) + delta + us;
      const Eigen::Vector2d f(x(1) - pr.xd_dot(0), alpha * x(1) + beta * input - pr.xd_dot(1));
      const double lv = xt.dot(pr.P * f) + pr.ito_trace.upper();
      const double bound = -(pr.q(0) * std::abs(xt(0)) + pr.q(1) * std::abs(xt(1)));
      ++checked;
      INFO("trial " << trial << " sample " << s << " LV " << lv << " bound " << bound);
      REQUIRE(lv < bound);
    }
  }
  CHECK(active > 100);  // the rule was exercised, not only its else case
  CHECK(checked > 30000);
}

TEST_CASE("ISMC else case: an indefinite tracking error gives eta = 0", "[ismc]") {
  std::mt19937_64 rng(7);
  Box box;
  IsmcProblem pr = random_problem(rng, box);
  pr.xd = pr.x_hat;  // [x̃] = [Δx_c] contains 0 in every component
  const IsmcAmplitudes a = ismc_amplitudes(pr);
  CHECK(!a.active());
  CHECK(a.eta.isZero());
  CHECK(a.u_switch == 0.0);
}

TEST_CASE("ISMC closed loop: better angle tracking than state feedback, less saturation than classical SMC",
          "[ismc]") {
  const Eigen::Vector2d k = place_motor_feedback(-0.8, 55.0, -15.0, -15.0);
  const json kj = {k(0), k(1)};
  auto run = [](const json& law) {
    Scenario sc = build_scenario(
        {{"plant", {{"name", "motor-rig"}}}, {"law", law}, {"Ts", 1e-3}, {"horizon", 16.0}, {"seed", 1}});
    return simulate(*sc.plant, *sc.controller, {}, sc.options).metrics;
  };
  const Metrics sf = run({{"name", "state-feedback"}, {"k", kj}});
  const Metrics ismc = run({{"name", "ismc"}, {"k", kj}, {"q", {0.1, 0.1}}, {"Q", {{100, 0}, {0, 1}}}});
  const Metrics smc = run({{"name", "classical-smc"}, {"lambda", 10}, {"eta", 9.6}});
  CHECK(ismc.rms_tracking_error < 0.5 * sf.rms_tracking_error);
  CHECK(ismc.max_abs_input <= 3.0);
  CHECK(ismc.saturated_fraction < 0.5 * smc.saturated_fraction);
  CHECK(ismc.chattering_index < smc.chattering_index);
}

TEST_CASE("verify problems of the state-feedback and ISMC loops are well formed", "[ismc]") {
  const json base = {{"plant", {{"name", "motor-rig"}}}, {"Ts", 1e-3}, {"horizon", 1.0}};
  json sf = base, ismc = base;
  sf["law"] = {{"name", "state-feedback"}, {"k", {4.0, 0.5}}, {"q", {0.1, 0.1}}};
  ismc["law"] = {{"name", "ismc"}, {"k", {4.0, 0.5}}, {"q", {0.1, 0.1}}, {"Q", {{100, 0}, {0, 1}}}};
  for (const json& j : {sf, ismc}) {
    const Scenario sc = build_scenario(j);
    REQUIRE(sc.has_certificate());
    const sliver::verify::ItoProblem p = sc.certificate().problem;
    REQUIRE(p.states.size() == 2);
    CHECK(p.drift.size() == 2);
    CHECK(p.diffusion.size() == 2);
    CHECK(p.lyapunov_matrix[0][1] == p.lyapunov_matrix[1][0]);
    CHECK(p.params[0].name == "alpha");
    CHECK(p.params[0].outer.lower() == -1.5);
    CHECK(p.params[0].outer.upper() == 4.5);
    CHECK(p.params[1].name == "beta");
    CHECK(p.params[1].outer.lower() == 30.0);
    CHECK(p.params[1].outer.upper() == 90.0);
    CHECK_NOTHROW(sliver::verify::compile_condition(p));
  }
  CHECK(!build_scenario(ismc).certificate().problem.constraints.empty());
  // The state-feedback region: the excluded box and the saturation limit |kᵀx| <= 3.
  const sliver::verify::ItoProblem s = build_scenario(sf).certificate().problem;
  CHECK(!s.exclude.empty());
  REQUIRE(s.constraints.size() == 1);
  CHECK(s.constraints[0].find("u_max") != std::string::npos);
}
