// The differential-neural-network (DNN) observer of paper 001 (eq. 11) with its learning law (16):
//   dx̂/dt = A x̂ + W1 σ(x̂) + W2 φ(x̂) u + K1 e + K2 sign(e),   e = y − C x̂ (scalar output),
//   K2 = k P1⁻¹ Cᵀ, σ_i(x), φ_i(x) = a_i / (1 + b_i exp(−c_iᵀ x)).
// Learning law, W̃_j = W_j − W_j*, N_δ = (CᵀC + δI)⁻¹, z1 = σ(x̂), z2 = φ(x̂) u:
//   Ξ_j = P1 N_δ [Cᵀ e + (Cᵀ Λξ2⁻¹ C + Λ_j) N_δ P1 W̃_j z_j] z_jᵀ + 2 P2 x̂ z_jᵀ,
//   dW_j/dt = −k_j Ξ_j + (dk_j/dt) / (2 k_j) · W̃_j,
//   dk_j/dt = −2 k_j² |tr(W̃_jᵀ Ξ_j)| / (tr(W̃_jᵀ W̃_j) + c k_j [k_j − k_j,min]₊ + ε0)   (eq. 22).
// docs/runtime.md states how this reads the garbled printed law (signs, the common form used for W2).
// Integration: explicit Euler over `substeps` steps per sample with y and u held (the sign term makes
// the right-hand side discontinuous, so a higher-order rule gains nothing across its switches).
// Invariants: n ≤ 16 states, one output, one input; k_j ≥ 0 (a zero step size freezes W_j).
#pragma once

#include <Eigen/Dense>

namespace sliver::runtime {

// σ(x)_i = a_i / (1 + b_i exp(−c_iᵀ x)), one row of c per neuron.
struct SigmoidLayer {
  Eigen::VectorXd a, b;
  Eigen::MatrixXd c;  // neurons × states
  int size() const { return static_cast<int>(a.size()); }
  Eigen::VectorXd operator()(const Eigen::VectorXd& x) const;
  // The same layout for every neuron i: a_i = a, b_i = b, c_i = gain_i ∘ scale (neurons × n gains).
  static SigmoidLayer uniform(double a, double b, const Eigen::MatrixXd& c) {
    return {Eigen::VectorXd::Constant(c.rows(), a), Eigen::VectorXd::Constant(c.rows(), b), c};
  }
};

// The DNN model  dx/dt = A x + W1 σ(x) + W2 φ(x) u  (the nominal structure (6) of the paper).
struct DnnModel {
  Eigen::MatrixXd A;
  SigmoidLayer sigma, phi;
  Eigen::MatrixXd W1, W2;  // n × |σ|, n × |φ|
  Eigen::VectorXd rhs(const Eigen::VectorXd& x, double u) const {
    return A * x + W1 * sigma(x) + W2 * (phi(x) * u);
  }
};

struct DnnObserverParams {
  DnnModel nominal;          // A, σ, φ and the nominal weights W1*, W2*
  Eigen::RowVectorXd C;      // 1 × n
  Eigen::VectorXd K1;        // n: A − K1 C Hurwitz
  double k = 0.0;            // K2 = k P1⁻¹ Cᵀ, k ≥ 0
  Eigen::MatrixXd P1, P2;    // the positive definite solutions of the Riccati conditions (17)
  double delta = 0.1;        // δ of N_δ
  double lambda_xi2 = 1.0;   // Λξ2 (scalar output)
  Eigen::MatrixXd Lambda1, Lambda2;  // Λ1, Λ2 (n × n)
  double k1 = 0.0, k2 = 0.0;         // initial step sizes k_{j,0}; 0 freezes the weights
  double k1_min = 0.0, k2_min = 0.0; // k_{j,min} of (22)
  double c = 1.0, eps0 = 1e-6;       // c and ε0 of (22)
  Eigen::VectorXd x0;                // x̂(0)
  Eigen::MatrixXd W1_initial, W2_initial;  // W_j(0); empty: the nominal weights
  int substeps = 4;
};

class DnnObserver {
 public:
  explicit DnnObserver(DnnObserverParams p);
  const Eigen::VectorXd& estimate() const { return x_; }
  const Eigen::MatrixXd& W1() const { return W1_; }
  const Eigen::MatrixXd& W2() const { return W2_; }
  double k1() const { return k1_; }
  double k2() const { return k2_; }
  const Eigen::VectorXd& K2() const { return K2_; }
  const DnnObserverParams& params() const { return p_; }
  // dx̂/dt at the current estimate and weights, for output y and input u.
  Eigen::VectorXd estimate_rate(double y, double u) const;
  // One Euler step of length h of x̂, W1, W2, k1, k2 (y and u held).
  void step(double y, double u, double h);
  // Advances over one sample: `substeps` Euler steps of sample_time / substeps.
  void advance(double y, double u, double sample_time);

 private:
  DnnObserverParams p_;
  Eigen::MatrixXd N_;   // N_δ
  Eigen::MatrixXd M1_, M2_;  // (Cᵀ Λξ2⁻¹ C + Λ_j) N_δ P1
  Eigen::MatrixXd PN_;  // P1 N_δ
  Eigen::VectorXd K2_, x_;
  Eigen::MatrixXd W1_, W2_;
  double k1_, k2_;
};

}  // namespace sliver::runtime
