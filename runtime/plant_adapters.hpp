// The plants of plants/ as simulator plants (runtime::Plant): what is measured, how the controller's
// command becomes the physical input, what the tracking error of each experiment is.
#pragma once

#include <array>

#include "plants/adaptive_tutorial.hpp"
#include "plants/electropneumatic.hpp"
#include "plants/ito_scalar.hpp"
#include "plants/motor_rig.hpp"
#include "runtime/simulator.hpp"

namespace sliver::runtime {

// Motor rig of 000. Output y = φ (+ angle sensor noise). The command is the model input u of the
// friction-compensated model; actuate applies T_M = u + T_S,nom·sign(ω_d(t)), saturated to ±T_max.
// Tracking error φ − φ_d. Process noise G_p = diag(0, σ_p) on ω.
class MotorRigPlant : public Plant {
 public:
  MotorRigPlant(plants::MotorRigParams params, plants::DrivingCycle cycle, std::vector<double> x0 = {0.0, 0.0})
      : p_(params), cycle_(cycle), x0_(std::move(x0)) {}
  std::string name() const override { return "motor-rig"; }
  std::vector<std::string> state_names() const override { return {"phi", "omega"}; }
  std::vector<double> initial_state() const override { return x0_; }
  void drift(double t, const double* x, double u, double* dx) const override;
  int noise_dim() const override { return 1; }
  void diffusion(double t, const double* x, double* g) const override;
  int output_dim() const override { return 1; }
  void measure(double, const double* x, double* y) const override { y[0] = x[0]; }
  std::vector<double> measurement_noise() const override { return {p_.measurement_noise}; }
  double actuate(double t, double command, double lo, double hi) const override;
  double model_input(double t, double applied) const override { return applied - compensation(t); }
  double input_lo() const override { return -p_.torque_limit; }
  double input_hi() const override { return p_.torque_limit; }
  double tracking_error(double t, const double* x) const override { return x[0] - cycle_.at(t).angle; }
  std::vector<std::string> log_names() const override { return {"phi_d", "omega_d"}; }
  void log_values(double t, const double* x, double* out) const override;

  // The friction compensation included in actuate (model input = applied torque − this).
  double compensation(double t) const { return p_.friction_compensation * plants::sign_of(cycle_.at(t).rate); }
  const plants::MotorRigParams& params() const { return p_; }
  const plants::DrivingCycle& cycle() const { return cycle_; }

 private:
  plants::MotorRigParams p_;
  plants::DrivingCycle cycle_;
  std::vector<double> x0_;
};

// dx = −x dt + p x dw; no input; y = x; "tracking error" x.
class ItoScalarPlant : public Plant {
 public:
  explicit ItoScalarPlant(plants::ItoScalarParams params) : p_(params) {}
  std::string name() const override { return "ito-scalar"; }
  std::vector<std::string> state_names() const override { return {"x"}; }
  std::vector<double> initial_state() const override { return {p_.x0}; }
  void drift(double, const double* x, double u, double* dx) const override {
    dx[0] = plants::ito_scalar_drift(x[0]) + u;
  }
  int noise_dim() const override { return 1; }
  void diffusion(double, const double* x, double* g) const override {
    g[0] = plants::ito_scalar_diffusion(p_, x[0]);
  }
  int output_dim() const override { return 1; }
  void measure(double, const double* x, double* y) const override { y[0] = x[0]; }
  double tracking_error(double, const double* x) const override { return x[0]; }

 private:
  plants::ItoScalarParams p_;
};

// σ̇ = Ψ(t) + Γ u (004 tutorial); y = σ; tracking error σ; logs Ψ(t).
class AdaptiveTutorialPlant : public Plant {
 public:
  explicit AdaptiveTutorialPlant(plants::AdaptiveTutorialParams params) : p_(params) {}
  std::string name() const override { return "adaptive-tutorial"; }
  std::vector<std::string> state_names() const override { return {"sigma"}; }
  std::vector<double> initial_state() const override { return {p_.sigma0}; }
  void drift(double t, const double*, double u, double* dx) const override {
    dx[0] = plants::tutorial_psi(p_, t) + p_.gamma * u;
  }
  int output_dim() const override { return 1; }
  void measure(double, const double* x, double* y) const override { y[0] = x[0]; }
  double tracking_error(double, const double* x) const override { return x[0]; }
  std::vector<std::string> log_names() const override { return {"psi"}; }
  void log_values(double t, const double*, double* out) const override { out[0] = plants::tutorial_psi(p_, t); }
  const plants::AdaptiveTutorialParams& params() const { return p_; }

 private:
  plants::AdaptiveTutorialParams p_;
};

// Electropneumatic actuator (004, section 5.2; model in plants/electropneumatic.hpp).
// Measured: y = [y, v, a, p_P, p_N] (position, velocity, acceleration, pressures), noise free.
// Saturation |u| ≤ 10 V; tracking error y − y_d.
class ElectropneumaticPlant : public Plant {
 public:
  ElectropneumaticPlant(plants::ElectropneumaticParams params, double amplitude, double period)
      : p_(params), amplitude_(amplitude), period_(period) {}
  std::string name() const override { return "electropneumatic"; }
  std::vector<std::string> state_names() const override { return {"p_P", "p_N", "v", "y"}; }
  std::vector<double> initial_state() const override;
  void drift(double, const double* x, double u, double* dx) const override {
    plants::electropneumatic_drift(p_, x, u, dx);
  }
  int output_dim() const override { return 5; }
  void measure(double, const double* x, double* y) const override;
  double input_lo() const override { return -p_.voltage_limit; }
  double input_hi() const override { return p_.voltage_limit; }
  double tracking_error(double t, const double* x) const override { return x[3] - reference(t)[0]; }
  std::vector<std::string> log_names() const override { return {"y_d"}; }
  void log_values(double t, const double*, double* out) const override { out[0] = reference(t)[0]; }
  std::array<double, 4> reference(double t) const {
    return plants::electropneumatic_reference(t, amplitude_, period_);
  }
  const plants::ElectropneumaticParams& params() const { return p_; }
  double amplitude() const { return amplitude_; }
  double period() const { return period_; }

 private:
  plants::ElectropneumaticParams p_;
  double amplitude_, period_;
};

}  // namespace sliver::runtime
