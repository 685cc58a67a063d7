// Continuous sliding mode control with a boundary layer for the two-input cart pendulum of paper 003
// (plants/cart_pendulum.hpp), in the regular form of the linearised plant:
//   S1 = [y, θ],  φ = [ẏ, θ̇] − Σ S1,  Ṡ1 = Σ S1 + φ,  φ̇ = B2 u + Ω φ + Θ S1 + (nonlinear rest, disturbance),
//   Ω = −Σ, Θ = A_g − Σ² (A_g, B2 of the linearisation),
//   H1 Σ + Σᵀ H1 = −I,  Ω*ᵀ H2 + H2 Ω* = −I  (both solved and verified by synthesis' Lyapunov solver),
//   Q1 = ½ S1ᵀ H1 S1,  Q2 = ½ φᵀ H2 φ.
// u = u_L + u_NL with u_L = −B2⁻¹((Ω − γ3 Ω*) φ + Θ S1), so that the nominal φ̇ = γ3 Ω* φ + B2 u_NL, and
//  * state-dependent layer:
//      u_NL = −ρ B2⁻¹ H2 φ / (‖H2φ‖ + δ1‖S1‖ + δ2‖φ‖ + δ3 c),
//      ρ = (γ1*/σ)(η1‖H2φ‖ + η_y|y| + η_θ|θ| + η_s‖S1‖ + η0),
//      γ1* = γ1' + (γ1 − γ1') √Q1 / (√Q1 + a √Q2 + c √λ_min(H2) / √2);
//  * constant layer:
//      u_NL = −γ B2⁻¹ H2 φ (η1‖H2φ‖ + η_y|y| + η_θ|θ| + η0) / (σ‖H2φ‖ + δ).
// ‖·‖ is the Euclidean norm. The law is written once on the scalar S (double for the simulator, expr::Expr
// for the ultimate-bound certificate). docs/runtime.md lists the paper's numbers and every reading choice.
#pragma once

#include <Eigen/Dense>
#include <array>
#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "plants/cart_pendulum.hpp"
#include "plants/model_scalar.hpp"
#include "runtime/simulator.hpp"

