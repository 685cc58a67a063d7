// The r-th order integrator chain with a bounded matched perturbation, the test plant of Levant's
// higher-order sliding controllers: S^(r) = d(t) + u, state x = (S, Ṡ, ..., S^(r−1)), 1 ≤ r ≤ 4,
// d(t) = a·sin(ω t) + b, so |d| ≤ |a| + |b| and |ḋ| ≤ |a| ω (the bound the super-twisting law needs
// when r = 1). Written once on the scalar type (plants/model_scalar.hpp).
#pragma once

#include <array>

#include "plants/model_scalar.hpp"

namespace sliver::plants {

struct IntegratorChainParams {
  int order = 2;             // r
  double amplitude = 0.5;    // a
  double frequency = 1.0;    // ω (rad/s)
  double bias = 0.0;         // b
  std::array<double, 4> x0 = {1.0, 0.0, 0.0, 0.0};
  double perturbation_bound() const { return std::fabs(amplitude) + std::fabs(bias); }
  double perturbation_rate_bound() const { return std::fabs(amplitude) * frequency; }
};

template <class S>
S chain_perturbation(const S& a, const S& w, const S& b, const S& t) {
  return a * sin(w * t) + b;
}

// dx for x = (S, ..., S^(r−1)): dx_i = x_{i+1}, dx_{r−1} = d + u.
template <class S>
void integrator_chain_drift(int r, const S* x, const S& d, const S& u, S* dx) {
  for (int i = 0; i + 1 < r; ++i) dx[i] = x[i + 1];
  dx[r - 1] = d + u;
}

}  // namespace sliver::plants
