// Higher-order sliding modes: the robust exact differentiator (both discretisations), Levant's
// controllers r = 1..4 and super-twisting, each against a step computed by hand, the differentiator
// on polynomials, and closed loops built from scenarios.
#include <catch2/catch.hpp>

#include <cmath>

#include "runtime/certificate.hpp"
#include "runtime/hosm_differentiator.hpp"
#include "runtime/law_levant.hpp"
#include "runtime/law_super_twisting.hpp"
#include "runtime/scenario.hpp"
#include "runtime/super_twisting_boundary.hpp"
#include "runtime/super_twisting_paving.hpp"
#include "runtime/super_twisting_certificate.hpp"

using namespace sliver::runtime;
using nlohmann::json;

TEST_CASE("differentiator: one Euler step of order 1 by hand", "[hosm]") {
  HosmDifferentiator d(1, 1.0, DifferentiatorScheme::euler);
  d.reset(0.0);
  d.step(1.0, 0.1);
  // v0 = −1.5·⌈0 − 1⌋^{1/2} + 0 = 1.5, v1 = −1.1·sign(0 − 1.5) = 1.1.
  CHECK(d.z(0) == Approx(0.15).epsilon(1e-15));
  CHECK(d.z(1) == Approx(0.11).epsilon(1e-15));
}

TEST_CASE("differentiator: the gains carry L^{1/(n-k+1)}", "[hosm]") {
  HosmDifferentiator d(2, 8.0, DifferentiatorScheme::euler);
  d.reset(1.0);
  d.step(0.0, 0.01);
  // v0 = −2·8^{1/3}·⌈1⌋^{2/3} = −4, v1 = −1.5·8^{1/2}·⌈0 + 4⌋^{1/2} = −3√8, v2 = −1.1·8·sign(0 − v1) = −8.8.
  CHECK(d.z(0) == Approx(1.0 - 0.04).epsilon(1e-14));
  CHECK(d.z(1) == Approx(-0.03 * std::sqrt(8.0)).epsilon(1e-14));
  CHECK(d.z(2) == Approx(-0.088).epsilon(1e-14));
}

TEST_CASE("differentiator: the Taylor discretisation adds tau^2/2 z2 to z0", "[hosm]") {
  for (auto scheme : {DifferentiatorScheme::euler, DifferentiatorScheme::taylor}) {
    HosmDifferentiator d(2, 1.0, scheme);
    d.reset(0.0, {0.0, 1.0, 2.0});
    d.step(0.0, 0.1);
    // v0 = −2·0 + 1 = 1, v1 = −1.5·⌈1 − 1⌋^{1/2} + 2 = 2, v2 = −1.1·sign(2 − 2) = 0.
    const double extra = scheme == DifferentiatorScheme::taylor ? 0.01 : 0.0;
    CHECK(d.z(0) == Approx(0.1 + extra).epsilon(1e-15));
    CHECK(d.z(1) == Approx(1.2).epsilon(1e-15));
    CHECK(d.z(2) == Approx(2.0).epsilon(1e-15));
  }
}

TEST_CASE("differentiator: rejects orders outside 1..5 and a non-positive L", "[hosm]") {
  CHECK_THROWS_AS(HosmDifferentiator(0, 1.0, DifferentiatorScheme::euler), std::invalid_argument);
  CHECK_THROWS_AS(HosmDifferentiator(6, 1.0, DifferentiatorScheme::euler), std::invalid_argument);
  CHECK_THROWS_AS(HosmDifferentiator(2, 0.0, DifferentiatorScheme::euler), std::invalid_argument);
  CHECK_THROWS_AS(differentiator_scheme("implicit"), std::invalid_argument);
}

// A polynomial of degree n has f^(n+1) = 0, so any L > 0 is a valid Lipschitz constant of f^(n): after
// convergence the errors are within Levant's bound μ_k L τ^{n−k+1}; Levant gives no value of μ_k, so
// the test takes μ_k = 100 (the measured constants are at most about 12 here).
TEST_CASE("differentiator: exact on polynomials of degree <= n after convergence", "[hosm]") {
  const double tau = 1e-3;
  for (int n = 1; n <= 3; ++n) {
    // f = 1 + 2t − 0.5t² + 0.1t³ truncated to degree n.
    const double c[4] = {1.0, 2.0, -0.5, 0.1};
    auto deriv = [&](int k, double t) {
      double s = 0;
      for (int j = k; j <= n; ++j) {
        double f = 1;
        for (int m = j; m > j - k; --m) f *= m;
        s += c[j] * f * std::pow(t, j - k);
      }
      return s;
    };
    HosmDifferentiator d(n, 1.0, DifferentiatorScheme::taylor);
    d.reset(deriv(0, 0.0));
    const int steps = 20000;
    double worst[4] = {0, 0, 0, 0};
    for (int k = 0; k < steps; ++k) {
      const double t = k * tau;
      if (t >= 10.0)
        for (int i = 0; i <= n; ++i) worst[i] = std::max(worst[i], std::abs(d.z(i) - deriv(i, t)));
      d.step(deriv(0, t), tau);
    }
    for (int i = 0; i <= n; ++i) {
      INFO("n = " << n << ", z_" << i << " error " << worst[i]);
      CHECK(worst[i] <= 100.0 * std::pow(tau, n - i + 1));
      CHECK(worst[i] > 0.0);  // a real discrete run, not an identity
    }
  }
}

