#include "runtime/cart_certificates.hpp"

#include <cmath>
#include <stdexcept>

#include "numerics/decimal.hpp"
#include "numerics/interval.hpp"
#include "numerics/rounding.hpp"
#include "runtime/model_problem.hpp"

namespace sliver::runtime {

using expr::Expr;

LoopProblem ultimate_bound_problem(const plants::CartPendulumParams& plant, const BoundaryLayerDesign& d,
                                   const BoundaryLayerGains& g, double level, const UltimateBoundOptions& o) {
  if (!(level > 0) || !std::isfinite(level)) throw std::invalid_argument("ultimate bound: the level must be positive");
  ModelProblem mp;
  const Expr y = mp.state("y", -o.y_half_width, o.y_half_width);
  const Expr th = mp.state("theta", -o.theta_half_width, o.theta_half_width);
  const Expr p1 = mp.state("phi1", -o.phi_half_width, o.phi_half_width);
  const Expr p2 = mp.state("phi2", -o.phi_half_width, o.phi_half_width);
  const Expr w = mp.param("w", -1.0, 1.0);
  auto& sym = mp.symbols();
  const auto n = plants::cart_pendulum_numbers(plant, sym);
  const auto law = boundary_layer_numbers(d, g, sym);
  const Mat2<Expr> Sigma = matrix_symbols(sym, "Sigma", d.Sigma);
  const std::array<Expr, 2> s1{y, th}, phi{p1, p2};
  const auto ss = mul(Sigma, s1);
  const std::array<Expr, 2> v{ss[0] + p1, ss[1] + p2};
  const auto ul = boundary_layer_linear(law, s1, phi);
  const auto un = boundary_layer_nonlinear(law, s1, phi);
  const auto acc = plants::cart_pendulum_accelerations(n, th, v[1], {ul[0] + un[0], ul[1] + un[1]}, w);
  const auto sv = mul(Sigma, v);
  const auto h2p = mul(law.H2, phi);
  mp.constrain(sym("level", level) - (p1 * h2p[0] + p2 * h2p[1]) / plants::integer<Expr>(2));
  Eigen::Matrix4d P = Eigen::Matrix4d::Zero();
  P.block<2, 2>(2, 2) = d.H2;
  LoopProblem out;
  out.problem = mp.finish({v[0], v[1], acc[0] - sv[0], acc[1] - sv[1]}, {}, P, Eigen::Vector4d::Zero(), o.min_width);
  out.covers = std::string("cart pendulum with the ") + (g.state_dependent ? "state-dependent" : "constant") +
               " boundary layer: dQ2/dt < 0 for every disturbance phase w = sin 2t in [-1, 1] where Q2 = phi^T H2 "
               "phi / 2 >= " + format_double(level) + " inside the state box";
  return out;
}

double ultimate_bound_radius(const BoundaryLayerDesign& d, double level) {
  // λ_min(H2) = tr/2 − √((h11 − h22)²/4 + h12²) enclosed, then √(2 level / λ_min) rounded up.
  UpwardRounding up;
  const Interval h11(d.H2(0, 0)), h22(d.H2(1, 1)), h12(d.H2(0, 1));
  const Interval lambda_min = (h11 + h22) / 2.0 - sqrt(sqr((h11 - h22) / 2.0) + sqr(h12));
  if (!(lambda_min.lower() > 0)) throw std::invalid_argument("ultimate bound: H2 is not proved positive definite");
  return sqrt(Interval(2.0) * level / lambda_min).upper();
}

}  // namespace sliver::runtime
