#include "runtime/observer_ismo.hpp"

#include <algorithm>
#include <cmath>

#include "numerics/eigen_interval.hpp"
#include "numerics/rounding.hpp"
#include "runtime/linear_tools.hpp"

namespace sliver::runtime {

IsmoMonitor::IsmoMonitor(MotorDesign design, IsmoParams params)
    : design_(design), params_(params), x_(params.x0), alpha_(params.alpha0), beta_(params.beta0) {
  Hp_ = place_motor_observer(design_.alpha_nominal, params_.pole, params_.pole);
  Eigen::Matrix2d a_tilde = motor_A(design_.alpha_nominal);
  a_tilde.col(0) -= Hp_;  // Â − H_p C with C = [1, 0]
  P_ = lyapunov_AtP_PA(a_tilde, params_.Q);
  pinv_ct_ = P_.inverse().col(0);  // P⁻¹ Cᵀ
}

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
  double sgn = 0.0;
  {
    UpwardRounding up;
    const Interval em = Interval(e_m_) + Interval(-params_.delta_y, params_.delta_y);
    sgn = definite_sign(em);
    IntervalVector e(2), x(2);
    e(0) = em;
    e(1) = Interval(-params_.delta_e2, params_.delta_e2);
    x(0) = Interval(x_(0)) + e(0);
    x(1) = Interval(x_(1)) + e(1);
    // (Â − H_p C)[e] + (𝔸 − Â)[x] + (𝔹 − B̂)u + [d]
    const Interval alpha_err = Interval(design_.alpha_lo, design_.alpha_hi) - alpha_;
    const Interval beta_box(design_.beta_lo, design_.beta_hi);
    const Interval beta_err = beta_box - beta_;
    const Interval friction(design_.friction_lo, design_.friction_hi);
    const Interval d2 =
        beta_box * (Interval(design_.friction_compensation) * plants::sign_of(ref.xd(1)) - friction * sign(x(1)));
    Interval f0 = -Interval(Hp_(0)) * e(0) + e(1);
    Interval f1 = -Interval(Hp_(1)) * e(0) + Interval(alpha_) * e(1) + alpha_err * x(1) + beta_err * u + d2;
    const Interval pe0 = Interval(P_(0, 0)) * e(0) + Interval(P_(0, 1)) * e(1);
    const Interval pe1 = Interval(P_(1, 0)) * e(0) + Interval(P_(1, 1)) * e(1);
    const Interval vdot = pe0 * f0 + pe1 * f1;
    // T = ½ tr(GᵀPG), G = [G_p, −H_p G_m √Ts]: the sampled sensor noise of standard deviation G_m
    // acts like white noise of intensity G_m² Ts.
    Eigen::MatrixXd G(2, 2);
    const double gm = params_.measurement_noise * std::sqrt(ts);
    G << 0.0, -Hp_(0) * gm, params_.process_noise, -Hp_(1) * gm;
    const Interval trace = ito_trace_term(G, P_);
    const Interval m = -(em * static_cast<double>(sgn));
    const Interval c = -vdot - Interval(params_.q) * abs(em) - trace;
    h_s_ = 0.0;
    if (m.upper() < 0) {
      const Interval prod = c / m;  // [M]⁺ = 1/[M] for one output
      h_s_ = prod.upper() + params_.epsilon;
    }
  }
  // Implementability: no negative injection, at most h_max, and no overshoot of e_m in one sample.
  const double one_step = std::abs(e_m_) / (std::abs(pinv_ct_(0)) * ts);
  h_s_ = std::clamp(h_s_, 0.0, std::min(params_.h_max, one_step));

  const Eigen::Vector2d injection = Hp_ * e_m_ + pinv_ct_ * (h_s_ * sgn);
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
