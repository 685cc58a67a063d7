// The Itô scalar example of paper 000: dx = −x dt + p·x dw (one Brownian motion w).
//
// With V = x²/2 the Itô operator is L V = −x²(1 − p²/2): mean-square stable iff p² < 2. In mean
// square, d E[x²]/dt = (p² − 2)·E[x²], so E[x²](t) = x0²·exp((p² − 2) t): the growth rate p² − 2
// changes sign at p = √2. Each path x0·exp((−1 − p²/2) t + p w(t)) still decays almost surely.
#pragma once

#include "plants/model_scalar.hpp"

namespace sliver::plants {

struct ItoScalarParams {
  double p = 1.0;   // noise intensity
  double x0 = 1.0;  // initial state
};

// Written once for double (simulator) and expr::Expr (verifier), plants/model_scalar.hpp.
template <class S>
S ito_scalar_drift(const S& x) {
  return -x;
}
template <class S>
S ito_scalar_diffusion(const S& p, const S& x) {
  return p * x;
}
inline double ito_scalar_diffusion(const ItoScalarParams& params, double x) { return ito_scalar_diffusion(params.p, x); }
// Analytic mean-square growth rate d ln E[x²] / dt.
inline double ito_scalar_mean_square_rate(double p) { return p * p - 2.0; }

}  // namespace sliver::plants
