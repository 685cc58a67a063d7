#include "runtime/super_twisting_certificate.hpp"

#include <cmath>
#include <numbers>
#include <stdexcept>
#include <utility>

#include "numerics/interval.hpp"
#include "numerics/rounding.hpp"
#include "runtime/model_problem.hpp"

namespace sliver::runtime {

using expr::Expr;

namespace {

// max over θ of ∇V·g at ζ = (cos θ, sin θ) with the worst ρ = ±L (∇V·g is linear in ρ).
double sampled_worst(const SuperTwistingGains& k, double p11, double p12, int samples) {
  double worst = -1e300;
  const double c = std::cos(2 * std::numbers::pi / samples), s = std::sin(2 * std::numbers::pi / samples);
  double z1 = 1, z2 = 0;  // rotated by 2π/samples each step
  for (int i = 0; i < samples; ++i) {
    if (i > 0) {
      const double a = c * z1 - s * z2;
      z2 = s * z1 + c * z2;
      z1 = a;
    }
    const double g1 = -0.5 * k.k1 * z1 + 0.5 * z2, g2 = -k.k2 * z1;
    const double v1 = p11 * z1 + p12 * z2, v2 = p12 * z1 + z2;  // ∇V = Pζ
    worst = std::max(worst, v1 * g1 + v2 * g2 + k.L * std::abs(z1) * std::abs(v2));
  }
  return worst;
}

}  // namespace

SuperTwistingForm super_twisting_form(const SuperTwistingGains& k) {
  double best = 1e300, b11 = 1, b12 = 0;
  for (double p11 = 0.1; p11 <= 10.0; p11 += 0.1)
    for (double p12 = -3.0; p12 <= 3.0; p12 += 0.05) {
      if (p11 - p12 * p12 <= 0) continue;
      const double w = sampled_worst(k, p11, p12, 90) / (p11 + 1.0);
      if (w < best) best = w, b11 = p11, b12 = p12;
    }
  // Pattern search around the best grid point, on a finer sampling of the circle.
  double step = 0.05;
  best = sampled_worst(k, b11, b12, 720) / (b11 + 1.0);
  for (int it = 0; it < 60; ++it) {
    bool moved = false;
    const std::pair<double, double> moves[] = {{step, 0.0}, {-step, 0.0}, {0.0, step}, {0.0, -step}};
    for (const auto& [d11, d12] : moves) {
      const double a = b11 + d11, b = b12 + d12;
      if (a - b * b <= 0) continue;
      const double w = sampled_worst(k, a, b, 720) / (a + 1.0);
      if (w < best) best = w, b11 = a, b12 = b, moved = true;
    }
    if (!moved) step /= 2;
  }
  SuperTwistingForm f;
  f.P << b11, b12, b12, 1.0;
  f.sampled_worst = sampled_worst(k, b11, b12, 720);
  return f;
}

Eigen::Vector2d super_twisting_rates(const SuperTwistingForm& form) {
  const double r = kSuperTwistingInnerRadius;
  const double q = form.sampled_worst < 0 ? r * r * -form.sampled_worst / 4 : 0.0;
  return Eigen::Vector2d(q, q);
}

LoopProblem super_twisting_problem(const SuperTwistingGains& k, const Eigen::Matrix2d& P, const Eigen::Vector2d& q) {
  if (!(k.L >= 0) || !(k.k1 > 0) || !(k.k2 > 0)) throw std::invalid_argument("super-twisting: k1, k2 > 0, L >= 0");
  ModelProblem mp;
  const Expr z1 = mp.state("z1", -1.0, 1.0);
  const Expr z2 = mp.state("z2", -1.0, 1.0);
  const double r = kSuperTwistingInnerRadius;
  mp.exclude({{-r, r}, {-r, r}});
  const Expr rho = mp.param("rho", -k.L, k.L);
  auto& sym = mp.symbols();
  const Expr half = plants::exact_constant(0.5);
  const Expr g1 = -(half * sym("k1", k.k1) * z1) + half * z2;
  const Expr g2 = -(sym("k2", k.k2) * z1) + abs(z1) * rho;
  LoopProblem out;
  out.problem = mp.finish({g1, g2}, {}, P, q, 1e-3);
  out.covers =
      "super-twisting loop x1' = -k1 |x1|^(1/2) sign x1 + x2, x2' = -k2 sign x1 + rho, |rho| <= L, in zeta = "
      "(|x1|^(1/2) sign x1, x2) after the time change dt' = dt/|zeta1|: V = zeta^T P zeta / 2 decreases at the "
      "rate q on the annulus 1/2 <= |zeta|_inf <= 1, hence (homogeneity) everywhere, in finite time";
  return out;
}

verify::ItoProblem super_twisting_gain_problem(double L, double k1_lo, double k1_hi, double k2_lo, double k2_hi) {
  if (!(k2_lo > 0) || !(k1_lo >= 0) || !(k1_lo < k1_hi) || !(k2_lo < k2_hi) || !(L >= 0))
    throw std::invalid_argument("super-twisting gain paving: 0 <= k1_lo < k1_hi, 0 < k2_lo < k2_hi, L >= 0");
  ModelProblem mp;
  const Expr z1 = mp.state("z1", -1.0, 1.0);
  const Expr z2 = mp.state("z2", -1.0, 1.0);
  const double r = kSuperTwistingInnerRadius;
  mp.exclude({{-r, r}, {-r, r}});
  const Expr k1 = mp.param("k1", k1_lo, k1_hi);
  const Expr k2 = mp.param("k2", k2_lo, k2_hi);
  const Expr rho = mp.param("rho", -L, L);
  const Expr half = plants::exact_constant(0.5);
  const Expr g1 = -(half * k1 * z1) + half * z2;
  const Expr g2 = -(k2 * z1) + abs(z1) * rho;
  verify::ItoProblem p = mp.finish({g1, g2}, {}, Eigen::Matrix2d::Identity(), Eigen::Vector2d::Zero(), 1e-3);
  const Expr four = plants::integer<Expr>(4), two = plants::integer<Expr>(2);
  const Expr v = half * ((four * k2 + k1 * k1) * z1 * z1 - two * k1 * z1 * z2 + two * z2 * z2);
  p.lyapunov_matrix.clear();
  p.lyapunov = expr::to_string(v);
  return p;
}

double super_twisting_time_factor(const Eigen::Matrix2d& Pm, const Eigen::Vector2d& q) {
  using sliver::Interval;
  UpwardRounding up;  // every bound below is an outward-rounded interval operation
  const Interval p11(Pm(0, 0)), p12(Pm(0, 1)), p22(Pm(1, 1));
  const Interval trace = p11 + p22;
  const Interval det = p11 * p22 - p12 * p12;
  // λmax ≤ tr P and λmin = det/λmax ≥ det/tr P (both eigenvalues positive when det > 0).
  if (!(det.lower() > 0)) return std::numeric_limits<double>::infinity();
  const Interval lambda_min_lo = Interval(det.lower()) / Interval(trace.upper());
  const double qmin = std::min(q(0), q(1));
  if (!(qmin > 0)) return std::numeric_limits<double>::infinity();
  const Interval gamma = Interval(qmin) / Interval(trace.upper());
  const Interval t = Interval(2.0) * sqrt(Interval(2.0)) / (Interval(gamma.lower()) * sqrt(Interval(lambda_min_lo.lower())));
  return t.upper();
}

}  // namespace sliver::runtime
