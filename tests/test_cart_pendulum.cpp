// The two-input cart pendulum of paper 003 and its boundary-layer laws: the plant against accelerations
// computed by hand, the linearisation against a finite-difference Jacobian, u_L / u_NL against hand
// values, the scenario wiring of the second input, and the ultimate-bound certificate refuted for a
// level that is too small.
#include <catch2/catch.hpp>
#include <cmath>
#include <numbers>

#include "plants/cart_pendulum.hpp"
#include "runtime/cart_certificates.hpp"
#include "runtime/cart_pendulum_plant.hpp"
#include "runtime/certificate.hpp"
#include "runtime/law_boundary_layer_smc.hpp"
#include "runtime/scenario.hpp"

using namespace sliver;
using namespace sliver::runtime;
using Catch::Detail::Approx;

namespace {

BoundaryLayerDesign paper_design() {
  Eigen::Matrix2d omega_star;
  omega_star << -3.4, -3.4, 4.0, -4.0;
  return make_boundary_layer_design(plants::CartPendulumParams{}, Eigen::Vector2d(-0.6, -0.6).asDiagonal(), omega_star,
                                    0.1);
}

std::array<double, 2> accelerations(const plants::CartPendulumParams& p, double theta, double rate, double u1,
                                    double u2, double w) {
  plants::SymbolTable<double> sym;
  return plants::cart_pendulum_accelerations(plants::cart_pendulum_numbers(p, sym), theta, rate, {u1, u2}, w);
}

}  // namespace

TEST_CASE("cart pendulum: accelerations solve the two equations of motion", "[cart-pendulum]") {
  const plants::CartPendulumParams p;
  const double th = 0.3, rate = 2.0, u1 = 0.5, u2 = -0.2, w = 0.5;
  const auto a = accelerations(p, th, rate, u1, u2, w);
  // Hand solve of the 2 × 2 mass-matrix system (Cramer's rule) at this point.
  CHECK(a[0] == Approx(1.5304045096577994).epsilon(1e-12));
  CHECK(a[1] == Approx(3.6080824213321896).epsilon(1e-12));
  const double M = p.cart_mass, m = p.pendulum_mass, l = p.length, g = p.gravity;
  const double d1 = 0.3 * w, d2 = 0.3 * std::cos(th) * w;
  CHECK((M + m) * a[0] + m * l * (a[1] * std::cos(th) - rate * rate * std::sin(th)) == Approx(u1 + d1).epsilon(1e-12));
  CHECK(m * (a[0] * std::cos(th) + l * a[1] - g * std::sin(th)) == Approx(u2 + d2).epsilon(1e-12));
  // The time-domain drift uses w = sin 2t.
  const double x[4] = {0.0, th, 0.0, rate};
  const double t = 0.7;
  const auto f = plants::cart_pendulum_drift(p, x, {u1, u2}, t);
  const auto b = accelerations(p, th, rate, u1, u2, std::sin(2 * t));
  CHECK(f[0] == 0.0);
  CHECK(f[1] == rate);
  CHECK(f[2] == b[0]);
  CHECK(f[3] == b[1]);
}

