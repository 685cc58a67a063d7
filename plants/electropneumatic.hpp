// Electropneumatic actuator of paper 004, section 5.2: a double-acting cylinder driven by a 5/3
// proportional servodistributor (input u in volts, |u| ≤ 10), moving a load of mass M.
//
// State x = [p_P, p_N, v, y] (Pa, Pa, m/s, m). Model structure (Shearer 1956; Brun et al. 1999, the
// form of 004's eqs. 34-35; polytropic chambers, perfect gas):
//   dp_P/dt = k r T / V_P(y) · (q_mP(u, p_P) − S p_P v / (r T))
//   dp_N/dt = k r T / V_N(y) · (q_mN(u, p_N) + S p_N v / (r T))
//   dv/dt   = (S (p_P − p_N) − b v − F_f(v) − F_ext) / M,     dy/dt = v
//   V_P(y) = V_0 + S (L/2 + y),  V_N(y) = V_0 + S (L/2 − y).
// 004's mass-flow polynomials (Belgharbi et al. 1999, fitted on their bench) are not recoverable from
// the raw text, so the flows are the standard orifice model (ISO 6358 / Richer & Hurmuzlu, ASME JDSMC
// 122(3), 2000): q = A(u) · C_d · p_up · Φ(p_down / p_up) / sqrt(r T), choked below the critical ratio,
// with an opening A(u) = A_max · |u| / 10 proportional to the spool position. u > 0 connects P to the
// supply and N to the exhaust, u < 0 the reverse. Near equal pressures the flow function is linearised
// (ratio > 0.995) so that the right-hand side stays Lipschitz. Every number below is a documented
// choice (docs/runtime.md); the reproduction note says the plant differs from the paper's.
#pragma once

#include <array>

namespace sliver::plants {

struct ElectropneumaticParams {
  double mass = 47.0;               // M (kg): 004 quotes loads 17–47 kg; the plant runs the heaviest
  double nominal_mass = 17.0;       // M used by the controller's nominal model (kg)
  double piston_area = 8.04e-4;     // S (m²): 32 mm bore, same area both sides (through rod neglected)
  double stroke = 0.5;              // L (m): y ∈ [−L/2, L/2]
  double dead_volume = 2.0e-5;      // V_0 (m³) per chamber (tubes, end caps)
  double polytropic = 1.2;          // k (chamber polytropic index)
  double gas_constant = 287.0;      // r (J/(kg K))
  double temperature = 293.15;      // T (K)
  double supply_pressure = 7.0e5;   // p_s (Pa, absolute)
  double exhaust_pressure = 1.0e5;  // p_e (Pa, absolute)
  double max_orifice_area = 5.0e-6; // C_d·A_max at |u| = 10 V (m²)
  double flow_scale = 0.85;         // true flow / nominal flow (004: flow model uncertain by ±15 %)
  double viscous_friction = 60.0;   // b (N s/m)
  double dry_friction = 15.0;       // F_f amplitude (N), smoothed as F_c·tanh(v / v_s)
  double friction_velocity = 0.01;  // v_s (m/s)
  double external_force = 0.0;      // F_ext (N)
  double voltage_limit = 10.0;      // |u| ≤ 10 V
};

// Mass flow (kg/s) through an orifice of effective area `area` from p_up to p_down (signed: negative
// when p_down > p_up).
double orifice_mass_flow(double area, double p_up, double p_down, double gas_constant, double temperature);

// Chamber flows for input u (V): q_mP into P, q_mN into N (kg/s), flows scaled by `flow_scale`.
struct ChamberFlows {
  double into_p, into_n;
};
ChamberFlows servodistributor_flows(const ElectropneumaticParams& p, double u, double p_p, double p_n,
                                    double flow_scale);

// dx/dt of the true plant for input u (already saturated).
void electropneumatic_drift(const ElectropneumaticParams& p, const double* x, double u, double* dx);

// The load's acceleration dv/dt (what an accelerometer or a differentiated encoder gives).
double electropneumatic_acceleration(const ElectropneumaticParams& p, const double* x, double mass);

// Nominal input-output model of the sliding variable: with σ = λ² e + 2 λ ė + ë (e = y − y_d),
// dσ/dt = Ψ + Γ(u)·u, where Γ(u) takes the value gamma_pos for u > 0 and gamma_neg for u < 0 (the
// servodistributor connects different orifices), both > 0. Computed with the nominal mass and flow.
struct SlidingModel {
  double psi;        // dσ/dt at u = 0 (the drift part, Ψ_Nom)
  double gamma_pos;  // ∂(dσ/dt)/∂u for u > 0
  double gamma_neg;  // ∂(dσ/dt)/∂u for u < 0
};
// reference = [y_d, ẏ_d, ÿ_d, y_d⁽³⁾]; x the measured state, `acceleration` the measured dv/dt.
SlidingModel electropneumatic_sliding_model(const ElectropneumaticParams& p, const double* x, double acceleration,
                                            double lambda, const std::array<double, 4>& reference);
// σ = λ² e + 2 λ ė + ë from measurements.
double electropneumatic_sliding_variable(const double* x, double acceleration, double lambda,
                                         const std::array<double, 4>& reference);
// The input u with Ψ + Γ(u)·u = target (Γ piecewise constant in sign(u), monotone: unique solution).
double invert_sliding_model(const SlidingModel& m, double target);

// Reference trajectory of the reproduction: y_d(t) = −A·cos(2π t / period) and its first three
// derivatives (004 shows a smooth position trajectory of about ±0.2 m over 6 s); it starts at rest
// at y = −A, where the plant starts.
std::array<double, 4> electropneumatic_reference(double t, double amplitude = 0.2, double period = 3.0);

}  // namespace sliver::plants
