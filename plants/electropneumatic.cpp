#include "plants/electropneumatic.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace sliver::plants {
namespace {

constexpr double kOrificeGamma = 1.4;  // air, for the orifice flow function (isentropic nozzle)
constexpr double kLinearRatio = 0.995;

// Φ(ratio) with q = A p_up Φ / sqrt(rT): choked below the critical ratio, subsonic above it.
double flow_function(double ratio) {
  const double g = kOrificeGamma;
  const double critical = std::pow(2.0 / (g + 1.0), g / (g - 1.0));  // 0.528
  if (ratio <= critical) return std::sqrt(g * std::pow(2.0 / (g + 1.0), (g + 1.0) / (g - 1.0)));
  auto subsonic = [g](double r) {
    return std::sqrt(2.0 * g / (g - 1.0) * (std::pow(r, 2.0 / g) - std::pow(r, (g + 1.0) / g)));
  };
  if (ratio < kLinearRatio) return subsonic(ratio);
  // Linear to zero at ratio 1 (laminar zone): continuous, Lipschitz.
  return subsonic(kLinearRatio) * (1.0 - ratio) / (1.0 - kLinearRatio);
}

double friction_force(const ElectropneumaticParams& p, double v) {
  return p.viscous_friction * v + p.dry_friction * std::tanh(v / p.friction_velocity);
}

}  // namespace

double orifice_mass_flow(double area, double p_up, double p_down, double gas_constant, double temperature) {
  if (area <= 0.0) return 0.0;
  if (p_down > p_up) return -orifice_mass_flow(area, p_down, p_up, gas_constant, temperature);
  if (p_up <= 0.0) return 0.0;
  return area * p_up * flow_function(p_down / p_up) / std::sqrt(gas_constant * temperature);
}

ChamberFlows servodistributor_flows(const ElectropneumaticParams& p, double u, double p_p, double p_n,
                                    double flow_scale) {
  const double opening = p.max_orifice_area * std::min(std::abs(u), p.voltage_limit) / p.voltage_limit;
  const double r = p.gas_constant, t = p.temperature;
  ChamberFlows f{0.0, 0.0};
  if (u > 0) {
    f.into_p = orifice_mass_flow(opening, p.supply_pressure, p_p, r, t);
    f.into_n = orifice_mass_flow(opening, p_n, p.exhaust_pressure, r, t) * -1.0;
  } else if (u < 0) {
    f.into_p = -orifice_mass_flow(opening, p_p, p.exhaust_pressure, r, t);
    f.into_n = orifice_mass_flow(opening, p.supply_pressure, p_n, r, t);
  }
  f.into_p *= flow_scale;
  f.into_n *= flow_scale;
  return f;
}

static double volume_p(const ElectropneumaticParams& p, double y) {
  return p.dead_volume + p.piston_area * (0.5 * p.stroke + y);
}
static double volume_n(const ElectropneumaticParams& p, double y) {
  return p.dead_volume + p.piston_area * (0.5 * p.stroke - y);
}

double electropneumatic_acceleration(const ElectropneumaticParams& p, const double* x, double mass) {
  return (p.piston_area * (x[0] - x[1]) - friction_force(p, x[2]) - p.external_force) / mass;
}

void electropneumatic_drift(const ElectropneumaticParams& p, const double* x, double u, double* dx) {
  const double rt = p.gas_constant * p.temperature;
  // The piston cannot leave the stroke: the volumes are kept positive (end stops are not modelled;
  // the reproduction stays well inside the stroke).
  const double vp = std::max(volume_p(p, x[3]), p.dead_volume);
  const double vn = std::max(volume_n(p, x[3]), p.dead_volume);
  const ChamberFlows q = servodistributor_flows(p, u, x[0], x[1], p.flow_scale);
  dx[0] = p.polytropic * rt / vp * (q.into_p - p.piston_area * x[0] * x[2] / rt);
  dx[1] = p.polytropic * rt / vn * (q.into_n + p.piston_area * x[1] * x[2] / rt);
  dx[2] = electropneumatic_acceleration(p, x, p.mass);
  dx[3] = x[2];
}

double electropneumatic_sliding_variable(const double* x, double acceleration, double lambda,
                                         const std::array<double, 4>& ref) {
  return lambda * lambda * (x[3] - ref[0]) + 2.0 * lambda * (x[2] - ref[1]) + (acceleration - ref[2]);
}

SlidingModel electropneumatic_sliding_model(const ElectropneumaticParams& p, const double* x, double acceleration,
                                            double lambda, const std::array<double, 4>& ref) {
  const double rt = p.gas_constant * p.temperature;
  const double m = p.nominal_mass, s = p.piston_area, k = p.polytropic;
  const double vp = std::max(volume_p(p, x[3]), p.dead_volume);
  const double vn = std::max(volume_n(p, x[3]), p.dead_volume);
  const double a = acceleration;
  // jerk = (S (ṗ_P − ṗ_N) − (b + F_c sech²(v/v_s)/v_s) a) / M, ṗ affine in the flows.
  const double th = std::tanh(x[2] / p.friction_velocity);
  const double friction_slope = p.viscous_friction + p.dry_friction * (1.0 - th * th) / p.friction_velocity;
  const double pressure_drift = -k * s * x[2] * (x[0] / vp + x[1] / vn);  // ṗ_P − ṗ_N at zero flow
  const double jerk0 = (s * pressure_drift - friction_slope * a) / m;
  SlidingModel out;
  out.psi = jerk0 - ref[3] + 2.0 * lambda * (a - ref[2]) + lambda * lambda * (x[2] - ref[1]);
  // Unit-voltage flows (nominal scale 1) in each spool direction.
  const ChamberFlows up = servodistributor_flows(p, 1.0, x[0], x[1], 1.0);
  const ChamberFlows dn = servodistributor_flows(p, -1.0, x[0], x[1], 1.0);
  out.gamma_pos = s * k * rt / m * (up.into_p / vp - up.into_n / vn);
  out.gamma_neg = s * k * rt / m * (-dn.into_p / vp + dn.into_n / vn);
  return out;
}

double invert_sliding_model(const SlidingModel& m, double target) {
  const double need = target - m.psi;
  if (need > 0 && m.gamma_pos > 0) return need / m.gamma_pos;
  if (need < 0 && m.gamma_neg > 0) return need / m.gamma_neg;
  return 0.0;
}

std::array<double, 4> electropneumatic_reference(double t, double amplitude, double period) {
  const double w = 2.0 * std::numbers::pi / period;
  const double s = std::sin(w * t), c = std::cos(w * t);
  return {-amplitude * c, amplitude * w * s, amplitude * w * w * c, -amplitude * w * w * w * s};
}

}  // namespace sliver::plants