namespace sliver::runtime {

// The linear part of the design (matrices in SI units of the regular form).
struct BoundaryLayerDesign {
  Eigen::Matrix2d Sigma;       // sliding dynamics of S1
  Eigen::Matrix2d Omega_star;  // target dynamics of φ
  double gamma3 = 0.1;         // share of Ω* given to the linear part (0, 1]
  Eigen::Matrix2d B2, B2_inv, Omega, Theta, H1, H2;
  double sqrt_lambda_min_H2 = 0;  // √λ_min(H2)
};

// Builds the design from the plant's linearisation; H1, H2 from the verified Lyapunov solver. Throws
// std::invalid_argument when a Lyapunov equation has no verified positive definite solution or B2 is
// singular.
BoundaryLayerDesign make_boundary_layer_design(const plants::CartPendulumParams& plant, const Eigen::Matrix2d& Sigma,
                                               const Eigen::Matrix2d& Omega_star, double gamma3);

struct BoundaryLayerGains {
  bool state_dependent = true;
  // ρ and the layer of the state-dependent law (paper 003's example).
  double gamma1 = 2.503, gamma1_prime = 2.212, a = 60.305, c = 1.0;
  double delta1 = 0.024, delta2 = 0.0, delta3 = 0.007;
  double sigma = 0.235;
  double eta1 = 7.375, eta_y = 0.601, eta_theta = 3.051, eta_s = 0.066, eta0 = 0.139;
  // The constant layer: gain γ and layer width δ.
  double gamma = 1.105, delta = 0.241;
};

template <class S>
using Mat2 = std::array<S, 4>;  // row-major 2 × 2

template <class S>
std::array<S, 2> mul(const Mat2<S>& A, const std::array<S, 2>& v) {
  return {A[0] * v[0] + A[1] * v[1], A[2] * v[0] + A[3] * v[1]};
}

template <class S>
S norm2(const std::array<S, 2>& v) {
  using std::sqrt;
  return sqrt(v[0] * v[0] + v[1] * v[1]);
}

// The numbers of the law as S (symbols for the verifier).
template <class S>
struct BoundaryLayerNumbers {
  Mat2<S> B2_inv, K_phi, Theta, H1, H2;  // K_phi = Ω − γ3 Ω*
  S gamma1, gamma1_prime, a, c, delta1, delta2, delta3, sigma, eta1, eta_y, eta_theta, eta_s, eta0, gamma, delta;
  S sqrt_lambda_h2;
  bool state_dependent;
};

template <class S>
Mat2<S> matrix_symbols(plants::SymbolTable<S>& sym, const std::string& name, const Eigen::Matrix2d& A) {
  return {sym(name + "_11", A(0, 0)), sym(name + "_12", A(0, 1)), sym(name + "_21", A(1, 0)), sym(name + "_22", A(1, 1))};
}

template <class S>
BoundaryLayerNumbers<S> boundary_layer_numbers(const BoundaryLayerDesign& d, const BoundaryLayerGains& g,
                                               plants::SymbolTable<S>& sym) {
  const Eigen::Matrix2d K_phi = d.Omega - d.gamma3 * d.Omega_star;
  return {matrix_symbols(sym, "B2inv", d.B2_inv), matrix_symbols(sym, "Kphi", K_phi), matrix_symbols(sym, "Theta", d.Theta),
          matrix_symbols(sym, "H1", d.H1), matrix_symbols(sym, "H2", d.H2), sym("gamma1", g.gamma1),
          sym("gamma1p", g.gamma1_prime), sym("a", g.a), sym("c", g.c), sym("delta1", g.delta1), sym("delta2", g.delta2),
          sym("delta3", g.delta3), sym("sigma", g.sigma), sym("eta1", g.eta1), sym("eta_y", g.eta_y),
          sym("eta_th", g.eta_theta), sym("eta_s", g.eta_s), sym("eta0", g.eta0), sym("gamma", g.gamma),
          sym("delta", g.delta), sym("sqrt_lh2", d.sqrt_lambda_min_H2), g.state_dependent};
}

// u_L = −B2⁻¹(K_phi φ + Θ S1).
template <class S>
std::array<S, 2> boundary_layer_linear(const BoundaryLayerNumbers<S>& n, const std::array<S, 2>& s1,
                                       const std::array<S, 2>& phi) {
  const auto kp = mul(n.K_phi, phi), ts = mul(n.Theta, s1);
  const auto u = mul(n.B2_inv, std::array<S, 2>{kp[0] + ts[0], kp[1] + ts[1]});
  return {-u[0], -u[1]};
}

// γ1* of the state-dependent law.
template <class S>
S boundary_layer_gamma_star(const BoundaryLayerNumbers<S>& n, const std::array<S, 2>& s1, const std::array<S, 2>& phi) {
  using std::sqrt;
  const auto h1s = mul(n.H1, s1), h2p = mul(n.H2, phi);
  const S two = plants::integer<S>(2);
  const S q1 = (s1[0] * h1s[0] + s1[1] * h1s[1]) / two;
  const S q2 = (phi[0] * h2p[0] + phi[1] * h2p[1]) / two;
  const S r1 = sqrt(q1);
  return n.gamma1_prime + (n.gamma1 - n.gamma1_prime) * r1 / (r1 + n.a * sqrt(q2) + n.c * n.sqrt_lambda_h2 / sqrt(two));
}

// The scalar k of u_NL = −k B2⁻¹ H2 φ (ρ / layer, or the constant law's factor).
template <class S>
S boundary_layer_factor(const BoundaryLayerNumbers<S>& n, const std::array<S, 2>& s1, const std::array<S, 2>& phi) {
  using std::abs;
  const S nh = norm2(mul(n.H2, phi));
  const S common = n.eta1 * nh + n.eta_y * abs(s1[0]) + n.eta_theta * abs(s1[1]) + n.eta0;
  if (n.state_dependent) {
    const S ns = norm2(s1);
    const S rho = boundary_layer_gamma_star(n, s1, phi) / n.sigma * (common + n.eta_s * ns);
    return rho / (nh + n.delta1 * ns + n.delta2 * norm2(phi) + n.delta3 * n.c);
  }
  return n.gamma * common / (n.sigma * nh + n.delta);
}

template <class S>
std::array<S, 2> boundary_layer_nonlinear(const BoundaryLayerNumbers<S>& n, const std::array<S, 2>& s1,
                                          const std::array<S, 2>& phi) {
  const S k = boundary_layer_factor(n, s1, phi);
  const auto v = mul(n.B2_inv, mul(n.H2, phi));
  return {-(k * v[0]), -(k * v[1])};
}

// Where the simulator's single input channel carries u1, the second input u2 travels here: the law
// writes it at each sample, the plant holds it over the sample period (zero-order hold, like u1).
struct SecondInput {
  double value = 0;
};

class BoundaryLayerSmcLaw : public Controller {
 public:
  BoundaryLayerSmcLaw(BoundaryLayerDesign design, BoundaryLayerGains gains, double reach_band,
                      std::shared_ptr<SecondInput> second);
  std::string name() const override { return "boundary-layer-smc"; }
  // y = [y, θ, ẏ, θ̇] (full state); returns u1 and writes u2 to the second input.
  double control(const StepInput& in) override;
  std::vector<std::string> log_names() const override {
    return {"s1_y", "s1_theta", "phi1", "phi2", "u1", "u2", "uL1", "uL2", "gamma1_star", "factor"};
  }
  void log_values(double* out) const override;
  bool has_sliding_variable() const override { return true; }
  double sliding_variable() const override { return std::hypot(phi_[0], phi_[1]); }  // ‖φ‖
  double sliding_band() const override { return reach_band_; }
  const BoundaryLayerDesign& design() const { return design_; }
  const BoundaryLayerGains& gains() const { return gains_; }

 private:
  BoundaryLayerDesign design_;
  BoundaryLayerGains gains_;
  BoundaryLayerNumbers<double> numbers_;
  double reach_band_;
  std::shared_ptr<SecondInput> second_;
  std::array<double, 2> s1_{}, phi_{}, u_{}, u_lin_{};
  double gamma_star_ = 0, factor_ = 0;
};

}  // namespace sliver::runtime
