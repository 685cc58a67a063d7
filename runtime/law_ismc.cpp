#include "runtime/law_ismc.hpp"

#include "numerics/rounding.hpp"
#include "runtime/linear_tools.hpp"

namespace sliver::runtime {

bool IsmcAmplitudes::active() const {
  for (IsmcCase c : cases)
    if (c != IsmcCase::none) return true;
  return false;
}

IsmcInputs ismc_inputs(const IsmcProblem& pr) {
  const Eigen::Index n = pr.x_hat.size();
  IsmcInputs in;
  in.x.resize(n);
  in.x_tilde.resize(n);
  in.xd_dot.resize(n);
  for (Eigen::Index i = 0; i < n; ++i) {
    in.x(i) = Interval(pr.x_hat(i)) + Interval(-pr.delta_xc(i), pr.delta_xc(i));
    in.x_tilde(i) = in.x(i) - pr.xd(i);
    in.xd_dot(i) = Interval(pr.xd_dot(i));
  }
  // kᵀx̂ is the applied feedback (a double sum, enclosed as an interval of its rounding). The matched
  // disturbance enters with the input, so 𝔹 occurs once per component.
  Interval kx(0.0);
  for (Eigen::Index i = 0; i < n; ++i) kx += Interval(pr.k(i)) * pr.x_hat(i);
  in.input = Interval(pr.u_ff) - kx + pr.matched_disturbance;
  return in;
}

IsmcAmplitudes ismc_amplitudes(const IsmcProblem& pr) {
  UpwardRounding up;
  return ismc_amplitudes(pr, ismc_inputs(pr));
}

IsmcAmplitudes ismc_amplitudes(const IsmcProblem& pr, const IsmcInputs& in) {
  UpwardRounding up;
  const Eigen::Index n = in.x_tilde.size();
  IsmcAmplitudes out;
  out.x_tilde = in.x_tilde;
  const IntervalVector& x = in.x;
  // Drift enclosure 𝔸[x] + 𝔹 [input] + [d] − ẋ_d.
  IntervalVector f(n);
  for (Eigen::Index i = 0; i < n; ++i) {
    Interval s = pr.B(i) * in.input - in.xd_dot(i);
    if (pr.disturbance.size() == n) s += pr.disturbance(i);
    for (Eigen::Index j = 0; j < n; ++j) s += pr.A(i, j) * x(j);
    f(i) = s;
  }
  // [V̇_a] = [x̃]ᵀ P f, as Σ_i (P[x̃])_i f_i.
  Interval vdot(0.0);
  IntervalVector px(n);
  for (Eigen::Index i = 0; i < n; ++i) {
    Interval s(0.0);
    for (Eigen::Index j = 0; j < n; ++j) s += Interval(pr.P(i, j)) * out.x_tilde(j);
    px(i) = s;
    vdot += s * f(i);
  }
  Interval rate(0.0);
  for (Eigen::Index i = 0; i < n; ++i) rate += Interval(pr.q(i)) * abs(out.x_tilde(i));
  out.c = -vdot - rate - pr.ito_trace;

  // [M] = (𝔹ᵀ P |[x̃]|)ᵀ, evaluated as 𝔹ᵀ (P |[x̃]|): each entry of 𝔹 then occurs once per M_j
  // (with 𝔹 = [0, [β]] the other order would use [β] twice and overestimate).
  const IntervalMatrix sam = signed_abs_matrix(out.x_tilde);
  out.m.resize(n);
  for (Eigen::Index j = 0; j < n; ++j) {
    Interval s(0.0);
    for (Eigen::Index k = 0; k < n; ++k) {
      Interval pk(0.0);
      for (Eigen::Index i = 0; i < n; ++i) pk += Interval(pr.P(k, i)) * sam(i, j);
      s += pr.B(k) * pk;
    }
    out.m(j) = s;
  }
  out.eta = Eigen::VectorXd::Zero(n);
  out.eta_range = IntervalVector::Constant(n, Interval(0.0));
  out.cases.assign(static_cast<std::size_t>(n), IsmcCase::none);
  out.sign_s.resize(n);
  for (Eigen::Index i = 0; i < n; ++i) out.sign_s(i) = definite_sign(out.x_tilde(i));
  bool any_definite = false;
  for (Eigen::Index i = 0; i < n; ++i)
    if (out.m(i).upper() < 0 || out.m(i).lower() > 0) any_definite = true;
  if (any_definite) {
    const auto pinv = pseudo_inverse_column(out.m);
    for (Eigen::Index i = 0; i < n; ++i) {
      const Interval prod = pinv(i) * out.c;
      if (out.m(i).upper() < 0) {
        out.eta(i) = prod.upper() + pr.epsilon;  // rounded up: only adds margin
        out.eta_range(i) = prod + pr.epsilon;
        out.cases[static_cast<std::size_t>(i)] = IsmcCase::negative;
      } else if (out.m(i).lower() > 0) {
        out.eta(i) = -((-prod.lower()) + pr.epsilon);  // rounded down
        out.eta_range(i) = prod - pr.epsilon;
        out.cases[static_cast<std::size_t>(i)] = IsmcCase::positive;
      }
    }
  }
  double us = 0.0;
  for (Eigen::Index i = 0; i < n; ++i) us += out.eta(i) * out.sign_s(i);  // exact: sign_s ∈ {−1, 0, 1}
  out.u_switch = us;
  return out;
}

IsmcProblem ismc_rig_problem(const MotorDesign& design, const IsmcParams& params) {
  UpwardRounding up;
  IsmcProblem pr;
  pr.A = IntervalMatrix(2, 2);
  pr.A(0, 0) = Interval(0.0);
  pr.A(0, 1) = Interval(1.0);
  pr.A(1, 0) = Interval(0.0);
  pr.A(1, 1) = Interval(design.alpha_lo, design.alpha_hi);
  pr.B = IntervalVector(2);
  pr.B(0) = Interval(0.0);
  pr.B(1) = Interval(design.beta_lo, design.beta_hi);
  pr.P = params.P;
  pr.k = params.k;
  pr.q = params.q;
  pr.epsilon = params.epsilon;
  pr.ito_trace = ito_trace_term(params.G_p, params.P);
  pr.delta_xc = params.delta_xc;
  return pr;
}

IsmcLaw::IsmcLaw(MotorDesign design, IsmcParams params, LuenbergerObserver observer)
    : design_(design), params_(params), observer_(std::move(observer)), base_(ismc_rig_problem(design_, params_)) {}

IsmcProblem IsmcLaw::problem_at(double t, const Eigen::Vector2d& x_hat) const {
  const auto ref = design_.reference(t);
  IsmcProblem pr = base_;
  pr.x_hat = x_hat;
  pr.xd = ref.xd;
  pr.xd_dot = ref.xd_dot;
  pr.u_ff = params_.S.dot(ref.w);
  // Friction mismatch d = B·δ, δ = T_S,nom sign ω_d − T_S sign ω, ω ∈ x̂2 + [Δx_c,2], T_S ∈ [T_S].
  UpwardRounding up;
  const Interval omega = Interval(x_hat(1)) + Interval(-params_.delta_xc(1), params_.delta_xc(1));
  const Interval friction = Interval(design_.friction_lo, design_.friction_hi);
  const Interval mismatch =
      Interval(design_.friction_compensation) * plants::sign_of(ref.xd(1)) - friction * sign(omega);
  pr.matched_disturbance = mismatch;
  return pr;
}

double IsmcLaw::control(const StepInput& in) {
  const Eigen::Vector2d x_hat = observer_.estimate().head<2>();
  const IsmcProblem pr = problem_at(in.t, x_hat);
  last_ = ismc_amplitudes(pr);
  reach_measure_ = 0;
  for (int i = 0; i < 2; ++i)
    reach_measure_ = std::max(reach_measure_, std::abs(x_hat(i) - pr.xd(i)) / params_.delta_xc(i));
  return pr.u_ff - params_.k.dot(x_hat) + last_.u_switch;
}

void IsmcLaw::hold(const StepInput& in, double applied) { observer_.advance(in.y[0], applied, in.sample_time); }

void IsmcLaw::log_values(double* out) const {
  out[0] = observer_.estimate()(0);
  out[1] = observer_.estimate()(1);
  out[2] = midpoint(last_.x_tilde(0));
  out[3] = midpoint(last_.x_tilde(1));
  out[4] = last_.eta(0);
  out[5] = last_.eta(1);
  out[6] = last_.u_switch;
}

std::vector<double> IsmcLaw::state_estimate() const { return {observer_.estimate()(0), observer_.estimate()(1)}; }

}  // namespace sliver::runtime
