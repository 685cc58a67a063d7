#include "runtime/pendulum_certificates.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>

#include "numerics/decimal.hpp"
#include "numerics/json_decimal.hpp"
#include "numerics/rounding.hpp"
#include "plants/inverted_pendulum.hpp"
#include "runtime/certificate.hpp"
#include "runtime/model_problem.hpp"
#include "runtime/terminal_smc.hpp"
#include "verify/result_json.hpp"

namespace sliver::runtime {

using expr::Expr;

LoopProblem pendulum_reaching_problem(const PendulumSmcParams& law, const ReachingCertificateOptions& o, int side) {
  const TerminalSmcConstants<double> c = law.constants();
  if (!(o.sigma_min > 0 && o.sigma_min < o.sigma_half_width && o.eta > 0 && o.theta_spread >= 0 &&
        o.e1_half_width > law.singular_floor))
    throw std::invalid_argument("reaching certificate: bad region options");
  if (side != 1 && side != -1) throw std::invalid_argument("reaching certificate: side is +1 or -1");
  ModelProblem mp;
  // One side of the strip |e1| < ε (its boundary e1 = ±ε stays in the region).
  const Expr e1 = side > 0 ? mp.state("e1", law.singular_floor, o.e1_half_width)
                           : mp.state("e1", -o.e1_half_width, -law.singular_floor);
  const Expr sigma = mp.state("sigma", -o.sigma_half_width, o.sigma_half_width);
  std::array<Expr, 3> theta;
  for (int i = 0; i < 3; ++i) {
    const double v = law.theta_hat[static_cast<std::size_t>(i)];
    double lo = 0, hi = 0;
    {
      UpwardRounding up;
      hi = v + v * o.theta_spread;
      lo = -(-v + v * o.theta_spread);
    }
    theta[static_cast<std::size_t>(i)] = mp.param("theta" + std::to_string(i + 1), lo, hi);
  }
  const Expr d = mp.param("d", -law.disturbance_bound, law.disturbance_bound);
  double period = 0;
  {
    UpwardRounding up;
    period = 2 * std::nextafter(std::numbers::pi, 4.0) / law.reference.frequency;  // ≥ 2π / w: a full period
  }
  const Expr t = mp.param("t", 0.0, period);
  auto& sym = mp.symbols();
  // The exponent r enters as an exact literal: the grammar wants constant exponents.
  const TerminalSmcConstants<Expr> ce{sym("alpha", c.alpha), sym("beta", c.beta), plants::exact_constant(c.ratio),
                                      sym("eps", c.floor), sym("K", c.gain)};
  const Expr A = sym("A", law.reference.amplitude), w = sym("w", law.reference.frequency);
  const Expr yd = A * sin(w * t), yd_dot = A * w * cos(w * t), yd_ddot = -(A * w * w * sin(w * t));
  const Expr e2 = sigma - ce.alpha * e1 - ce.beta * spow(e1, ce.ratio);
  const Expr x1 = e1 + yd, x2 = e2 + yd_dot;
  const auto truth = plants::pendulum_model(theta[0], theta[1], theta[2], x1, x2);
  const auto model = plants::pendulum_model(sym("th1", law.theta_hat[0]), sym("th2", law.theta_hat[1]),
                                            sym("th3", law.theta_hat[2]), x1, x2);
  const Expr u = terminal_smc_command(ce, model.f, model.g, yd_ddot, e1, e2, sigma);
  const Expr e2_dot = truth.f + truth.g * u + d - yd_ddot;
  // σ̇ = ė2 + α e2 + β r |e1|^{r−1} e2 (the surface's own derivative, not the law's floored one).
  const Expr sigma_dot = e2_dot + ce.alpha * e2 + ce.beta * ce.ratio * abs_pow(e1, ce.ratio - plants::integer<Expr>(1)) * e2;
  mp.constrain(sym("sigma_min", o.sigma_min) - abs(sigma));
  Eigen::MatrixXd P = Eigen::MatrixXd::Zero(2, 2);
  P(1, 1) = 1;
  Eigen::VectorXd q(2);
  q << 0, o.eta;
  LoopProblem out;
  out.problem = mp.finish({e2, sigma_dot}, {}, P, q, o.min_width);
  out.covers = "reaching condition sigma sigma' <= -eta |sigma| of law " + law.law +
               " with the exact state, every t over one reference period, |d| <= L_d, true Theta within " +
               format_double(o.theta_spread) + " relative of Theta^, " + (side > 0 ? "eps <= e1 <= " : "-eps >= e1 >= -") + format_double(o.e1_half_width) +
               ", " + format_double(o.sigma_min) + " <= |sigma| <= " + format_double(o.sigma_half_width);
  return out;
}

ReachingCertificate certify_reaching(const LoopProblem& loop, std::size_t max_boxes, int threads,
                                     const std::string& replay_file) {
  const verify::CompiledCondition condition = verify::compile_condition(loop.problem);
  verify::CertifyOptions options;
  options.min_width = loop.problem.min_width;
  options.max_boxes = max_boxes;
  options.threads = threads;
  options.quiet = true;
  options.prove_positive_definite = false;
  verify::CertificateTree tree;
  if (!replay_file.empty()) options.tree = &tree;
  ReachingCertificate c{loop, verify::certify_ito_condition(loop.problem, condition, options)};
  if (!replay_file.empty()) write_replay_file(replay_file, loop, tree, c.result);
  return c;
}

std::string reaching_verdict(const ReachingCertificate& positive, const ReachingCertificate& negative) {
  using verify::CertificateStatus;
  const auto a = positive.result.status, b = negative.result.status;
  if (a == CertificateStatus::refuted) return reaching_verdict(positive) + " (e1 > 0 side)";
  if (b == CertificateStatus::refuted) return reaching_verdict(negative) + " (e1 < 0 side)";
  if (a == CertificateStatus::proved && b == CertificateStatus::proved)
    return "proved (sup (σσ̇ + η|σ|) = " + format_double(std::max(positive.result.margin, negative.result.margin)) +
           " < 0, " + std::to_string(positive.result.boxes.proved + negative.result.boxes.proved) + " boxes, both sides of e1 = 0)";
  return "unknown (e1 > 0: " + reaching_verdict(positive) + "; e1 < 0: " + reaching_verdict(negative) + ")";
}

nlohmann::json verify_result_json(const ReachingCertificate& c) {
  return nlohmann::json::parse(dump_json(verify::certify_result_json(c.loop.problem, c.result), -1));
}

std::string reaching_verdict(const ReachingCertificate& c) {
  const verify::CertifyResult& r = c.result;
  switch (r.status) {
    case verify::CertificateStatus::proved:
      return "proved (sup (σσ̇ + η|σ|) = " + format_double(r.margin) + " < 0, " + std::to_string(r.boxes.proved) +
             " boxes)";
    case verify::CertificateStatus::vacuous:
      return "vacuous (the region is empty)";
    case verify::CertificateStatus::refuted:
      return "refuted (witness " + witness_text(c.loop.problem, r) + ")";
    case verify::CertificateStatus::unknown:
      break;
  }
  char buf[96];
  std::snprintf(buf, sizeof buf, "unknown (%.1f %% of the volume proved, %zu boxes)", 100.0 * r.volume_proved,
                r.boxes.proved + r.boxes.refuted + r.boxes.undecided + r.boxes.discarded);
  return buf;
}

}  // namespace sliver::runtime