TEST_CASE("cart pendulum: the linearisation matches a finite-difference Jacobian at the origin", "[cart-pendulum]") {
  const plants::CartPendulumParams p;
  const auto lin = plants::cart_pendulum_linear(p);
  const double h = 1e-6;
  // Columns: θ (gravity block), u1, u2 (input matrix); ∂/∂θ̇ is 0 at the origin.
  auto diff = [&](int which) {
    double v[4] = {0, 0, 0, 0};  // θ, θ̇, u1, u2
    v[which] = h;
    const auto up = accelerations(p, v[0], v[1], v[2], v[3], 0.0);
    v[which] = -h;
    const auto dn = accelerations(p, v[0], v[1], v[2], v[3], 0.0);
    return Eigen::Vector2d((up[0] - dn[0]) / (2 * h), (up[1] - dn[1]) / (2 * h));
  };
  const Eigen::Vector2d d_theta = diff(0), d_rate = diff(1), d_u1 = diff(2), d_u2 = diff(3);
  for (int i = 0; i < 2; ++i) {
    CHECK(lin.A_g(i, 0) == 0.0);
    CHECK(d_theta(i) == Approx(lin.A_g(i, 1)).epsilon(1e-6));
    CHECK(d_rate(i) == Approx(0.0).margin(1e-6));
    CHECK(d_u1(i) == Approx(lin.B2(i, 0)).epsilon(1e-6));
    CHECK(d_u2(i) == Approx(lin.B2(i, 1)).epsilon(1e-6));
  }
  // The paper's printed linear model: ÿ = (u1 − u2)/M − m g θ/M.
  CHECK(lin.A_g(0, 1) == Approx(-p.pendulum_mass * p.gravity / p.cart_mass));
  CHECK(lin.B2(0, 0) == Approx(1 / p.cart_mass));
}

TEST_CASE("boundary-layer design: H1, H2 solve their Lyapunov equations", "[cart-pendulum]") {
  const auto d = paper_design();
  // Σ = −0.6 I: H1 = I / 1.2; Ω* = [[−3.4, −3.4], [4, −4]]: H2 = diag(1/6.8, 1/8) (by hand).
  CHECK(d.H1(0, 0) == Approx(1 / 1.2).epsilon(1e-12));
  CHECK(d.H1(0, 1) == Approx(0.0).margin(1e-14));
  CHECK(d.H2(0, 0) == Approx(1 / 6.8).epsilon(1e-12));
  CHECK(d.H2(1, 1) == Approx(1 / 8.0).epsilon(1e-12));
  CHECK(d.H2(0, 1) == Approx(0.0).margin(1e-14));
  CHECK(d.sqrt_lambda_min_H2 == Approx(std::sqrt(1 / 8.0)).epsilon(1e-12));
  CHECK(d.Omega(0, 0) == 0.6);
  CHECK(ultimate_bound_radius(d, 0.05) >= std::sqrt(2 * 0.05 * 8));
  CHECK(ultimate_bound_radius(d, 0.05) == Approx(std::sqrt(0.8)).epsilon(1e-12));
}

TEST_CASE("boundary-layer laws: u_L and u_NL against hand values", "[cart-pendulum]") {
  const auto d = paper_design();
  const std::array<double, 2> s1{0.1, -0.2}, phi{0.36, 0.28};  // φ = [0.3, 0.4] − Σ S1
  plants::SymbolTable<double> sym;
  BoundaryLayerGains g;
  auto n = boundary_layer_numbers(d, g, sym);
  const auto ul = boundary_layer_linear(n, s1, phi);
  CHECK(ul[0] == Approx(-0.15454643199999996).epsilon(1e-10));
  CHECK(ul[1] == Approx(0.20179756800000007).epsilon(1e-10));
  CHECK(boundary_layer_gamma_star(n, s1, phi) == Approx(2.217498880571838).epsilon(1e-10));
  const auto un = boundary_layer_nonlinear(n, s1, phi);
  CHECK(un[0] == Approx(-3.3528891278992647).epsilon(1e-10));
  CHECK(un[1] == Approx(-1.352528650996797).epsilon(1e-10));
  g.state_dependent = false;
  plants::SymbolTable<double> sym2;
  n = boundary_layer_numbers(d, g, sym2);
  const auto uc = boundary_layer_nonlinear(n, s1, phi);
  CHECK(uc[0] == Approx(-0.1150140539858646).epsilon(1e-10));
  CHECK(uc[1] == Approx(-0.046395749262558954).epsilon(1e-10));
  // γ1* tends to γ1' at the origin and to γ1 far out in S1 with φ = 0.
  plants::SymbolTable<double> sym3;
  g.state_dependent = true;
  n = boundary_layer_numbers(d, g, sym3);
  CHECK(boundary_layer_gamma_star(n, {0.0, 0.0}, {0.0, 0.0}) == Approx(g.gamma1_prime));
  CHECK(boundary_layer_gamma_star(n, {1e6, 0.0}, {0.0, 0.0}) == Approx(g.gamma1).epsilon(1e-6));
}

