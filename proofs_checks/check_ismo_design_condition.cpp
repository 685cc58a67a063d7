// Paper 000, ISMO on the motor rig: the "by construction" half of the design condition L V < −q|e1| of the
// observer that runs in `reproduce ismo-motor` (robust H_p and P, the three-case rule for h_s with its
// clipping, [Δy_m], [Δx_e,2], the Itô term of G = [G_p, −H_p G_m √Ts], every α, β, T_S of the box).
// (1) The region paving (runtime/ismo_certificate.hpp) evaluates the law's own rule over boxes of the
//     observer's variables (e_m, ω̂, α̂, β̂, u) and finds where [M] has a sign and h_s is unclipped, so that
//     the condition holds by construction; exit 1 unless that part is at least 35 % of the box
//     (measured: 41.1 % with 200 000 boxes; the rest: the strip 0.3 %, clipped 7.6 %, undecided).
// (2) A falsifiable spot check of the argument: at random observer points whose degenerate box is
//     classified "switching", L V is evaluated in double at random true configurations of the
//     enclosures (e1 ∈ [e_m], e2 ∈ [Δx_e,2], α, β, T_S, sign ω_d ∈ {0, 1}) with the h_s the law applies;
//     exit 1 if any has L V ≥ −q|e1| (tolerance 1e-9).
// (3) The other half, the strip where h_s = 0, is the branch and bound of ismo_problem: its verdict is
//     printed (refuted: with h_s = 0 the parameter mismatch is not dominated; see docs/verify.md), and does
//     not decide the exit status of this check.
#include <cmath>
#include <cstdio>
#include <random>

#include "runtime/certificate.hpp"
#include "runtime/ismo_certificate.hpp"
#include "runtime/linear_tools.hpp"
#include "numerics/rounding.hpp"

using namespace sliver;
using namespace sliver::runtime;

int main() {
  const MotorDesign d;
  const plants::MotorRigParams plant;
  IsmoParams p;
  p.delta_y = 3.0 * plant.measurement_noise;
  p.process_noise = plant.process_noise;
  p.measurement_noise = plant.measurement_noise;
  const double ts = 1e-3;
  const IsmoGains g = ismo_robust_gains(d, p.Q, p.gain_weight);
  std::printf("H_p = [%.17g, %.17g], P = [[%.17g, %.17g], [%.17g, %.17g]], margin %.6g\n", g.Hp(0), g.Hp(1), g.P(0, 0),
              g.P(0, 1), g.P(1, 0), g.P(1, 1), g.margin);
  const IsmoCertificateOptions o;
  const IsmoRegion r = pave_ismo_region(d, plant, p, g, ts, o);
  std::printf("region: by construction %.4f, strip %.4f, clipped %.4f, undecided %.4f (%zu boxes)\n", r.switching,
              r.strip, r.clipped, r.undecided, r.boxes);

  const IsmoRule rule(d, p, g);
  const IsmoBox box = ismo_region_box(d, plant, o);
  std::mt19937_64 rng(7);
  auto draw = [&](const Interval& v) { return std::uniform_real_distribution<double>(v.lower(), v.upper())(rng); };
  int points = 0, violations = 0;
  const double trace = [&] {
    const Eigen::Matrix2d G = rule.diffusion(ts);
    return 0.5 * (G.transpose() * g.P * G).trace();
  }();
  for (int i = 0; i < 20000 && points < 2000; ++i) {
    const double em = draw(box[0]), wh = draw(box[1]), ah = draw(box[2]), bh = draw(box[3]), u = draw(box[4]);
    const double sd = (i % 2) ? 1.0 : 0.0;
    const IsmoBox pt{Interval(em), Interval(wh), Interval(ah), Interval(bh), Interval(u)};
    if (classify_ismo_box(rule, p, ts, pt) != IsmoBoxKind::switching) continue;
    IsmoRuleOutput out;
    {
      UpwardRounding up;
      out = rule({Interval(em), Interval(wh), Interval(ah), Interval(bh), Interval(u), Interval(sd)}, ts);
    }
    const double h = std::clamp(out.h, 0.0, rule.clip(em, ts));
    ++points;
    for (int k = 0; k < 20; ++k) {
      const double e1 = em + draw(Interval(-p.delta_y, p.delta_y)), e2 = draw(Interval(-p.delta_e2, p.delta_e2));
      const double al = draw(Interval(d.alpha_lo, d.alpha_hi)), be = draw(Interval(d.beta_lo, d.beta_hi));
      const double ts_f = draw(Interval(d.friction_lo, d.friction_hi));
      const double x2 = wh + e2;
      const Eigen::Vector2d e(e1, e2);
      // ė = A(α)x − A(α̂)x̂ + (B(β) − B(β̂))u + B(β)d − H_p e1 − κ h sign([e_m]).
      Eigen::Vector2d edot(e2, al * x2 - ah * wh + (be - bh) * u + be * (d.friction_compensation * sd - ts_f * plants::sign(x2)));
      edot -= g.Hp * e1 + rule.kappa() * (h * out.sign);
      const double lv = e.dot(g.P * edot) + trace;
      if (!(lv < -p.q * std::abs(e1) + 1e-9)) {
        if (violations++ < 5) std::printf("violation: e_m %.6g, L V %.6g >= %.6g\n", em, lv, -p.q * std::abs(e1));
      }
    }
  }
  std::printf("spot check: %d switching points x 20 true configurations, %d violations\n", points, violations);

  CertificateOptions co;
  co.max_boxes = 20000;
  co.threads = 1;
  LoopProblem strip = ismo_problem(d, plant, p, g, ts, o);
  strip.region = nullptr;
  const Certificate c = certify_loop(strip, co);
  std::printf("strip (h_s = 0, branch and bound): %s\n", verdict_text(c).c_str());
  const bool ok = r.switching >= 0.35 && points > 100 && violations == 0;
  std::printf("%s\n", ok ? "reproduced (by construction half)" : "NOT reproduced");
  return ok ? 0 : 1;
}
