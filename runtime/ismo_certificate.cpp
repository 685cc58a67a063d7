#include "runtime/ismo_certificate.hpp"

#include <algorithm>
#include <deque>
#include <stdexcept>
#include <vector>

#include "numerics/rounding.hpp"
#include "runtime/linear_tools.hpp"
#include "runtime/model_problem.hpp"

namespace sliver::runtime {

using expr::Expr;

IsmoBox ismo_region_box(const MotorDesign& d, const plants::MotorRigParams& plant, const IsmoCertificateOptions& o) {
  const double e = o.output_error_half_width;
  double u_lo = 0;
  {
    UpwardRounding up;
    u_lo = -(plant.torque_limit + d.friction_compensation);  // rounded outward (the negation is exact)
  }
  return {Interval(-e, e), Interval(o.omega_hat_range(0), o.omega_hat_range(1)), Interval(d.alpha_lo, d.alpha_hi),
          Interval(d.beta_lo, d.beta_hi), Interval(u_lo, plant.torque_limit)};
}

IsmoBoxKind classify_ismo_box(const IsmoRule& rule, const IsmoParams& p, double ts, const IsmoBox& box) {
  const Interval& em = box[0];
  // Every point's [e_m] contains 0 strictly: the law's h_s is 0 there.
  if (em.upper() < p.delta_y && -em.lower() < p.delta_y) return IsmoBoxKind::strip;
  if (mig(em) <= p.delta_y) return IsmoBoxKind::split;
  UpwardRounding up;
  const IsmoRuleOutput r = rule({box[0], box[1], box[2], box[3], box[4], Interval(0.0, 1.0)}, ts);
  if (r.sign == 0 || !(r.m.upper() < 0)) return IsmoBoxKind::split;
  // The law computes min(h_max, |e_m| / (|κ_1| ts)) in double: at least the exact value times (1 − 2⁻⁵⁰)
  // at every point of the box, and the exact value at least mig(e_m) / (|κ_1| ts).
  const Interval one_step = Interval(mig(em)) / (Interval(std::abs(rule.kappa()(0))) * Interval(ts));
  const double clip_lo = std::min(p.h_max, one_step.lower() * (1.0 - 0x1p-50));
  // Every point's h (the rule at degenerate inputs) is at most the box's: the applied h_s is unclipped.
  if (r.h <= clip_lo) return IsmoBoxKind::switching;
  // Clipped at every point: each point's h is at least c/m at any one true configuration of its
  // enclosures (here e1 = e_m − sign·δ_y, the smallest |e1|, and e2, α, β, T_S at the ends of their
  // ranges), so the largest lower bound of those quotients over the box bounds every point's h below.
  const MotorDesign& d = rule.design();
  const IsmoGains& g = rule.gains();
  const double sgn = static_cast<double>(r.sign);
  const Interval e1 = em - Interval(sgn * p.delta_y);
  double h_lo = -kInf;
  for (double e2v : {-p.delta_e2, p.delta_e2})
    for (double al : {d.alpha_lo, d.alpha_hi})
      for (double be : {d.beta_lo, d.beta_hi})
        for (double fr : {d.friction_lo, d.friction_hi}) {
          const Interval e2(e2v);
          const Interval m = -((rule.p_kappa(0) * e1 + rule.p_kappa(1) * e2) * sgn);
          if (!(m.upper() < 0)) continue;
          const Interval x1 = box[1] + e2;
          const Interval d2 = Interval(be) * (Interval(d.friction_compensation) * Interval(0.0, 1.0) - Interval(fr) * sign(x1));
          const Interval f0 = -Interval(g.Hp(0)) * e1 + e2;
          const Interval f1 = -Interval(g.Hp(1)) * e1 + box[2] * e2 + (Interval(al) - box[2]) * x1 +
                              (Interval(be) - box[3]) * box[4] + d2;
          const Interval pe0 = Interval(g.P(0, 0)) * e1 + Interval(g.P(0, 1)) * e2;
          const Interval pe1 = Interval(g.P(1, 0)) * e1 + Interval(g.P(1, 1)) * e2;
          const Interval c = -(pe0 * f0 + pe1 * f1) - Interval(p.q) * abs(e1) - ito_trace_term(rule.diffusion(ts), g.P);
          h_lo = std::max(h_lo, (c / m).lower());
        }
  const Interval one_step_hi = Interval(mag(em)) / (Interval(std::abs(rule.kappa()(0))) * Interval(ts));
  const double clip_hi = std::min(p.h_max, one_step_hi.upper() * (1.0 + 0x1p-50));
  return h_lo > clip_hi ? IsmoBoxKind::clipped : IsmoBoxKind::split;
}

IsmoRegion pave_ismo_region(const MotorDesign& d, const plants::MotorRigParams& plant, const IsmoParams& p,
                            const IsmoGains& gains, double ts, const IsmoCertificateOptions& o) {
  const IsmoRule rule(d, p, gains);
  struct Cell {
    IsmoBox box;
    int depth;
  };
  const IsmoBox whole = ismo_region_box(d, plant, o);
  std::array<double, 5> full{};
  for (std::size_t i = 0; i < 5; ++i) full[i] = width(whole[i]);
  IsmoRegion r;
  // Breadth first: when the budget runs out, the undecided part is a set of boxes of similar size.
  std::deque<Cell> queue{{whole, 0}};
  while (!queue.empty()) {
    const Cell c = queue.front();
    queue.pop_front();
    double volume = 1;
    for (std::size_t i = 0; i < 5; ++i) volume *= full[i] > 0 ? width(c.box[i]) / full[i] : 1.0;
    if (r.boxes >= o.max_boxes) {
      r.undecided += volume;
      continue;
    }
    ++r.boxes;
    const IsmoBoxKind k = classify_ismo_box(rule, p, ts, c.box);
    if (k == IsmoBoxKind::switching) {
      r.switching += volume;
      continue;
    }
    if (k == IsmoBoxKind::clipped) {
      r.clipped += volume;
      continue;
    }
    if (k == IsmoBoxKind::strip) {
      r.strip += volume;
      continue;
    }
    if (c.depth >= o.max_depth) {
      r.undecided += volume;
      continue;
    }
    // A box that straddles |e_m| = δ_y is split in e_m (no other split can decide it).
    std::size_t best = 0;
    double best_w = -1;
    const bool straddles = mig(c.box[0]) <= p.delta_y && !(c.box[0].upper() < p.delta_y && -c.box[0].lower() < p.delta_y);
    for (std::size_t i = 0; i < 5 && !straddles; ++i) {
      const double rel = full[i] > 0 ? width(c.box[i]) / full[i] : 0.0;
      if (rel > best_w) best_w = rel, best = i;
    }
    const double mid = 0.5 * (c.box[best].lower() + c.box[best].upper());
    Cell lo = c, hi = c;
    lo.box[best] = Interval(c.box[best].lower(), mid);
    hi.box[best] = Interval(mid, c.box[best].upper());
    lo.depth = hi.depth = c.depth + 1;
    queue.push_back(lo);
    queue.push_back(hi);
  }
  return r;
}

LoopProblem ismo_problem(const MotorDesign& d, const plants::MotorRigParams& plant, const IsmoParams& p,
                         const IsmoGains& gains, double ts, const IsmoCertificateOptions& o) {
  if (gains.P(0, 1) != gains.P(1, 0)) throw std::invalid_argument("ISMO certificate: P must be exactly symmetric");
  if (!(o.strip_exclude_e2 < p.delta_e2)) throw std::invalid_argument("ISMO certificate: strip_exclude_e2 >= delta_e2");
  const IsmoRule rule(d, p, gains);
  double e1_max = 0;
  {
    UpwardRounding up;
    // A point whose computed [e_m] contains 0 has |e_m| ≤ δ_y (plus the rounding of e_m ± δ_y), so the
    // true e1 ∈ [e_m] has |e1| ≤ 2 δ_y (1 + 2⁻⁴⁰) with room to spare.
    e1_max = 2.0 * p.delta_y * (1.0 + 0x1p-40);
  }
  ModelProblem mp;
  const Expr e1 = mp.state("e1", -e1_max, e1_max);
  const Expr e2 = mp.state("e2", -p.delta_e2, p.delta_e2);
  // A spec's excluded box lies strictly inside the state box: |e1| < e1_max (1 − 2⁻²⁰), |e2| < the band.
  const double e1_ex = e1_max * (1.0 - 0x1p-20);
  mp.exclude({{-e1_ex, e1_ex}, {-o.strip_exclude_e2, o.strip_exclude_e2}});
  const Expr alpha = mp.param("alpha", d.alpha_lo, d.alpha_hi);
  const Expr beta = mp.param("beta", d.beta_lo, d.beta_hi);
  const Expr alpha_hat = mp.param("alpha_hat", d.alpha_lo, d.alpha_hi);
  const Expr beta_hat = mp.param("beta_hat", d.beta_lo, d.beta_hi);
  const Expr omega_hat = mp.param("omega_hat", o.omega_hat_range(0), o.omega_hat_range(1));
  const IsmoBox box = ismo_region_box(d, plant, o);
  const Expr u = mp.param("u", box[4].lower(), box[4].upper());
  const Expr friction = d.friction_hi > d.friction_lo ? mp.param("T_S", d.friction_lo, d.friction_hi)
                                                      : mp.symbols()("T_S", d.friction_lo);
  // sign ω_d ∈ {0, 1} (ω_d ≥ 0 on the rig's cycle) as max(sign z, 0), z ∈ [−1, 1]: exactly the two values.
  const Expr z = mp.param("z_wd", -1.0, 1.0);
  auto& sym = mp.symbols();
  const Expr zero = plants::integer<Expr>(0);
  const Expr sign_wd = max(sign(z), zero);
  // The true rig driven by the applied torque u + T_S,nom sign ω_d, minus the observer's model with the
  // correction H_p e1 (h_s = 0 in the strip); the measurement noise enters through G.
  const Expr applied = u + sym("T_nom", d.friction_compensation) * sign_wd;
  const auto f = plants::motor_rig_drift(alpha, beta, friction, {zero, omega_hat + e2}, applied);
  const auto fo = plants::motor_rig_model(alpha_hat, beta_hat, {zero, omega_hat}, u);
  const Expr h1 = sym("Hp1", gains.Hp(0)), h2 = sym("Hp2", gains.Hp(1));
  mp.constrain(abs(applied) - sym("u_max", plant.torque_limit));
  const Eigen::Matrix2d G = rule.diffusion(ts);
  std::vector<std::vector<Expr>> g(2);
  for (int i = 0; i < 2; ++i)
    for (int j = 0; j < 2; ++j)
      g[static_cast<std::size_t>(i)].push_back(G(i, j) == 0 ? zero
                                                            : sym("G" + std::to_string(i + 1) + std::to_string(j + 1), G(i, j)));
  LoopProblem out;
  out.problem = mp.finish({f[0] - fo[0] - h1 * e1, f[1] - fo[1] - h2 * e1}, g, gains.P, Eigen::Vector2d(p.q, 0.0),
                          o.min_width);
  out.covers =
      "ISMO estimation error e = x - x^ where the measured output error [e_m] contains 0 (the rule sets h_s = 0): "
      "|e1| <= 2 delta_y, |e2| <= delta_e2 outside a band around e2 = 0, every alpha, beta, friction T_S, estimates "
      "alpha^, beta^, omega^ and applied torque within the limit, V = e^T P e / 2 with the robust observer P, "
      "G = [G_p, -H_p G_m sqrt(Ts)]; elsewhere the three-case rule gives L V < -q |e1| by construction (checked by "
      "the region paving)";
  out.ismo_region = [d, plant, p, gains, ts, o] { return pave_ismo_region(d, plant, p, gains, ts, o); };
  return out;
}

}  // namespace sliver::runtime