TEST_CASE("boundary-layer-smc scenario: the law drives both inputs", "[cart-pendulum]") {
  const auto j = parse_scenario_text(
      R"({"plant": {"name": "cart-pendulum", "x0": [0.1, -0.2, 0.3, 0.4]}, "law": {"name": "boundary-layer-smc"},
          "Ts": 0.005, "horizon": 0.01})");
  Scenario sc = build_scenario(j);
  const double y[4] = {0.1, -0.2, 0.3, 0.4};
  const double u1 = sc.controller->control(StepInput{0.0, y, 0.005});
  auto& plant = dynamic_cast<CartPendulumPlant&>(*sc.plant);
  CHECK(u1 == Approx(-0.15454643199999996 - 3.3528891278992647).epsilon(1e-10));
  CHECK(plant.second_input()->value == Approx(0.20179756800000007 - 1.352528650996797).epsilon(1e-10));
  CHECK(sc.controller->sliding_variable() == Approx(std::hypot(0.36, 0.28)));
  // The plant integrates with the u2 the law wrote.
  double dx[4];
  plant.drift(0.0, y, u1, dx);
  const auto a = accelerations(plant.params(), -0.2, 0.4, u1, plant.second_input()->value, 0.0);
  CHECK(dx[2] == a[0]);
  CHECK(dx[3] == a[1]);

  CHECK_THROWS_AS(build_scenario(parse_scenario_text(
                      R"({"plant": "adaptive-tutorial", "law": {"name": "boundary-layer-smc"}, "Ts": 0.01, "horizon": 1})")),
                  ScenarioError);
  CHECK_THROWS_AS(build_scenario(parse_scenario_text(
                      R"({"plant": "cart-pendulum", "law": {"name": "boundary-layer-smc", "layer": "thin"}, "Ts": 0.01, "horizon": 1})")),
                  ScenarioError);
  CHECK_THROWS_AS(build_scenario(parse_scenario_text(
                      R"({"plant": "cart-pendulum", "law": {"name": "boundary-layer-smc", "Sigma": [0.6, -0.6]}, "Ts": 0.01, "horizon": 1})")),
                  ScenarioError);
  // Ω* = I is not Hurwitz: H2 is not positive definite, the design is refused.
  CHECK_THROWS_AS(build_scenario(parse_scenario_text(
                      R"({"plant": "cart-pendulum", "law": {"name": "boundary-layer-smc", "Omega_star": [[1, 0], [0, 1]]}, "Ts": 0.01, "horizon": 1})")),
                  ScenarioError);
}

TEST_CASE("ultimate bound: a level that is too small is refuted with a witness", "[cart-pendulum]") {
  const auto d = paper_design();
  const UltimateBoundOptions o;
  const LoopProblem loop = ultimate_bound_problem(plants::CartPendulumParams{}, d, BoundaryLayerGains{}, 0.0125, o);
  CertificateOptions co;
  co.max_boxes = 20000;
  const Certificate c = certify_loop(loop, co);
  REQUIRE(c.result.status == verify::CertificateStatus::refuted);
  REQUIRE(c.result.witness);
  const auto& x = c.result.witness->point;  // y, θ, φ1, φ2, w
  REQUIRE(x.size() == 5);
  CHECK(std::abs(x[1]) <= o.theta_half_width);
  CHECK(std::abs(x[4]) <= 1.0);
  // The witness lies where the claim is made: Q2 ≥ level.
  CHECK(0.5 * (d.H2(0, 0) * x[2] * x[2] + d.H2(1, 1) * x[3] * x[3]) >= 0.0125 * (1 - 1e-9));
  CHECK(verdict_text(c).rfind("refuted", 0) == 0);
  CHECK_THROWS_AS(ultimate_bound_problem(plants::CartPendulumParams{}, d, BoundaryLayerGains{}, 0.0, o),
                  std::invalid_argument);
}
