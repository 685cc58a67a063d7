// The tutorial plant of paper 004 (Plestan, Shtessel, Brégeault, Poznyak 2010): σ̇ = Ψ(t) + Γ·u with
// Γ = 1, σ(0) = 10. The paper only plots Ψ (bounded, time varying, up to about 300): sliver uses the
// documented smooth profile
//   Ψ(t) = 100 + 150·sin(2π t / 100) + 50·sin(2π t / 20),
// which reaches its maximum 300 at t = 25 s (+100 k), its minimum −100 at t = 75 s (+100 k), changes
// sign, and has |dΨ/dt| ≤ 3π + 5π ≈ 25.1 per second.
#pragma once

#include <cmath>
#include <numbers>

namespace sliver::plants {

struct AdaptiveTutorialParams {
  double sigma0 = 10.0;  // σ(0)
  double gamma = 1.0;    // Γ (the paper's tutorial uses Γ = 1)
  double psi_bias = 100.0, psi_slow = 150.0, psi_fast = 50.0;  // Ψ profile amplitudes
  double slow_period = 100.0, fast_period = 20.0;              // s
  double psi_bound() const { return psi_bias + psi_slow + psi_fast; }  // Ψ_M = 300
};

inline double tutorial_psi(const AdaptiveTutorialParams& p, double t) {
  constexpr double two_pi = 2.0 * std::numbers::pi;
  return p.psi_bias + p.psi_slow * std::sin(two_pi * t / p.slow_period) +
         p.psi_fast * std::sin(two_pi * t / p.fast_period);
}

}  // namespace sliver::plants
