#include "runtime/super_twisting_certificate.hpp"

#include <cmath>
#include <cstdio>
#include <nlopt.hpp>
#include <string>
#include <vector>
#include <numbers>
#include <stdexcept>
#include <utility>

#include "numerics/decimal.hpp"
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

// The zeta plane's annulus inner_radius <= |zeta|_inf <= 1: the states z1, z2 and the excluded box.
// Homogeneity reduces every super-twisting certificate here to this compact set.
std::pair<Expr, Expr> zeta_annulus(ModelProblem& mp, double inner_radius) {
  const Expr z1 = mp.state("z1", -1.0, 1.0);
  const Expr z2 = mp.state("z2", -1.0, 1.0);
  mp.exclude({{-inner_radius, inner_radius}, {-inner_radius, inner_radius}});
  return {z1, z2};
}

// The super-twisting loop in zeta after the time change dt' = dt/|zeta1| (k1, k2 constants or
// parameters): zeta1' = (-k1 zeta1 + zeta2)/2, zeta2' = -k2 zeta1 + |zeta1| rho.
std::vector<Expr> zeta_field(const Expr& z1, const Expr& z2, const Expr& k1, const Expr& k2, const Expr& rho) {
  const Expr half = plants::exact_constant(0.5);
  return {-(half * k1 * z1) + half * z2, -(k2 * z1) + abs(z1) * rho};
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
  const auto [z1, z2] = zeta_annulus(mp, kSuperTwistingInnerRadius);
  const Expr rho = mp.param("rho", -k.L, k.L);
  auto& sym = mp.symbols();
  const std::vector<Expr> field = zeta_field(z1, z2, sym("k1", k.k1), sym("k2", k.k2), rho);
  LoopProblem out;
  out.problem = mp.finish(field, {}, P, q, 1e-3);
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
  const auto [z1, z2] = zeta_annulus(mp, kSuperTwistingInnerRadius);
  const Expr k1 = mp.param("k1", k1_lo, k1_hi);
  const Expr k2 = mp.param("k2", k2_lo, k2_hi);
  const Expr rho = mp.param("rho", -L, L);
  const Expr half = plants::exact_constant(0.5);
  verify::ItoProblem p = mp.finish(zeta_field(z1, z2, k1, k2, rho), {}, Eigen::Matrix2d::Identity(), Eigen::Vector2d::Zero(), 1e-3);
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

namespace {

// ζ1^{4−j} ζ2^j and its gradient.
struct QuarticTerms {
  double m[5], d1[5], d2[5];
  QuarticTerms(double a, double b) {
    const double pa[5] = {1, a, a * a, a * a * a, a * a * a * a}, pb[5] = {1, b, b * b, b * b * b, b * b * b * b};
    for (int j = 0; j < 5; ++j) {
      m[j] = pa[4 - j] * pb[j];
      d1[j] = j < 4 ? (4 - j) * pa[3 - j] * pb[j] : 0.0;
      d2[j] = j > 0 ? j * pa[4 - j] * pb[j - 1] : 0.0;
    }
  }
};

// Samples of half the unit ∞-sphere (the other half is its mirror: W(−ζ) = W(ζ), g(−ζ, −ρ) = −g(ζ, ρ)).
std::vector<std::pair<double, double>> half_square(int n) {
  std::vector<std::pair<double, double>> pts;
  for (int i = 0; i <= n; ++i) {
    const double s = -1.0 + 2.0 * i / n;
    pts.emplace_back(1.0, s);
    pts.emplace_back(s, 1.0);
  }
  return pts;
}

// −max over the samples and ρ = ±L of ∇W·g.
double quartic_margin(const SuperTwistingGains& k, const std::array<double, 5>& c, int n) {
  double worst = -1e300;
  for (const auto& [a, b] : half_square(n)) {
    const QuarticTerms t(a, b);
    double w1 = 0, w2 = 0;
    for (int j = 0; j < 5; ++j) w1 += c[static_cast<std::size_t>(j)] * t.d1[j], w2 += c[static_cast<std::size_t>(j)] * t.d2[j];
    worst = std::max(worst, w1 * (-0.5 * k.k1 * a + 0.5 * b) - w2 * k.k2 * a + k.L * std::abs(a) * std::abs(w2));
  }
  return -worst;
}

struct QuarticLp {
  std::vector<SuperTwistingGains> corners;  // ∇W·g is affine in (k1, k2, ρ): its vertices cover the box
  std::vector<std::pair<double, double>> pts;
};

// Rows per sample: ∇W·g + t ≤ 0 at every corner and ρ = ±L, then W − 1 ≤ 0 and 0.001 − W ≤ 0;
// variables c0..c4, t.
void quartic_rows(unsigned m, double* res, unsigned nv, const double* x, double* grad, void* data) {
  const auto* lp = static_cast<const QuarticLp*>(data);
  unsigned r = 0;
  const auto put = [&](const double* row, double off) {
    double v = off;
    for (unsigned j = 0; j < nv; ++j) {
      v += row[j] * x[j];
      if (grad) grad[r * nv + j] = row[j];
    }
    if (r < m) res[r] = v;
    ++r;
  };
  for (const auto& [a, b] : lp->pts) {
    const QuarticTerms t(a, b);
    double row[6] = {};
    for (const auto& k : lp->corners) {
      const double g1 = -0.5 * k.k1 * a + 0.5 * b;
      for (const double rho : {-k.L, k.L}) {
        const double g2 = -k.k2 * a + std::abs(a) * rho;
        for (int j = 0; j < 5; ++j) row[j] = t.d1[j] * g1 + t.d2[j] * g2;
        row[5] = 1;
        put(row, 0);
      }
    }
    for (int j = 0; j < 5; ++j) row[j] = t.m[j];
    row[5] = 0;
    put(row, -1);
    for (int j = 0; j < 5; ++j) row[j] = -t.m[j];
    put(row, 0.001);
  }
}

double round7(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.7g", v);
  return std::stod(buf);
}

}  // namespace

SuperTwistingQuartic super_twisting_quartic(const SuperTwistingGains& k) {
  return super_twisting_quartic_box(k.L, k.k1, k.k1, k.k2, k.k2, 200);
}

SuperTwistingQuartic super_twisting_quartic_box(double L, double k1_lo, double k1_hi, double k2_lo, double k2_hi,
                                                int samples) {
  QuarticLp lp{{}, half_square(samples)};
  for (const double a : {k1_lo, k1_hi})
    for (const double b : {k2_lo, k2_hi}) {
      bool seen = false;  // a single pair or an edge: each distinct corner once
      for (const auto& c : lp.corners) seen = seen || (c.k1 == a && c.k2 == b);
      if (!seen) lp.corners.push_back({a, b, L});
    }
  nlopt::opt opt(nlopt::LD_SLSQP, 6);
  opt.set_lower_bounds(std::vector<double>{-50, -50, -50, -50, -50, -10});
  opt.set_upper_bounds(std::vector<double>{50, 50, 50, 50, 50, 10});
  opt.set_max_objective(
      [](unsigned, const double* x, double* g, void*) {
        if (g) std::fill(g, g + 6, 0.0), g[5] = 1;
        return x[5];
      },
      nullptr);
  const std::size_t rows = lp.pts.size() * (2 * lp.corners.size() + 2);
  opt.add_inequality_mconstraint(quartic_rows, &lp, std::vector<double>(rows, 1e-12));
  opt.set_xtol_rel(1e-10);
  opt.set_maxeval(500);
  // Start: the square of a quadratic form that is positive definite, W = (ζ1² − ζ1ζ2 + ζ2²)²/4.
  std::vector<double> x{0.25, -0.5, 0.75, -0.5, 0.25, -1.0};
  double value = 0;
  try {
    opt.optimize(x, value);
  } catch (const std::exception&) {
    // SLSQP may stop on round-off near the optimum; its last point is still a candidate, checked below.
  }
  SuperTwistingQuartic f;
  for (std::size_t j = 0; j < 5; ++j) f.c[j] = round7(x[j]);
  f.sampled_margin = 1e300;
  for (const auto& k : lp.corners) f.sampled_margin = std::min(f.sampled_margin, quartic_margin(k, f.c, 20 * samples));
  f.sampled_min = 1e300;
  for (const auto& [a, b] : half_square(20 * samples)) {
    const QuarticTerms t(a, b);
    double w = 0;
    for (int j = 0; j < 5; ++j) w += f.c[static_cast<std::size_t>(j)] * t.m[j];
    f.sampled_min = std::min(f.sampled_min, w);
  }
  return f;
}

double super_twisting_quartic_rate(const SuperTwistingQuartic& form) {
  const double r = kSuperTwistingQuarticInnerRadius;
  return form.sampled_margin > 0 ? r * r * r * form.sampled_margin / 4 : 0.0;
}

std::string super_twisting_quartic_text(const SuperTwistingQuartic& form) {
  static const char* mono[5] = {"z1^4", "z1^3*z2", "z1^2*z2^2", "z1*z2^3", "z2^4"};
  std::string s;
  for (std::size_t j = 0; j < 5; ++j)
    s += (j == 0 ? "" : " + ") + format_double(form.c[j]) + "*" + mono[j];
  return s;
}

namespace {

Expr quartic_expr(plants::SymbolTable<Expr>& sym, const SuperTwistingQuartic& form, const Expr& z1, const Expr& z2) {
  Expr w = plants::integer<Expr>(0);
  for (int j = 0; j < 5; ++j) {
    Expr term = sym("c" + std::to_string(j), form.c[static_cast<std::size_t>(j)]);
    if (4 - j > 0) term = term * (4 - j == 1 ? z1 : pow_int(z1, 4 - j));
    if (j > 0) term = term * (j == 1 ? z2 : pow_int(z2, j));
    w = j == 0 ? term : w + term;
  }
  return w;
}

}  // namespace

LoopProblem super_twisting_quartic_problem(const SuperTwistingGains& k, const SuperTwistingQuartic& form, double q) {
  if (!(k.L >= 0) || !(k.k1 > 0) || !(k.k2 > 0)) throw std::invalid_argument("super-twisting: k1, k2 > 0, L >= 0");
  ModelProblem mp;
  const auto [z1, z2] = zeta_annulus(mp, kSuperTwistingQuarticInnerRadius);
  const Expr rho = mp.param("rho", -k.L, k.L);
  auto& sym = mp.symbols();
  const std::vector<Expr> field = zeta_field(z1, z2, sym("k1", k.k1), sym("k2", k.k2), rho);
  const Expr w = quartic_expr(sym, form, z1, z2);
  LoopProblem out;
  out.problem = mp.finish(field, {}, Eigen::Matrix2d::Identity(), Eigen::Vector2d(q, q), 1e-3);
  out.problem.lyapunov_matrix.clear();
  out.problem.lyapunov = expr::to_string(w);
  out.covers =
      "super-twisting loop x1' = -k1 |x1|^(1/2) sign x1 + x2, x2' = -k2 sign x1 + rho, |rho| <= L, in zeta = "
      "(|x1|^(1/2) sign x1, x2) after the time change dt' = dt/|zeta1|: the quartic form W(zeta) decreases at "
      "the rate q on the annulus 3/4 <= |zeta|_inf <= 1, hence (homogeneity) everywhere, in finite time "
      "(with W > 0, proved separately)";
  return out;
}

double super_twisting_quartic_positivity_rate(const SuperTwistingQuartic& form) {
  const double r = kSuperTwistingQuarticInnerRadius;
  return form.sampled_min > 0 ? r * r * r * form.sampled_min / 4 : 0.0;
}

LoopProblem super_twisting_quartic_positivity(const SuperTwistingQuartic& form, double q) {
  ModelProblem mp;
  const auto [z1, z2] = zeta_annulus(mp, kSuperTwistingQuarticInnerRadius);
  const Expr quarter = plants::exact_constant(0.25);
  const Expr w = quartic_expr(mp.symbols(), form, z1, z2);
  LoopProblem out;
  out.problem = mp.finish({-(quarter * z1), -(quarter * z2)}, {}, Eigen::Matrix2d::Identity(), Eigen::Vector2d(q, q), 1e-3);
  out.problem.lyapunov_matrix.clear();
  out.problem.lyapunov = expr::to_string(w);
  out.covers = "positivity of the quartic form: grad W . (-zeta/4) = -W (Euler), so -W + q |zeta|_1 < 0 on the annulus "
               "3/4 <= |zeta|_inf <= 1 means W > 0 there, hence on every zeta != 0";
  return out;
}

verify::ItoProblem super_twisting_quartic_gain_problem(const SuperTwistingQuartic& form, double L, double k1_lo,
                                                       double k1_hi, double k2_lo, double k2_hi) {
  if (!(k2_lo > 0) || !(k1_lo > 0) || !(k1_lo < k1_hi) || !(k2_lo < k2_hi) || !(L >= 0))
    throw std::invalid_argument("super-twisting quartic gain box: 0 < k1_lo < k1_hi, 0 < k2_lo < k2_hi, L >= 0");
  ModelProblem mp;
  const auto [z1, z2] = zeta_annulus(mp, kSuperTwistingQuarticInnerRadius);
  const Expr k1 = mp.param("k1", k1_lo, k1_hi);
  const Expr k2 = mp.param("k2", k2_lo, k2_hi);
  const Expr rho = mp.param("rho", -L, L);
  const Expr w = quartic_expr(mp.symbols(), form, z1, z2);
  verify::ItoProblem p = mp.finish(zeta_field(z1, z2, k1, k2, rho), {},
                                   Eigen::Matrix2d::Identity(), Eigen::Vector2d::Zero(), 1e-3);
  p.lyapunov_matrix.clear();
  p.lyapunov = expr::to_string(w);
  return p;
}

double super_twisting_quartic_time_factor(const SuperTwistingQuartic& form, double q) {
  using sliver::Interval;
  if (!(q > 0)) return std::numeric_limits<double>::infinity();
  UpwardRounding up;
  Interval c(0.0);
  for (double v : form.c) c = c + Interval(std::abs(v));
  const Interval root = sqrt(Interval(c.upper()));
  const Interval c34 = root * sqrt(Interval(root.upper()));  // C^{3/4} = C^{1/2} C^{1/4}
  return (Interval(4.0) * Interval(c34.upper()) / Interval(q)).upper();
}

}  // namespace sliver::runtime
