// The ozonation reactor of the DNN-observer example of paper 001 (eq. 41): ozone fed as gas into a
// liquid with two contaminants that it decomposes.
//
// State x = [x1, x2, x3, x4]: ozone concentration in the gas phase at the outlet (mol/l), ozone
// dissolved in the liquid (mol), contaminant concentrations (mol/l); input u the inlet ozone
// concentration C_gas (mol/l); output y = x1.
//   ẋ1 = (W_gas (u − x1) − K_sat (Q_max − x2) + x2 (k_c1 x3 + k_c2 x4)) / V_gas,
//   ẋ2 = K_sat (Q_max − x2) − k_c1 x2 x3 − k_c2 x2 x4,
//   ẋ3 = −k_c1 x2 x3 / V_liq,   ẋ4 = −k_c2 x2 x4 / V_liq.
// The reference model of the tracking problem is the same equations with other rates and Q_max
// (ozonation_reference_params). Written once on the scalar type (plants/model_scalar.hpp).
#pragma once

#include <array>

#include "plants/model_scalar.hpp"

namespace sliver::plants {

struct OzonationParams {
  double gas_volume = 0.4;       // V_gas (l)
  double gas_flow = 0.02;        // W_gas (l/s)
  double saturation_rate = 0.02; // K_sat (1/s)
  double q_max = 4e-6;           // Q_max (mol)
  double kc1 = 756.0;            // k_c1 (l/(mol·s)); the paper also quotes 978 (docs/runtime.md)
  double kc2 = 1534.0;           // k_c2 (l/(mol·s))
  double liquid_volume = 0.6;    // V_liq (l)
};

// The reference model's constants: k*_c1 = 1123, k*_c2 = 1878 (its Q*_max varies with time, given
// by the experiment).
inline OzonationParams ozonation_reference_params() {
  OzonationParams p;
  p.kc1 = 1123.0;
  p.kc2 = 1878.0;
  return p;
}

template <class S>
std::array<S, 4> ozonation_drift(const OzonationParams& p, SymbolTable<S>& sym, const S& q_max,
                                 const std::array<S, 4>& x, const S& u) {
  const S vg = sym("V_gas", p.gas_volume), wg = sym("W_gas", p.gas_flow), ks = sym("K_sat", p.saturation_rate);
  const S k1 = sym("k_c1", p.kc1), k2 = sym("k_c2", p.kc2), vl = sym("V_liq", p.liquid_volume);
  const S r3 = k1 * x[1] * x[2], r4 = k2 * x[1] * x[3];
  const S absorb = ks * (q_max - x[1]);
  return {(wg * (u - x[0]) - absorb + r3 + r4) / vg, absorb - r3 - r4, -r3 / vl, -r4 / vl};
}

inline std::array<double, 4> ozonation_drift(const OzonationParams& p, const std::array<double, 4>& x, double u,
                                             double q_max) {
  SymbolTable<double> sym;
  return ozonation_drift<double>(p, sym, q_max, x, u);
}
inline std::array<double, 4> ozonation_drift(const OzonationParams& p, const std::array<double, 4>& x, double u) {
  return ozonation_drift(p, x, u, p.q_max);
}

}  // namespace sliver::plants
