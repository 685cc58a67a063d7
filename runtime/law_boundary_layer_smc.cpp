#include "runtime/law_boundary_layer_smc.hpp"

#include <stdexcept>

#include "synthesis/lyapunov.hpp"

namespace sliver::runtime {

namespace {

// The verified solution of AᵀH + HA = −I, exactly symmetric and proved positive definite.
Eigen::Matrix2d verified_lyapunov(const Eigen::Matrix2d& A, const std::string& name) {
  const LyapunovResult r = solve_lyapunov(A, Eigen::Matrix2d::Identity(), LyapunovForm::AtP_PA);
  if (!r.verified) throw std::invalid_argument(name + ": the Lyapunov equation's solution could not be verified");
  if (r.positive_definite != Certainty::proved)
    throw std::invalid_argument(name + ": the Lyapunov solution is not proved positive definite");
  Eigen::Matrix2d H = r.P;
  H(1, 0) = H(0, 1);  // the solver returns it exactly symmetric; keep that explicit
  return H;
}

}  // namespace

BoundaryLayerDesign make_boundary_layer_design(const plants::CartPendulumParams& plant, const Eigen::Matrix2d& Sigma,
                                               const Eigen::Matrix2d& Omega_star, double gamma3) {
  if (!(gamma3 > 0 && gamma3 <= 1)) throw std::invalid_argument("gamma3 must be in (0, 1]");
  BoundaryLayerDesign d;
  d.Sigma = Sigma;
  d.Omega_star = Omega_star;
  d.gamma3 = gamma3;
  const auto lin = plants::cart_pendulum_linear(plant);
  d.B2 = lin.B2;
  if (!(std::abs(d.B2.determinant()) > 0)) throw std::invalid_argument("B2 is singular");
  d.B2_inv = d.B2.inverse();
  d.Omega = -Sigma;
  d.Theta = lin.A_g - Sigma * Sigma;
  d.H1 = verified_lyapunov(Sigma, "H1 (Sigma)");
  d.H2 = verified_lyapunov(Omega_star, "H2 (Omega_star)");
  d.sqrt_lambda_min_H2 = std::sqrt(Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d>(d.H2).eigenvalues()(0));
  return d;
}

BoundaryLayerSmcLaw::BoundaryLayerSmcLaw(BoundaryLayerDesign design, BoundaryLayerGains gains, double reach_band,
                                         std::shared_ptr<SecondInput> second)
    : design_(std::move(design)), gains_(gains), reach_band_(reach_band), second_(std::move(second)) {
  plants::SymbolTable<double> sym;
  numbers_ = boundary_layer_numbers(design_, gains_, sym);
}

double BoundaryLayerSmcLaw::control(const StepInput& in) {
  s1_ = {in.y[0], in.y[1]};
  const auto& S = design_.Sigma;
  phi_ = {in.y[2] - (S(0, 0) * s1_[0] + S(0, 1) * s1_[1]), in.y[3] - (S(1, 0) * s1_[0] + S(1, 1) * s1_[1])};
  u_lin_ = boundary_layer_linear(numbers_, s1_, phi_);
  const auto u_nl = boundary_layer_nonlinear(numbers_, s1_, phi_);
  gamma_star_ = gains_.state_dependent ? boundary_layer_gamma_star(numbers_, s1_, phi_) : gains_.gamma;
  factor_ = boundary_layer_factor(numbers_, s1_, phi_);
  u_ = {u_lin_[0] + u_nl[0], u_lin_[1] + u_nl[1]};
  second_->value = u_[1];
  return u_[0];
}

void BoundaryLayerSmcLaw::log_values(double* out) const {
  const double v[] = {s1_[0], s1_[1], phi_[0], phi_[1], u_[0], u_[1], u_lin_[0], u_lin_[1], gamma_star_, factor_};
  std::copy(std::begin(v), std::end(v), out);
}

}  // namespace sliver::runtime
