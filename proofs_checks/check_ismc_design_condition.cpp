// Paper 000, ISMC on the motor rig: the design condition L V < −qᵀ|x̃| of the law that runs
// (`reproduce ismc-motor`'s loop: control-error box [Δx_c], friction mismatch, the three-case rule every
// sample, torque limit), over every α ∈ [α], β ∈ [β], T_S ∈ [T_S] and t over one driving cycle, at every
// estimate whose tracking error ê lies in the box |ê1| ≤ 0.5, |ê2| ≤ 5 and whose commanded torque is
// within the limit (the region R).
// Every point of ê × t is in one of three cases (runtime/ismc_region.hpp): the rule active (the condition
// by construction), the rule off in the strip (the branch and bound of runtime/motor_certificates.hpp,
// whose layer and offset the premises fix), or near 0 (inside the excluded box). The program
//  (1) proves the strip by branch and bound,
//  (2) paves the whole ê × t box with the law's own interval rule evaluated on endpoint enclosures
//      (measuring R), and checks at 20000 random points that the point law agrees with the class of the
//      degenerate box there (active rule / u_S = 0 / torque within or beyond the limit),
//  (3) checks by brute force at random points of R that the rule's guarantee holds: for random true
//      states in the enclosure and random α, β, T_S, L V ≤ −qᵀ|x̃| where the rule is active.
// Exit 0 when (1) is proved with V positive definite, R has positive measure and (2), (3) find nothing.
#include <cstdio>
#include <random>

#include "runtime/certificate.hpp"
#include "runtime/ismc_region.hpp"
#include "runtime/linear_tools.hpp"
#include "runtime/reproduce.hpp"
#include "runtime/scenario.hpp"

using namespace sliver;
using namespace sliver::runtime;

int main() {
  const Scenario sc = build_scenario(ismc_motor_scenario());
  const auto& law = dynamic_cast<const IsmcLaw&>(*sc.controller);
  const MotorDesign& d = law.design();
  const IsmcParams& ip = law.params();
  CertificateOptions o;
  o.max_boxes = 400000;
  o.threads = 1;
  const Certificate c = certify_loop(sc.certificate(), o);  // the strip and the region paving
  const IsmcRegion& region = c.region.value();
  std::printf("region: R in [%.4f, %.4f] (switching %.4f, strip %.4f, near zero %.6f), saturated %.4f, "
              "undetermined %.4f (%zu boxes)\n",
              region.in_region_lower(), region.in_region_upper(), region.switching, region.strip, region.near_zero,
              region.saturated, region.undetermined, region.boxes);
  std::printf("strip: %s\n", verdict_text(c).c_str());

  // (2) and (3): random points of the box.
  std::mt19937_64 rng(2026);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  const IsmcRegionOptions ro;
  std::size_t disagreements = 0, violations = 0, active_points = 0;
  for (int trial = 0; trial < 20000; ++trial) {
    const double t = u01(rng) * d.cycle.period;
    const auto ref = d.reference(t);
    const Eigen::Vector2d e((2 * u01(rng) - 1) * ro.error_half_width(0), (2 * u01(rng) - 1) * ro.error_half_width(1));
    const Eigen::Vector2d x_hat = ref.xd + e;
    const IsmcProblem pr = law.problem_at(t, x_hat);
    const IsmcAmplitudes a = ismc_amplitudes(pr);
    const double command = pr.u_ff - ip.k.dot(x_hat) + a.u_switch;
    const double torque = command + d.friction_compensation * plants::sign_of(ref.xd(1));
    const IsmcBoxKind kind = classify_ismc_box(d, ip, ro, {Interval(e(0)), Interval(e(1)), Interval(t)});
    const bool in_r = std::abs(torque) <= ro.torque_limit;
    if ((kind == IsmcBoxKind::saturated && in_r) || (kind == IsmcBoxKind::switching && (!in_r || !a.active())) ||
        ((kind == IsmcBoxKind::strip || kind == IsmcBoxKind::near_zero) && (!in_r || a.u_switch != 0.0)))
      ++disagreements;
    if (!a.active() || !in_r) continue;
    ++active_points;
    for (int s = 0; s < 20; ++s) {
      // A true state in the enclosure, parameters of the box: L V = x̃ᵀ P f + T with the applied input.
      const Eigen::Vector2d o2((2 * u01(rng) - 1) * ip.delta_xc(0), (2 * u01(rng) - 1) * ip.delta_xc(1));
      const Eigen::Vector2d x = x_hat + o2, xt = x - ref.xd;
      const double al = d.alpha_lo + u01(rng) * (d.alpha_hi - d.alpha_lo);
      const double be = d.beta_lo + u01(rng) * (d.beta_hi - d.beta_lo);
      const double ts = d.friction_lo + u01(rng) * (d.friction_hi - d.friction_lo);
      const double applied = torque - ts * plants::sign_of(x(1));
      const Eigen::Vector2d f(x(1) - ref.xd_dot(0), al * x(1) + be * applied - ref.xd_dot(1));
      const double lv = xt.dot(ip.P * f) + midpoint(pr.ito_trace);
      const double bound = -(ip.q(0) * std::abs(xt(0)) + ip.q(1) * std::abs(xt(1)));
      if (!(lv <= bound + 1e-9 * (1 + std::abs(bound)))) ++violations;
    }
  }
  std::printf("sample points: %zu disagree with their class, %zu violations of L V <= -q^T|x~| at %zu active points\n",
              disagreements, violations, active_points);
  const bool ok = c.certified() && disagreements == 0 && violations == 0 && active_points > 0;
  std::printf("%s\n", ok ? "reproduced" : "NOT reproduced");
  return ok ? 0 : 1;
}
