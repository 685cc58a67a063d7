// Motor + brake test rig of paper 000 (Senkel, Rauh, Aschemann; DIGEST section 000).
//
// Torque balance J·dω/dt = T_M − d·ω − T_S·sign(ω), sign(0) = 0.
// State x = [φ, ω] (rad, rad/s); input the motor torque T_M (N·m); output y = φ (rad).
// Control-oriented form (after friction compensation T_M = u + T_S,nom·sign(ω_d)):
//   dφ/dt = ω,  dω/dt = α·ω + β·u + β·(T_S,nom·sign(ω_d) − T_S·sign(ω)),  α = −d/J, β = 1/J.
// The slides give no numbers for J, d, T_S: the defaults below are a documented choice with the true
// (α, β) = (−1, 50) inside the paper's estimation box [α] = [−1.5, 4.5], [β] = [30, 90]
// (docs/runtime.md explains each value).
// Reference: the periodic 8 s driving cycle ω_d(t) = Ω·sin²(π t / 8) (accelerate, decelerate,
// repeat), φ_d its integral; smooth (C^∞) across cycle boundaries.
#pragma once

#include <cmath>
#include <string>
#include <vector>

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

// One driving cycle of `period` seconds: 0 → peak_rate → 0 rad/s, repeated.
struct DrivingCycle {
  double peak_rate = 20.0;  // Ω (rad/s)
  double period = 8.0;      // s (paper 000: one cycle lasts 8 s)

  struct Sample {
    double angle;         // φ_d (rad)
    double rate;          // ω_d (rad/s)
    double acceleration;  // dω_d/dt (rad/s²)
  };
  Sample at(double t) const;
};

inline double sign_of(double v) { return v > 0 ? 1.0 : (v < 0 ? -1.0 : 0.0); }

// dx/dt of the rig for applied motor torque T_M (already saturated), true parameters.
inline void motor_rig_drift(const MotorRigParams& p, const double* x, double motor_torque, double* dx) {
  dx[0] = x[1];
  dx[1] = (motor_torque - p.damping * x[1] - p.static_friction * sign_of(x[1])) / p.inertia;
}

// The friction-compensated linear model ẋ = A(α)x + B(β)u as expressions over x1, x2, u, alpha, beta
// (for verify specs).
std::vector<std::string> motor_rig_model_expressions();

}  // namespace sliver::plants
