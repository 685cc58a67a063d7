#include "runtime/observer_ismo.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "numerics/eigen_interval.hpp"
#include "numerics/rounding.hpp"
#include "runtime/linear_tools.hpp"
#include "synthesis/robust_lyapunov.hpp"

namespace sliver::runtime {

IsmoGains ismo_robust_gains(const MotorDesign& d, const Eigen::Matrix2d& Q, double gain_weight) {
  RobustLyapunovProblem problem;
  const Eigen::MatrixXd C = (Eigen::MatrixXd(1, 2) << 1.0, 0.0).finished();
  problem.a = point_vertices({motor_A(d.alpha_lo), motor_A(d.alpha_hi)});
  problem.c = point_vertices({C, C});
  problem.q = point_vertices({Eigen::MatrixXd(Q)})[0];
  RobustLyapunovOptions options;
  options.gain_weight = gain_weight;
  const RobustLyapunovResult r = robust_lyapunov(problem, options);
  if (!r.proved) throw std::invalid_argument("ISMO: no robust observer gain proved over [alpha] (" + r.reason + ")");
  IsmoGains g;
  g.P = r.p;
  g.Hp = r.gain.col(0);
  g.margin = r.margin;
  return g;
}

IsmoRule::IsmoRule(const MotorDesign& design, const IsmoParams& params, const IsmoGains& gains)
    : design_(design), params_(params), gains_(gains) {
  if (gains.P(0, 1) != gains.P(1, 0)) throw std::invalid_argument("ISMO: P must be exactly symmetric");
  kappa_ = gains_.P.inverse().col(0);  // P⁻¹ Cᵀ
  UpwardRounding up;
  // The injection κ h sign enters eᵀPė as −(eᵀPκ) h sign: with κ computed in double, Pκ is only near
  // Cᵀ, so it is enclosed instead of assumed.
  r0_ = Interval(gains_.P(0, 0)) * kappa_(0) + Interval(gains_.P(0, 1)) * kappa_(1);
  r1_ = Interval(gains_.P(1, 0)) * kappa_(0) + Interval(gains_.P(1, 1)) * kappa_(1);
}

Eigen::Matrix2d IsmoRule::diffusion(double ts) const {
  // The sampled sensor noise of standard deviation G_m acts like white noise of intensity G_m² Ts.
  const double gm = params_.measurement_noise * std::sqrt(ts);
  Eigen::Matrix2d G;
  G << 0.0, -gains_.Hp(0) * gm, params_.process_noise, -gains_.Hp(1) * gm;
  return G;
}

IsmoRuleOutput IsmoRule::operator()(const IsmoRuleInputs& in, double ts) const {
  IsmoRuleOutput out;
  const Interval em = in.e_m + Interval(-params_.delta_y, params_.delta_y);
  out.em = em;
  out.sign = definite_sign(em);
  const Interval e0 = em, e1(-params_.delta_e2, params_.delta_e2);
  const Interval x1 = in.omega_hat + e1;
  // (Â − H_p C)[e] + (𝔸 − Â)[x] + (𝔹 − B̂)u + [d]
  const Interval alpha_err = Interval(design_.alpha_lo, design_.alpha_hi) - in.alpha_hat;
  const Interval beta_box(design_.beta_lo, design_.beta_hi);
  const Interval beta_err = beta_box - in.beta_hat;
  const Interval friction(design_.friction_lo, design_.friction_hi);
  const Interval d2 = beta_box * (Interval(design_.friction_compensation) * in.sign_wd - friction * sign(x1));
  const Interval f0 = -Interval(gains_.Hp(0)) * e0 + e1;
  const Interval f1 = -Interval(gains_.Hp(1)) * e0 + in.alpha_hat * e1 + alpha_err * x1 + beta_err * in.u + d2;
  const Interval pe0 = Interval(gains_.P(0, 0)) * e0 + Interval(gains_.P(0, 1)) * e1;
  const Interval pe1 = Interval(gains_.P(1, 0)) * e0 + Interval(gains_.P(1, 1)) * e1;
  const Interval vdot = pe0 * f0 + pe1 * f1;
  const Interval trace = ito_trace_term(diffusion(ts), gains_.P);
  out.m = -((r0_ * e0 + r1_ * e1) * static_cast<double>(out.sign));
  out.c = -vdot - Interval(params_.q) * abs(em) - trace;
  if (out.m.upper() < 0) out.h = (out.c / out.m).upper() + params_.epsilon;  // [M]⁺ = 1/[M] for one output
  return out;
}

double IsmoRule::clip(double e_m, double ts) const {
  return std::min(params_.h_max, std::abs(e_m) / (std::abs(kappa_(0)) * ts));
}

IsmoMonitor::IsmoMonitor(MotorDesign design, IsmoParams params)
    : design_(design),
      params_(params),
      gains_(ismo_robust_gains(design_, params_.Q, params_.gain_weight)),
      rule_(design_, params_, gains_),
      x_(params.x0),
      alpha_(params.alpha0),
      beta_(params.beta0) {}

void IsmoMonitor::log_values(double* out) const {
  out[0] = x_(0);
  out[1] = x_(1);
  out[2] = alpha_;
  out[3] = beta_;
  out[4] = h_s_;
  out[5] = e_m_;
}

void IsmoMonitor::advance(const StepInput& in, double u) {
  const double ts = in.sample_time;
  e_m_ = in.y[0] - x_(0);
  const auto ref = design_.reference(in.t);
  IsmoRuleOutput r;
  {
    UpwardRounding up;
    r = rule_({Interval(e_m_), Interval(x_(1)), Interval(alpha_), Interval(beta_), Interval(u),
               Interval(plants::sign_of(ref.xd(1)))},
              ts);
  }
  // Implementability: no negative injection, at most h_max, and no overshoot of e_m in one sample.
  h_s_ = std::clamp(r.h, 0.0, rule_.clip(e_m_, ts));
  const double sgn = static_cast<double>(r.sign);

  const Eigen::Vector2d injection = gains_.Hp * e_m_ + rule_.kappa() * (h_s_ * sgn);
  const Eigen::Matrix2d a_hat = motor_A(alpha_);
  const Eigen::Vector2d b_hat = motor_B(beta_);
  auto f = [&](const Eigen::Vector2d& z) -> Eigen::Vector2d { return a_hat * z + b_hat * u + injection; };
  const Eigen::Vector2d k1 = f(x_);
  const Eigen::Vector2d k2 = f(x_ + 0.5 * ts * k1);
  const Eigen::Vector2d k3 = f(x_ + 0.5 * ts * k2);
  const Eigen::Vector2d k4 = f(x_ + ts * k3);
  const double omega_hat = x_(1);
  x_ += ts / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);

  // Parameter stage.
  nu_filtered_ += ts / params_.filter_time * (injection(1) - nu_filtered_);
  // Normalised gradient in box-scaled coordinates (s_α, s_β the box widths).
  const double sa = design_.alpha_hi - design_.alpha_lo, sb = design_.beta_hi - design_.beta_lo;
  const double norm = params_.nu0 * params_.nu0 + sa * sa * omega_hat * omega_hat + sb * sb * u * u;
  alpha_ += ts * params_.gamma * sa * sa * omega_hat * nu_filtered_ / norm;
  beta_ += ts * params_.gamma * sb * sb * u * nu_filtered_ / norm;
  alpha_ = std::clamp(alpha_, design_.alpha_lo, design_.alpha_hi);
  beta_ = std::clamp(beta_, design_.beta_lo, design_.beta_hi);
}

}  // namespace sliver::runtime
