#include "runtime/motor_certificates.hpp"

#include <cmath>
#include <stdexcept>

#include "numerics/rounding.hpp"

#include "runtime/law_state_feedback.hpp"
#include "runtime/model_problem.hpp"

namespace sliver::runtime {

using expr::Expr;

LoopProblem state_feedback_problem(const MotorDesign& d, const plants::MotorRigParams& plant, const Eigen::Vector2d& k,
                                   const Eigen::Matrix2d& P, const Eigen::Vector2d& q,
                                   const MotorCertificateOptions& o) {
  ModelProblem mp;
  const Expr x1 = mp.state("x1", -o.state_half_width(0), o.state_half_width(0));
  const Expr x2 = mp.state("x2", -o.state_half_width(1), o.state_half_width(1));
  mp.exclude({{-o.exclude_half_width(0), o.exclude_half_width(0)}, {-o.exclude_half_width(1), o.exclude_half_width(1)}});
  const Expr alpha = mp.param("alpha", d.alpha_lo, d.alpha_hi);
  const Expr beta = mp.param("beta", d.beta_lo, d.beta_hi);
  auto& sym = mp.symbols();
  const Expr friction = d.friction_hi > d.friction_lo ? mp.param("T_S", d.friction_lo, d.friction_hi)
                                                      : sym("T_S", d.friction_lo);
  const std::array<Expr, 2> x{x1, x2};
  // Regulation: w = 0, so u_FF = S·w = 0, and sign(ω_d) = 0 removes the friction compensation.
  const Expr u = state_feedback_command<Expr>(plants::integer<Expr>(0), {sym("k1", k(0)), sym("k2", k(1))}, x);
  const auto f = plants::motor_rig_drift(alpha, beta, friction, x, u);
  const Expr g = sym("g", plant.process_noise);
  mp.constrain(abs(u) - sym("u_max", plant.torque_limit));
  LoopProblem out;
  out.problem = mp.finish({f[0], f[1]}, {{plants::integer<Expr>(0)}, {g}}, P, q, o.min_width);
  out.covers =
      "regulation loop dx = (A(alpha) x + B(beta)(-k^T x - T_S sign x2)) dt + G_p dw for every alpha, beta, T_S "
      "of the box, V = x^T P x / 2, outside the excluded box around 0, where |k^T x| <= torque limit";
  return out;
}

LoopProblem ismc_problem(const MotorDesign& d, const plants::MotorRigParams& plant, const IsmcParams& ip,
                         const MotorCertificateOptions& o) {
  if (ip.P(0, 1) != ip.P(1, 0)) throw std::invalid_argument("ISMC certificate: P must be exactly symmetric");
  if (ip.S(0) != ip.k(0)) throw std::invalid_argument("ISMC certificate: S_1 must equal k1 (flat feedforward)");
  if (!(ip.epsilon > 0)) throw std::invalid_argument("ISMC certificate: epsilon must be positive (strict decrease)");
  // The bounds that make the three cases of the region argument cover every point (ismc_region.hpp).
  const IsmcStripBounds sb = ismc_strip_bounds(ip);
  const IsmcRegionOptions ro;  // the region's ê box: the strip's states must cover ê + [Δx_c]
  for (int i = 0; i < 2; ++i)
    if (!(o.error_half_width(i) >= ro.error_half_width(i)))
      throw std::invalid_argument("ISMC certificate: the strip's error box must contain the region's");
  for (int i = 0; i < 2; ++i)
    if (!(o.ismc_exclude_half_width(i) > sb.near[static_cast<std::size_t>(i)]))
      throw std::invalid_argument("ISMC certificate: the excluded box must contain |x̃_i| ≤ 2 δ_i (with rounding)");
  ModelProblem mp;
  // The true tracking error x̃ = ê + o, o ∈ [Δx_c], over the estimate's error box enlarged by [Δx_c].
  const Expr e1 = mp.state("e1", -(o.error_half_width(0) + 2 * ip.delta_xc(0)), o.error_half_width(0) + 2 * ip.delta_xc(0));
  const Expr e2 = mp.state("e2", -(o.error_half_width(1) + 2 * ip.delta_xc(1)), o.error_half_width(1) + 2 * ip.delta_xc(1));
  const auto& ex = o.ismc_exclude_half_width;
  mp.exclude({{-ex(0), ex(0)}, {-ex(1), ex(1)}});
  const Expr alpha = mp.param("alpha", d.alpha_lo, d.alpha_hi);
  const Expr beta = mp.param("beta", d.beta_lo, d.beta_hi);
  const Expr t = mp.param("t", 0.0, d.cycle.period);
  auto& sym = mp.symbols();
  const auto ref = d.cycle.at(sym, t);
  // Bounds rounded up (exact doubles then enter as exact constants), with the point law's rounding.
  const double layer = sb.layer, offset = sb.offset;
  const Expr k1 = sym("k1", ip.k(0)), k2 = sym("k2", ip.k(1));
  const Expr m = sym("p12", ip.P(0, 1)) * e1 + sym("p22", ip.P(1, 1)) * e2;
  // r = u_FF − kᵀx at the true state (S_1 = k1 cancels φ_d); the law applies u_FF − kᵀx̂ = r + kᵀo.
  const Expr r = -(k1 * e1) - k2 * e2 + (sym("S2", ip.S(1)) - k2) * ref.rate + sym("S3", ip.S(2)) * ref.acceleration;
  const Expr compensation = sym("T_nom", d.friction_compensation) * sign(ref.rate);
  const Expr sm = sign(m), sw = sign(e2 + ref.rate);
  // m·(worst input): sup over o of m β kᵀo = β |m| Σ|k_i|δ_i, sup over T_S of −m β T_S sign ω
  // = β |m| max(−T_lo sign(m) sign ω, −T_hi sign(m) sign ω): both written as m · sign(m) · (...).
  const Expr worst = sm * (sym("K_o", offset) + max(-(sym("T_lo", d.friction_lo) * sm * sw),
                                                     -(sym("T_hi", d.friction_hi) * sm * sw)));
  const Expr u = r + compensation + worst;
  const auto f = plants::motor_rig_model(alpha, beta, {e1, e2 + ref.rate}, u);
  mp.constrain(abs(m) - sym("layer", layer));
  // |u_FF − kᵀx̂ + T_S,nom sign ω_d| ≤ limit (the strip boxes of the region check) implies this.
  mp.constrain(abs(r + compensation) - sym("u_max", plant.torque_limit) - sym("K_o", offset));
  LoopProblem out;
  const Expr g = sym("g", plant.process_noise);
  out.problem = mp.finish({e2, f[1] - ref.acceleration}, {{plants::integer<Expr>(0)}, {g}}, ip.P, ip.q, o.min_width);
  out.covers =
      "ISMC tracking error x~ = x - x_d over one driving cycle inside the strip |(P x~)_2| <= 2 w where the law sets "
      "u_S = 0: u = u_FF - k^T x^ with x^ - x in [delta_xc], friction T_S in its box, every alpha, beta, |torque| <= "
      "limit, outside the excluded box around 0; elsewhere the three-case rule gives the condition by construction "
      "(checked by the region paving)";
  out.region = [d, ip, ro] { return pave_ismc_region(d, ip, ro); };
  return out;
}

}  // namespace sliver::runtime