TEST_CASE("Levant's controllers r = 1..4 by hand", "[hosm]") {
  const double a = 2.0;
  const double s1[] = {-0.3};
  CHECK(levant_control(1, a, s1) == 2.0);
  const double s2a[] = {4.0, -1.5}, s2b[] = {4.0, -2.5};  // Ṡ + |S|^{1/2} sign S = 0.5, −0.5
  CHECK(levant_control(2, a, s2a) == -2.0);
  CHECK(levant_control(2, a, s2b) == 2.0);
  // r=3, S = 1, Ṡ = −2: inner sign(−2 + 1) = −1, (|Ṡ|³ + S²)^{1/6} = 9^{1/6} ≈ 1.442: S̈ ≷ 2.884.
  const double s3a[] = {1.0, -2.0, 2.8}, s3b[] = {1.0, -2.0, 2.9};
  CHECK(levant_control(3, a, s3a) == 2.0);
  CHECK(levant_control(3, a, s3b) == -2.0);
  // r=4, S = 1, others 0 but S⃛: both inner signs +1, 3·(1)^{1/12} = 3: S⃛ ≷ −3.
  const double s4a[] = {1.0, 0.0, 0.0, -2.9}, s4b[] = {1.0, 0.0, 0.0, -3.1};
  CHECK(levant_control(4, a, s4a) == -2.0);
  CHECK(levant_control(4, a, s4b) == 2.0);
  const double zero[] = {0.0, 0.0, 0.0, 0.0};
  CHECK(levant_control(4, a, zero) == 0.0);
  CHECK_THROWS_AS(levant_control(5, a, zero), std::invalid_argument);
}

TEST_CASE("super-twisting: one step of each form by hand", "[hosm]") {
  SuperTwistingParams p;
  p.W = 1.1;
  p.lambda = 1.5;
  p.s0 = 1.0;
  p.reduced = true;
  auto r = super_twisting_step(p, 0.2, 4.0, 0.01);
  CHECK(r.u == Approx(0.2 - 3.0).epsilon(1e-15));
  CHECK(r.u1_next == Approx(0.2 - 0.011).epsilon(1e-15));
  p.reduced = false;
  r = super_twisting_step(p, 0.2, 4.0, 0.01);  // |S| > s0: λ|s0|^q; |u| = 1.3 > 1: u̇1 = −u
  CHECK(r.u == Approx(-1.3).epsilon(1e-15));
  CHECK(r.u1_next == Approx(0.2 + 0.013).epsilon(1e-15));
  r = super_twisting_step(p, 0.2, 0.25, 0.01);  // u = 0.2 − 0.75, |u| < 1: u̇1 = −W sign S
  CHECK(r.u == Approx(-0.55).epsilon(1e-15));
  CHECK(r.u1_next == Approx(0.189).epsilon(1e-15));
}

namespace {
SimResult run_json(const json& j) {
  Scenario sc = build_scenario(j);
  return simulate(*sc.plant, *sc.controller, sc.monitor_pointers(), sc.options);
}
}  // namespace

TEST_CASE("scenario: Levant r = 2 and super-twisting settle the integrator chain", "[hosm]") {
  const json levant = {{"plant", {{"name", "integrator-chain"}, {"order", 2}, {"amplitude", 0.5}}},
                       {"law", {{"name", "levant"}, {"alpha", 2.0}, {"differentiator", "taylor"}}},
                       {"Ts", 1e-3},
                       {"horizon", 10.0}};
  const SimResult a = run_json(levant);
  REQUIRE(!a.diverged);
  CHECK(std::abs(a.final_state[0]) < 1e-3);
  CHECK(std::isfinite(a.metrics.reaching_time));
  const json st = {{"plant", {{"name", "integrator-chain"}, {"order", 1}, {"amplitude", 0.5}}},
                   {"law", {{"name", "super-twisting"}, {"W", 1.1}, {"lambda", 1.5}}},
                   {"Ts", 1e-3},
                   {"horizon", 10.0}};
  const SimResult b = run_json(st);
  REQUIRE(!b.diverged);
  CHECK(std::abs(b.final_state[0]) < 1e-4);
  json bad = levant;
  bad["law"]["differentiator"] = "implicit";
  CHECK_THROWS_AS(build_scenario(bad), ScenarioError);
  bad = levant;
  bad["plant"]["order"] = 5;
  CHECK_THROWS_AS(build_scenario(bad), ScenarioError);
}

