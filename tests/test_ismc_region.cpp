// The region paving of the ISMC certificate is sound: a box it classifies is what the point law does
// at sample points inside it (switching: the rule is active and the commanded torque within the limit;
// strip: u_S = 0 and the torque within the limit; saturated: the torque beyond the limit), and the
// volumes add up to the whole box.
#include <catch2/catch.hpp>

#include <random>

#include "runtime/ismc_region.hpp"
#include "runtime/motor_certificates.hpp"
#include "runtime/reproduce.hpp"
#include "runtime/scenario.hpp"

using namespace sliver;
using namespace sliver::runtime;

TEST_CASE("ISMC region: every classified box agrees with the point law at sample points", "[ismc]") {
  const Scenario sc = build_scenario(ismc_motor_scenario());
  const auto& law = dynamic_cast<const IsmcLaw&>(*sc.controller);
  const MotorDesign& d = law.design();
  const IsmcRegionOptions o;
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  std::array<int, 5> seen{};
  for (int trial = 0; trial < 3000; ++trial) {
    // Small boxes around random centres, some of them near the strip |(P ê)_2| ≈ 0.
    const double e1 = (u01(rng) - 0.5) * 0.6;
    double e2 = (u01(rng) - 0.5) * 6.0;
    if (trial % 3 == 0) e2 = -law.params().P(1, 0) / law.params().P(1, 1) * e1 + (u01(rng) - 0.5) * 0.2;
    const double t0 = u01(rng) * 7.9;
    const double h1 = 1e-3 * u01(rng), h2 = 1e-2 * u01(rng), ht = 0.05 * u01(rng);
    const IsmcBox box{Interval(e1 - h1, e1 + h1), Interval(e2 - h2, e2 + h2), Interval(t0, t0 + ht)};
    const IsmcBoxKind kind = classify_ismc_box(d, law.params(), o, box);
    ++seen[static_cast<std::size_t>(kind)];
    if (kind == IsmcBoxKind::split || kind == IsmcBoxKind::near_zero) continue;
    for (int s = 0; s < 8; ++s) {
      const double t = t0 + ht * u01(rng);
      const auto ref = d.reference(t);
      const Eigen::Vector2d e(e1 + h1 * (2 * u01(rng) - 1), e2 + h2 * (2 * u01(rng) - 1));
      const Eigen::Vector2d x_hat = ref.xd + e;
      const IsmcProblem pr = law.problem_at(t, x_hat);
      const IsmcAmplitudes a = ismc_amplitudes(pr);
      const double torque = pr.u_ff - law.params().k.dot(x_hat) + a.u_switch +
                            d.friction_compensation * plants::sign_of(ref.xd(1));
      INFO("e = " << e.transpose() << ", t = " << t << ", torque " << torque);
      if (kind == IsmcBoxKind::switching) {
        CHECK(a.active());
        CHECK(std::abs(torque) <= 3.0);
      } else if (kind == IsmcBoxKind::strip) {
        CHECK(!a.active());
        CHECK(a.u_switch == 0.0);
        CHECK(std::abs(torque) <= 3.0);
      } else {
        CHECK(std::abs(torque) > 3.0);
      }
    }
  }
  // All classes occur (the test exercises each branch).
  CHECK(seen[static_cast<std::size_t>(IsmcBoxKind::switching)] > 0);
  CHECK(seen[static_cast<std::size_t>(IsmcBoxKind::strip)] > 0);
  CHECK(seen[static_cast<std::size_t>(IsmcBoxKind::saturated)] > 0);
}

