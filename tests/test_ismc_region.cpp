// The region paving of the ISMC certificate is sound: a box it classifies is what the point law does
// at sample points inside it (switching: the rule is active and the commanded torque within the limit;
// strip: u_S = 0 and the torque within the limit; saturated: the torque beyond the limit), and the
// volumes add up to the whole box.
#include <catch2/catch.hpp>

#include <random>

#include "runtime/ismc_region.hpp"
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
  CHECK(r.switching + r.strip + r.near_zero + r.saturated + r.undecided == Approx(1.0).epsilon(1e-12));
  CHECK(r.switching > 0);
  CHECK(r.saturated > 0);
  IsmcParams bad = law.params();
  bad.S(0) += 1.0;
  CHECK_THROWS_AS(pave_ismc_region(law.design(), bad, o), std::invalid_argument);
}
