// Two-input cart pendulum of paper 003 (continuous SMC with a state-dependent boundary layer).
//
//   (M+m) ÿ + m l (θ̈ cos θ − θ̇² sin θ) = u1 + d1,
//   m (ÿ cos θ + l θ̈ − g sin θ)          = u2 + d2,
// y the cart position (m), θ the pendulum angle from upright (rad), u1 the force on the cart (N), u2
// the pivot input (N: the second equation is in force units, so u2 is a pivot torque divided by l).
// Disturbances d1 = a sin 2t, d2 = a cos θ sin 2t (N), a = 0.3; the model takes w = sin 2t as an
// input, so the verifier can let w range over [−1, 1] (every t).
// State x = [y, θ, ẏ, θ̇]. Solving the two equations for the accelerations (the mass matrix has
// determinant m l (M + m sin²θ) > 0):
//   ÿ = (r1 − cos θ r2) / (M + m sin²θ),   θ̈ = ((M+m) r2 − m cos θ r1) / (m l (M + m sin²θ)),
//   r1 = u1 + d1 + m l θ̇² sin θ,  r2 = u2 + d2 + m g sin θ.
// Linearised at the origin: [ÿ, θ̈] = A_g [y, θ] + B2 u with A_g = [[0, −m g/M], [0, (M+m) g/(M l)]],
// B2 = [[1/M, −1/M], [−1/(M l), (M+m)/(m M l)]].
// Written once on the scalar S (plants/model_scalar.hpp): double for the simulator, expr::Expr for the
// verifier.
#pragma once

#include <Eigen/Dense>
#include <array>
#include <cmath>

#include "plants/model_scalar.hpp"

namespace sliver::plants {

struct CartPendulumParams {
  double cart_mass = 0.235;          // M (kg)
  double pendulum_mass = 0.134;      // m (kg)
  double length = 0.281;             // l (m)
  double gravity = 9.81;             // g (m/s²)
  double disturbance = 0.3;          // a of d1 = a sin 2t, d2 = a cos θ sin 2t (N)
  double disturbance_frequency = 2;  // rad/s of sin(2t)
};

// The numbers of the model as S (symbols for the verifier).
template <class S>
struct CartPendulumNumbers {
  S M, m, l, g, a;
};

template <class S>
CartPendulumNumbers<S> cart_pendulum_numbers(const CartPendulumParams& p, SymbolTable<S>& sym) {
  return {sym("M", p.cart_mass), sym("m", p.pendulum_mass), sym("l", p.length), sym("g", p.gravity),
          sym("d_amp", p.disturbance)};
}

// [ÿ, θ̈] at angle θ, rate θ̇, inputs u, disturbance phase w = sin 2t.
template <class S>
std::array<S, 2> cart_pendulum_accelerations(const CartPendulumNumbers<S>& n, const S& theta, const S& theta_dot,
                                             const std::array<S, 2>& u, const S& w) {
  using std::cos;
  using std::sin;
  const S s = sin(theta), c = cos(theta);
  const S r1 = u[0] + n.a * w + n.m * n.l * theta_dot * theta_dot * s;
  const S r2 = u[1] + n.a * c * w + n.m * n.g * s;
  const S den = n.M + n.m * s * s;
  return {(r1 - c * r2) / den, ((n.M + n.m) * r2 - n.m * c * r1) / (n.m * n.l * den)};
}

// dx/dt for x = [y, θ, ẏ, θ̇] (double).
inline std::array<double, 4> cart_pendulum_drift(const CartPendulumParams& p, const double* x,
                                                 const std::array<double, 2>& u, double t) {
  SymbolTable<double> sym;
  const auto n = cart_pendulum_numbers(p, sym);
  const auto a = cart_pendulum_accelerations(n, x[1], x[3], u, std::sin(p.disturbance_frequency * t));
  return {x[2], x[3], a[0], a[1]};
}

// The linearisation at the origin: [ÿ, θ̈] ≈ A_g [y, θ] + B2 u.
struct CartPendulumLinear {
  Eigen::Matrix2d A_g;  // gravity block
  Eigen::Matrix2d B2;   // input matrix
};

inline CartPendulumLinear cart_pendulum_linear(const CartPendulumParams& p) {
  const double M = p.cart_mass, m = p.pendulum_mass, l = p.length, g = p.gravity;
  CartPendulumLinear out;
  out.A_g << 0.0, -m * g / M, 0.0, (M + m) * g / (M * l);
  out.B2 << 1.0 / M, -1.0 / M, -1.0 / (M * l), (M + m) / (m * M * l);
  return out;
}

}  // namespace sliver::plants
