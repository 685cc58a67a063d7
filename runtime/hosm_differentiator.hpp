// Levant's arbitrary-order robust exact differentiator, sampled. Order n (1..5), L the Lipschitz
// constant of the n-th derivative of the input f (a bound on |f^(n+1)|). State z_0..z_n estimates
// f, f', ..., f^(n). Continuous law (Levant 2003, recursive form):
//   v_0 = −λ_n L^{1/(n+1)} ⌈z_0 − f⌋^{n/(n+1)} + z_1,
//   v_k = −λ_{n−k} L^{1/(n−k+1)} ⌈z_k − v_{k−1}⌋^{(n−k)/(n−k+1)} + z_{k+1},  0 < k < n,
//   v_n = −λ_0 L sign(z_n − v_{n−1}),   ż_k = v_k,
// with Levant's gains (λ_0..λ_5) = 1.1, 1.5, 2, 3, 5, 8. Two discretisations with step τ (the sampling
// step): explicit Euler z_k ← z_k + τ v_k, and the homogeneous one of Livne & Levant (2014) that adds
// the Taylor terms Σ_{j=2}^{n−k} τ^j/j! z_{k+j} to each z_k (keeps the discrete system homogeneous, so
// Levant's asymptotic accuracy |z_k − f^(k)| ≤ μ_k τ^{n−k+1} holds; Euler only keeps it for the last
// derivatives). Invariant: 1 ≤ order ≤ 5, L > 0, τ > 0.
#pragma once

#include <array>
#include <string>

namespace sliver::runtime {

enum class DifferentiatorScheme { euler, taylor };

// "euler" or "taylor"; throws std::invalid_argument otherwise.
DifferentiatorScheme differentiator_scheme(const std::string& name);
std::string differentiator_scheme_name(DifferentiatorScheme scheme);

// Levant's λ_k, k = 0..5.
constexpr std::array<double, 6> kLevantLambdas = {1.1, 1.5, 2.0, 3.0, 5.0, 8.0};

class HosmDifferentiator {
 public:
  static constexpr int kMaxOrder = 5;
  HosmDifferentiator(int order, double lipschitz, DifferentiatorScheme scheme);
  int order() const { return n_; }
  double lipschitz() const { return L_; }
  DifferentiatorScheme scheme() const { return scheme_; }
  // Sets z_0 = f0 and z_k = higher[k] for 1 ≤ k ≤ n (higher[0] is ignored; all zero when omitted).
  void reset(double f0, const std::array<double, kMaxOrder + 1>& higher = {});
  // One sample: measurement f at t_k, step τ to t_{k+1}; returns nothing, z() holds the estimates at
  // t_{k+1}. The estimates used at t_k (before the step) are those z() held before the call.
  void step(double f, double tau);
  double z(int k) const { return z_[static_cast<std::size_t>(k)]; }
  const std::array<double, kMaxOrder + 1>& state() const { return z_; }

 private:
  int n_;
  double L_;
  DifferentiatorScheme scheme_;
  std::array<double, kMaxOrder + 1> z_{};
  std::array<double, kMaxOrder + 1> gain_{}, power_{};  // λ_{n−k} L^{1/(n−k+1)}, (n−k)/(n−k+1)
};

}  // namespace sliver::runtime
