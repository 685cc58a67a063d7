#include "runtime/motor_certificates.hpp"

#include <cmath>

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
  ModelProblem mp;
  const Expr e1 = mp.state("e1", -o.error_half_width(0), o.error_half_width(0));
  const Expr e2 = mp.state("e2", -o.error_half_width(1), o.error_half_width(1));
  const Expr alpha = mp.param("alpha", d.alpha_lo, d.alpha_hi);
  const Expr beta = mp.param("beta", d.beta_lo, d.beta_hi);
  const Expr t = mp.param("t", 0.0, d.cycle.period);
  auto& sym = mp.symbols();
  const auto ref = d.cycle.at(sym, t);
  const IsmcPointSwitch<Expr> sw = ismc_point_switch(sym, d, ip, plant.process_noise, {e1, e2}, ref);
  // With S_1 = k1 (the flat feedforward), u_FF − kᵀx = r: the φ_d terms cancel exactly.
  const Expr u = sw.linear + sw.u_s;
  const auto f = plants::motor_rig_model(alpha, beta, {e1, e2 + ref.rate}, u);
  mp.constrain(sym("layer", sw.layer) - abs(sw.m));
  LoopProblem out;
  const Expr g = sym("g", plant.process_noise);
  out.problem = mp.finish({e2, f[1] - ref.acceleration}, {{plants::integer<Expr>(0)}, {g}}, ip.P, ip.q, o.min_width);
  out.covers =
      "tracking-error loop over one driving cycle with the point form of the switching law, outside the "
      "boundary layer |(P e)_2| < layer of [delta_xc]; friction mismatch and saturation not included";
  return out;
}

}  // namespace sliver::runtime
