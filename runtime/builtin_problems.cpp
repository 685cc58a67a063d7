#include "runtime/builtin_problems.hpp"

#include "plants/ito_scalar.hpp"
#include "plants/motor_rig.hpp"
#include "runtime/law_state_feedback.hpp"
#include "runtime/model_problem.hpp"

namespace sliver::runtime {

using expr::Expr;

verify::ItoProblem ito_scalar_problem(const std::string& p_lo, const std::string& p_hi) {
  ModelProblem mp;
  const Expr x = mp.state("x", -10.0, 10.0);
  mp.exclude({{-0.01, 0.01}});
  const Expr p = mp.param("p", p_lo, p_hi);
  verify::ItoProblem out = mp.finish({plants::ito_scalar_drift(x)}, {{plants::ito_scalar_diffusion(p, x)}},
                                     Eigen::MatrixXd::Identity(1, 1), Eigen::VectorXd::Zero(1), 1e-3);
  return out;
}

verify::ItoProblem motor_rig_regulation_problem(const MotorRigRegulationSpec& s) {
  ModelProblem mp;
  const Expr x1 = mp.state(s.names.first, s.x1.first, s.x1.second);
  const Expr x2 = mp.state(s.names.second, s.x2.first, s.x2.second);
  const double w = s.exclude_half_width;
  mp.exclude({{-w, w}, {-w, w}});
  const Expr alpha = mp.param("alpha", s.alpha.first, s.alpha.second);
  const Expr beta = mp.param("beta", s.beta.first, s.beta.second);
  Expr k1 = expr::variable(900, "k1"), k2 = expr::variable(901, "k2");
  if (s.gains_are_parameters) {
    k1 = mp.param("k1", s.k1.first, s.k1.second);
    k2 = mp.param("k2", s.k2.first, s.k2.second);
  }
  const std::array<Expr, 2> x{x1, x2};
  const Expr u = state_feedback_command<Expr>(plants::integer<Expr>(0), {k1, k2}, x);
  const auto f = plants::motor_rig_model(alpha, beta, x, u);
  verify::ItoProblem out =
      mp.finish({f[0], f[1]}, {}, Eigen::Matrix2d::Identity(), Eigen::Vector2d::Zero(), 1e-3);
  // The spec's numbers are decimals (1/10 is not a double): kept as written.
  out.lyapunov_matrix = s.P;
  out.rates = s.q;
  if (!s.gains_are_parameters) {
    out.constants["k1"] = s.k1.first;
    out.constants["k2"] = s.k2.first;
  }
  return out;
}

}  // namespace sliver::runtime
