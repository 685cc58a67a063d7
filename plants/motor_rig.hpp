// Motor + brake test rig of paper 000 (Senkel, Rauh, Aschemann).
//
// Torque balance J·dω/dt = T_M − d·ω − T_S·sign(ω), sign(0) = 0.
// State x = [φ, ω] (rad, rad/s); input the motor torque T_M (N·m); output y = φ (rad).
// Control-oriented form (after friction compensation T_M = u + T_S,nom·sign(ω_d)):
//   dφ/dt = ω,  dω/dt = α·ω + β·u + β·(T_S,nom·sign(ω_d) − T_S·sign(ω)),  α = −d/J, β = 1/J.
// The slides give no numbers for J, d, T_S: the defaults below are a documented choice with the true
// (α, β) = (−1, 50) inside the paper's estimation box [α] = [−1.5, 4.5], [β] = [30, 90]
// (docs/runtime.md explains each value).
// The model is written once (templates on the scalar S, plants/model_scalar.hpp): the simulator runs
// it with double, the verifier builds its Itô condition from the expr::Expr instance.
// Reference: the periodic 8 s driving cycle ω_d(t) = Ω·sin²(π t / 8) (accelerate, decelerate,
// repeat), φ_d its integral; smooth (C^∞) across cycle boundaries.
#pragma once

#include <array>
#include <cmath>
#include <numbers>

#include "plants/model_scalar.hpp"

namespace sliver::plants {

struct MotorRigParams {
  double inertia = 0.02;              // J (kg·m²): β = 1/J = 50
  double damping = 0.02;              // d (N·m·s): α = −d/J = −1
  double static_friction = 0.05;      // T_S (N·m), true plant
  double friction_compensation = 0.04;  // T_S,nom used by the controller's compensation (N·m)
  double torque_limit = 3.0;          // |T_M| ≤ torque_limit (N·m), input saturation
  double alpha_lo = -1.5, alpha_hi = 4.5;  // estimation box [α] of paper 000
  double beta_lo = 30.0, beta_hi = 90.0;   // estimation box [β] of paper 000
  double process_noise = 0.05;        // G_p = diag(0, process_noise): rad/s per sqrt(s)
  double measurement_noise = 5e-4;    // G_m: standard deviation of each angle sample (rad)

  double alpha() const { return -damping / inertia; }
  double beta() const { return 1.0 / inertia; }
  double alpha_mid() const { return 0.5 * (alpha_lo + alpha_hi); }
  double beta_mid() const { return 0.5 * (beta_lo + beta_hi); }
};

// The driving cycle at time t: φ_d, ω_d = Ω sin²(w t), dω_d/dt, w = π / period.
template <class S>
struct CycleSample {
  S angle;         // φ_d (rad)
  S rate;          // ω_d (rad/s)
  S acceleration;  // dω_d/dt (rad/s²)
};

template <class S>
CycleSample<S> driving_cycle(const S& peak_rate, const S& w, const S& t) {
  const S s = sin(w * t);
  const S s2 = sin(integer<S>(2) * w * t);
  // ∫ Ω sin²(w t) dt = Ω (t/2 − sin(2 w t) / (4 w))
  return {peak_rate * (t / integer<S>(2) - s2 / (integer<S>(4) * w)), peak_rate * s * s, peak_rate * w * s2};
}

// One driving cycle of `period` seconds: 0 → peak_rate → 0 rad/s, repeated.
struct DrivingCycle {
  double peak_rate = 20.0;  // Ω (rad/s)
  double period = 8.0;      // s (paper 000: one cycle lasts 8 s)

  double frequency() const { return std::numbers::pi / period; }  // w (rad/s)
  using Sample = CycleSample<double>;
  Sample at(double t) const { return driving_cycle(peak_rate, frequency(), t); }
  // The cycle with its numbers as symbols "W" (peak rate) and "w" (frequency).
  template <class S>
  CycleSample<S> at(SymbolTable<S>& symbols, const S& t) const {
    return driving_cycle(symbols("W", peak_rate), symbols("w", frequency()), t);
  }
};

inline double sign_of(double v) { return sign(v); }

// The rig: dφ/dt = ω, dω/dt = α ω + β (T_M − T_S sign ω), α = −d/J, β = 1/J, T_M the applied torque.
template <class S>
std::array<S, 2> motor_rig_drift(const S& alpha, const S& beta, const S& friction, const std::array<S, 2>& x,
                                 const S& torque) {
  return {x[1], alpha * x[1] + beta * (torque - friction * sign(x[1]))};
}

// The friction-compensated control-oriented model ẋ = A(α) x + B(β) u of the designs.
template <class S>
std::array<S, 2> motor_rig_model(const S& alpha, const S& beta, const std::array<S, 2>& x, const S& u) {
  return {x[1], alpha * x[1] + beta * u};
}

// dx/dt of the true rig for applied motor torque T_M (already saturated).
inline void motor_rig_drift(const MotorRigParams& p, const double* x, double motor_torque, double* dx) {
  const auto d = motor_rig_drift(p.alpha(), p.beta(), p.static_friction, {x[0], x[1]}, motor_torque);
  dx[0] = d[0];
  dx[1] = d[1];
}

}  // namespace sliver::plants