TEST_CASE("super-twisting certificate: proved for k1 = 2 and k2 = 1.5 and refuted with k2 < L", "[hosm]") {
  CertificateOptions o;
  o.max_boxes = 20000;
  {
    const SuperTwistingGains g{2.0, 1.5, 1.0};
    const SuperTwistingForm f = super_twisting_form(g);
    REQUIRE(f.sampled_worst < 0);
    const Certificate c = certify_loop(super_twisting_problem(g, f.P, super_twisting_rates(f)), o);
    CHECK(c.certified());
    const double t = super_twisting_time_factor(f.P, super_twisting_rates(f));
    CHECK(std::isfinite(t));
    CHECK(t > 0);
  }
  {
    // k2 < L: ρ = L sign x1 outweighs the integral term, the loop is unstable, no V can be proved.
    const SuperTwistingGains g{1.5, 0.9, 1.0};
    const SuperTwistingForm f = super_twisting_form(g);
    CHECK(f.sampled_worst > 0);
    const Certificate c = certify_loop(super_twisting_problem(g, f.P, Eigen::Vector2d(0.01, 0.01)), o);
    CHECK(c.result.status == sliver::verify::CertificateStatus::refuted);
    REQUIRE(c.result.witness);
  }
}

TEST_CASE("super-twisting quartic certificate: proved for k1 = 2 and k2 = 1.5 and never with k2 < L", "[hosm]") {
  using sliver::verify::CertificateStatus;
  CertificateOptions o;
  o.max_boxes = 20000;
  o.threads = 1;
  {
    const SuperTwistingGains g{2.0, 1.5, 1.0};
    const SuperTwistingQuartic f = super_twisting_quartic(g);
    REQUIRE(f.sampled_margin > 0);
    const double q = super_twisting_quartic_rate(f);
    CHECK(certify_loop(super_twisting_quartic_positivity(f, super_twisting_quartic_positivity_rate(f)), o).result.status ==
          CertificateStatus::proved);
    CHECK(certify_loop(super_twisting_quartic_problem(g, f, q), o).result.status == CertificateStatus::proved);
    CHECK(std::isfinite(super_twisting_quartic_time_factor(f, q)));
  }
  {
    // k2 < L: ρ = L sign x1 keeps x2 growing; no V can prove it, and the search finds no margin.
    const SuperTwistingGains g{1.5, 0.9, 1.0};
    const SuperTwistingQuartic f = super_twisting_quartic(g);
    CHECK(f.sampled_margin <= 0);
    const Certificate c = certify_loop(super_twisting_quartic_problem(g, f, 0.01), o);
    CHECK(c.result.status != CertificateStatus::proved);
  }
}

TEST_CASE("super-twisting boundary: the worst-case half revolution", "[hosm]") {
  // Levant's setting contracts, k1 = 0.9 at k2 = 1.1 does not (the boundary lies between), k2 ≤ L never.
  const double R = super_twisting_contraction(1.5, 1.1, 1.0);
  CHECK(R < 1);
  CHECK(super_twisting_contraction(0.9, 1.1, 1.0) > 1);
  CHECK(std::isinf(super_twisting_contraction(1.5, 1.0, 1.0)));
  const double k1 = super_twisting_k1_boundary(1.1, 1.0);
  CHECK(k1 > 0.9);
  CHECK(k1 < 1.5);
  CHECK(super_twisting_contraction(k1 * 1.001, 1.1, 1.0) < 1);
  CHECK(super_twisting_contraction(k1 * 0.999, 1.1, 1.0) > 1);
  // Without perturbation the half revolution contracts for any gains; no admissible random ρ beats
  // the worst case.
  CHECK(super_twisting_contraction(0.3, 0.3, 0.0) < 1);
  for (unsigned seed = 0; seed < 4; ++seed) CHECK(super_twisting_contraction_random(1.5, 1.1, 1.0, seed, 0.1) <= R);
}

TEST_CASE("super-twisting quartic paving: a stable gain box proved and an unstable one never", "[hosm]") {
  QuarticPavingOptions o;
  o.k1_lo = 2.0, o.k1_hi = 2.5, o.k2_lo = 2.0, o.k2_hi = 2.5;
  o.initial = 1;
  o.min_side = 0.25;
  const QuarticPaving p = super_twisting_quartic_paving(o);
  CHECK(p.fraction_certified == Approx(1.0));
  // k2 < L throughout: skipped, nothing certified.
  o.k1_lo = 1.0, o.k1_hi = 2.0, o.k2_lo = 0.5, o.k2_hi = 0.9;
  const QuarticPaving u = super_twisting_quartic_paving(o);
  CHECK(u.fraction_certified == 0);
  CHECK(u.fraction_skipped == Approx(1.0));
  REQUIRE(u.boxes.size() == 1);
  CHECK(u.boxes[0].cls == QuarticBoxClass::skipped_unstable);
}
