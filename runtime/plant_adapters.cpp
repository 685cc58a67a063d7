#include "runtime/plant_adapters.hpp"

namespace sliver::runtime {

void MotorRigPlant::drift(double, const double* x, double u, double* dx) const {
  plants::motor_rig_drift(p_, x, u, dx);
}

void MotorRigPlant::diffusion(double, const double*, double* g) const {
  g[0] = 0.0;
  g[1] = p_.process_noise;
}

double MotorRigPlant::actuate(double t, double command, double lo, double hi) const {
  return std::clamp(command + compensation(t), lo, hi);
}

void MotorRigPlant::log_values(double t, const double*, double* out) const {
  const auto r = cycle_.at(t);
  out[0] = r.angle;
  out[1] = r.rate;
}

std::vector<double> ElectropneumaticPlant::initial_state() const {
  // At rest at y = y_d(0) with both chambers at the mean of supply and exhaust pressure (zero net
  // force).
  const double p0 = 0.5 * (p_.supply_pressure + p_.exhaust_pressure);
  return {p0, p0, 0.0, reference(0.0)[0]};
}

void ElectropneumaticPlant::measure(double, const double* x, double* y) const {
  y[0] = x[3];
  y[1] = x[2];
  y[2] = plants::electropneumatic_acceleration(p_, x, p_.mass);
  y[3] = x[0];
  y[4] = x[1];
}

}  // namespace sliver::runtime