TEST_CASE("ISMC region: the volumes cover the box", "[ismc]") {
  const Scenario sc = build_scenario(ismc_motor_scenario());
  const auto& law = dynamic_cast<const IsmcLaw&>(*sc.controller);
  IsmcRegionOptions o;
  o.max_depth = 12;
  const IsmcRegion r = pave_ismc_region(law.design(), law.params(), o);
  CHECK(r.switching + r.strip + r.near_zero + r.saturated + r.undetermined == Approx(1.0).epsilon(1e-12));
  CHECK(r.in_region_lower() <= r.in_region_upper());
  CHECK(r.switching > 0);
  CHECK(r.saturated > 0);
  IsmcParams bad = law.params();
  bad.S(0) += 1.0;
  CHECK_THROWS_AS(pave_ismc_region(law.design(), bad, o), std::invalid_argument);
}

TEST_CASE("ISMC region: the endpoint enclosures contain the point law's eta and torque and shrink with the box",
          "[ismc]") {
  const Scenario sc = build_scenario(ismc_motor_scenario());
  const auto& law = dynamic_cast<const IsmcLaw&>(*sc.controller);
  const MotorDesign& d = law.design();
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  int switching = 0, tight = 0;
  for (int trial = 0; trial < 2000; ++trial) {
    const double t = 0.01 + u01(rng) * 7.98;
    const auto ref = d.reference(t);
    const Eigen::Vector2d e((u01(rng) - 0.5) * 1.0, (u01(rng) - 0.5) * 10.0);
    const Eigen::Vector2d x_hat = ref.xd + e;
    const IsmcProblem pr = law.problem_at(t, x_hat);
    const IsmcAmplitudes a = ismc_amplitudes(pr);
    const double torque = pr.u_ff - law.params().k.dot(x_hat) + a.u_switch + d.friction_compensation;
    // A degenerate box at the point and a small box around it.
    for (double h : {0.0, 1e-7}) {
      const IsmcBox box{Interval(e(0) - h, e(0) + h), Interval(e(1) - h, e(1) + h), Interval(t - h, t + h)};
      const IsmcBoxBounds b = ismc_box_bounds(d, law.params(), box);
      if (!b.decided) continue;
      INFO("e = " << e.transpose() << ", t = " << t << ", h = " << h);
      CHECK((b.kind == IsmcBoxKind::switching) == a.active());
      for (int j = 0; j < 2; ++j) CHECK(contains(b.eta[static_cast<std::size_t>(j)], a.eta(j)));
      CHECK(b.torque.lower() - 1e-9 <= torque);
      CHECK(torque <= b.torque.upper() + 1e-9);
      if (h == 0.0 && b.kind == IsmcBoxKind::switching) {
        ++switching;
        // At a point the enclosure is the law's value up to the input widening (1e-9), amplified by
        // the steepness of η ∝ 1/[M] (large only near the strip edge).
        if (width(b.torque) <= 1e-4 * (1 + std::abs(torque))) ++tight;
      }
    }
  }
  CHECK(switching > 100);
  CHECK(tight >= switching * 95 / 100);
}

TEST_CASE("ISMC region: the strip bounds cover the three cases with the rounding", "[ismc]") {
  const Scenario sc = build_scenario(ismc_motor_scenario());
  const auto& law = dynamic_cast<const IsmcLaw&>(*sc.controller);
  const IsmcParams& p = law.params();
  const IsmcStripBounds b = ismc_strip_bounds(p);
  const double w = std::abs(p.P(1, 0)) * p.delta_xc(0) + std::abs(p.P(1, 1)) * p.delta_xc(1);
  CHECK(b.layer > 2 * w);
  CHECK(b.layer < 2 * w * (1 + 1e-6));
  CHECK(b.offset > std::abs(p.k(0)) * p.delta_xc(0) + std::abs(p.k(1)) * p.delta_xc(1));
  for (int j = 0; j < 2; ++j) CHECK(b.near[static_cast<std::size_t>(j)] > 2 * p.delta_xc(j));
  // An excluded box that does not contain the near-zero case is refused.
  MotorCertificateOptions o;
  o.ismc_exclude_half_width(0) = 2 * p.delta_xc(0);
  CHECK_THROWS_AS(ismc_problem(law.design(), plants::MotorRigParams{}, p, o), std::invalid_argument);
}
