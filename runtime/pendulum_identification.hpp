// Identification of the pendulum's Θ (plants/inverted_pendulum.hpp) from a recorded run, paper 002:
// the regression Y(t) Θ = τ(t) with
//   Y = [x̂3, −sin x̂1, x̂2² sin x̂1 cos x̂1 − x̂3 cos² x̂1],  τ = u cos x1 passed through the same filter,
// x̂1, x̂2, x̂3 the integral chain differentiator's (ICD, same ω, γ as the law's) estimates of x1, ẋ1, ẍ1
// from the recorded angle samples. The ICD is a low-pass filter H(s) (x̂1 = H x1, x̂3 = H ẍ1, a lag of
// about γ2 ω / γ1 = 15 ms): τ is filtered by the same H (a second ICD fed u cos x1, its first state),
// so both sides carry the same lag (exact for the linear terms, first order for the products).
// Sampling: a staircase angle would give x̂3 a ripple at the sampling frequency (|s² H| ≈ 1600 at
// 1 kHz times the steps x2·Ts) whose value at the sampling instants is a bias proportional to x2;
// so the angle is fed through a first-order hold one sample late (x1_{k−1} → x1_k over [t_k, t_k+1])
// and τ, piecewise constant with u, is held one sample late, both sides then delayed by Ts.
// Criterion (21): J(Θ) = Σ_i ½ (τ_i − Y_i Θ)². Fitted by DE/rand/1/bin (synthesis/
// differential_evolution.hpp) and, on the same rows, by linear least squares (Householder QR).
#pragma once

#include <Eigen/Dense>
#include <array>

#include "runtime/integral_chain_differentiator.hpp"
#include "runtime/simulator.hpp"
#include "synthesis/differential_evolution.hpp"

namespace sliver::runtime {

struct PendulumRegression {
  Eigen::MatrixXd Y;    // N × 3
  Eigen::VectorXd tau;  // N
  double criterion(const Eigen::Vector3d& theta) const { return 0.5 * (tau - Y * theta).squaredNorm(); }
};

struct RegressionOptions {
  double skip = 0.2;     // s: the filters' start-up transient left out (slowest pole 51 rad/s)
  int every = 10;        // one row every `every` samples
  IcdParams icd;         // the filter of τ (the law's differentiator)
};

// From a run recorded at every sample with the columns t, x1, u, x1_hat, x2_hat, x3_hat (the
// pendulum laws' logs). Throws std::invalid_argument when a column is missing or no row is left.
PendulumRegression pendulum_regression(const SimResult& run, double sample_time, const RegressionOptions& options);

Eigen::Vector3d least_squares_theta(const PendulumRegression& regression);

struct IdentificationResult {
  synthesis::DifferentialEvolutionResult de;
  Eigen::Vector3d theta;  // the DE optimum
  double criterion = 0;   // J at theta
};

IdentificationResult identify_theta_de(const PendulumRegression& regression, const Eigen::Vector3d& lower,
                                       const Eigen::Vector3d& upper, const synthesis::DifferentialEvolutionOptions& options);

}  // namespace sliver::runtime
