// The Furuta (rotary inverted) pendulum of the DNN-observer example of paper 001.
//
// State x = [α, α̇, θ, θ̇]: pendulum angle from the hanging-down position and its rate (rad, rad/s),
// arm angle and rate (rad, rad/s); input u the motor voltage (V); only x4 = θ̇ is measured.
// The paper's own equations are garbled and give no numbers, so the model is the Lagrangian model of
// Cazzolato and Prime ("On the dynamics of the Furuta pendulum", J. Control Sci. Eng., 2011) for a
// uniform-rod arm and pendulum without products of inertia, with the rod masses and lengths and the
// DC motor of the Quanser QUBE-Servo 2 (docs/runtime.md lists each value and its source):
//   M(α) [θ̈; α̈] = [τ − D_r θ̇ − 2 J sinα cosα θ̇ α̇ + m_p L_r l sinα α̇²;
//                   −D_p α̇ + J sinα cosα θ̇² − m_p g l sinα],
//   M = [[J_r + m_p L_r² + J sin²α, m_p L_r l cosα], [m_p L_r l cosα, J]],  J = J_p + m_p l²,
//   l = L_p/2, J_p = m_p L_p²/12, J_r = m_r L_r²/3, τ = k_m (u − k_m θ̇)/R_m.
// Written once on the scalar type (plants/model_scalar.hpp).
#pragma once

#include <array>
#include <cmath>

#include "plants/model_scalar.hpp"

namespace sliver::plants {

struct FurutaParams {
  double arm_mass = 0.095;          // m_r (kg)
  double arm_length = 0.085;        // L_r (m)
  double pendulum_mass = 0.024;     // m_p (kg)
  double pendulum_length = 0.129;   // L_p (m)
  double arm_damping = 0.0015;      // D_r (N·m·s/rad), a choice (no published value used)
  double pendulum_damping = 0.0005; // D_p (N·m·s/rad), a choice
  double motor_resistance = 8.4;    // R_m (Ω)
  double motor_constant = 0.042;    // k_m = k_t (V·s/rad = N·m/A)
  double gravity = 9.81;            // g (m/s²)
};

// dx/dt for voltage u. The mass matrix is positive definite (det ≥ J_r·J > 0).
template <class S>
std::array<S, 4> furuta_drift(const FurutaParams& p, SymbolTable<S>& sym, const std::array<S, 4>& x, const S& u) {
  const S mp = sym("m_p", p.pendulum_mass), Lr = sym("L_r", p.arm_length);
  const S l = sym("l", 0.5 * p.pendulum_length);
  const S J = sym("J", p.pendulum_mass * p.pendulum_length * p.pendulum_length / 3.0);  // J_p + m_p l²
  const S Jr = sym("J_r", p.arm_mass * p.arm_length * p.arm_length / 3.0);
  const S Dr = sym("D_r", p.arm_damping), Dp = sym("D_p", p.pendulum_damping);
  const S km = sym("k_m", p.motor_constant), Rm = sym("R_m", p.motor_resistance), g = sym("g", p.gravity);
  using std::cos;  // double: std::cos; expr::Expr: expr::cos by argument-dependent lookup
  using std::sin;
  const S sa = sin(x[0]), ca = cos(x[0]);
  const S m11 = Jr + mp * Lr * Lr + J * sa * sa;
  const S m12 = mp * Lr * l * ca;
  const S tau = km * (u - km * x[3]) / Rm;
  const S two = integer<S>(2);
  const S r1 = tau - Dr * x[3] - two * J * sa * ca * x[3] * x[1] + mp * Lr * l * sa * x[1] * x[1];
  const S r2 = -Dp * x[1] + J * sa * ca * x[3] * x[3] - mp * g * l * sa;
  const S det = m11 * J - m12 * m12;
  const S theta_dd = (J * r1 - m12 * r2) / det;
  const S alpha_dd = (m11 * r2 - m12 * r1) / det;
  return {x[1], alpha_dd, x[3], theta_dd};
}

inline std::array<double, 4> furuta_drift(const FurutaParams& p, const std::array<double, 4>& x, double u) {
  SymbolTable<double> sym;
  return furuta_drift<double>(p, sym, x, u);
}

}  // namespace sliver::plants
