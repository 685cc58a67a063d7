// The cart-pole inverted pendulum of paper 002 (Ma, Zhang, Krause), pole angle only:
//   dx1/dt = x2,  dx2/dt = f(x) + g(x) u + d(t),
//   f = (g0 sin x1 − m l x2² cos x1 sin x1 / (mc + m)) / (l (4/3 − m cos² x1 / (mc + m))),
//   g = (cos x1 / (mc + m)) / (l (4/3 − m cos² x1 / (mc + m))),
// x1 the angle (rad), x2 its rate (rad/s), u the cart force (N), g0 = 9.8 m/s², d a bounded
// disturbance (rad/s²). Multiplying by (mc + m) l (4/3 − m cos² x1/(mc + m)) makes the model linear in
//   Θ1 = (mc + m)(4/3) l,  Θ2 = (mc + m) g0,  Θ3 = m l:
//   Θ1 ẋ2 − Θ2 sin x1 + Θ3 (x2² sin x1 cos x1 − ẋ2 cos² x1) = u cos x1   (without d),
// the regression the identification fits. In Θ the model is f = (Θ2 sin x1 − Θ3 x2² sin x1 cos x1) / D,
// g = cos x1 / D, D = Θ1 − Θ3 cos² x1 > 0 for |cos x1| ≤ 1 when Θ1 > Θ3 (l (4/3)(mc + m) > m l).
// Written once on the scalar type (plants/model_scalar.hpp): the simulator runs it in double, the
// reaching-condition certificate builds it with expr::Expr.
#pragma once

#include <array>
#include <cmath>

#include "plants/model_scalar.hpp"

namespace sliver::plants {

inline double cos(double v) { return std::cos(v); }

struct PendulumParams {
  double cart_mass = 1.5;    // mc (kg)
  double pole_mass = 0.4;    // m (kg)
  double half_length = 0.6;  // l (m)
  double gravity = 9.8;      // g0 (m/s²), as the paper
};

// Θ = (Θ1, Θ2, Θ3) of a parameter set, and back (mc, m, l) from Θ (Θ1, Θ2, Θ3 > 0).
inline std::array<double, 3> pendulum_theta(const PendulumParams& p) {
  const double total = p.cart_mass + p.pole_mass;
  return {total * 4.0 / 3.0 * p.half_length, total * p.gravity, p.pole_mass * p.half_length};
}
inline PendulumParams pendulum_params_from_theta(const std::array<double, 3>& theta, double gravity = 9.8) {
  PendulumParams p;
  p.gravity = gravity;
  const double total = theta[1] / gravity;
  p.half_length = theta[0] / (4.0 / 3.0 * total);
  p.pole_mass = theta[2] / p.half_length;
  p.cart_mass = total - p.pole_mass;
  return p;
}

// f and g of the model in Θ (one expression for double and Expr).
template <class S>
struct PendulumModel {
  S f, g;
};
template <class S>
PendulumModel<S> pendulum_model(const S& theta1, const S& theta2, const S& theta3, const S& x1, const S& x2) {
  const S c = cos(x1), s = sin(x1);
  const S den = theta1 - theta3 * c * c;
  return {(theta2 * s - theta3 * x2 * x2 * s * c) / den, c / den};
}

inline PendulumModel<double> pendulum_model(const std::array<double, 3>& theta, double x1, double x2) {
  return pendulum_model(theta[0], theta[1], theta[2], x1, x2);
}

}  // namespace sliver::plants
