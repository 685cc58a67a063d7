// hosm-differentiator: the sup error of each z_i after convergence, swept over the sampling step τ
// (noise free) and over a bounded noise amplitude ε (τ fixed), with the fitted log-log slopes beside
// Levant's asymptotic orders τ^{n−i+1} and ε^{(n−i+1)/(n+1)}.
#include <array>
#include <cmath>
#include <cstdint>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "numerics/decimal.hpp"
#include "runtime/hosm_differentiator.hpp"
#include "runtime/output_set.hpp"
#include "runtime/reproduce_hosm.hpp"

namespace sliver::runtime {
namespace {

using namespace repro;


constexpr double kHorizon = 30.0, kFrom = 20.0;  // errors measured over [20, 30] s (converged by then)
constexpr double kNoiseTau = 1e-4;

// Uniform in [−1, 1] from a 64-bit generator (same stream on every platform).
double uniform(std::mt19937_64& g) { return static_cast<double>(g() >> 11) * 0x1p-52 - 1.0; }

std::array<double, 6> sup_errors(int n, DifferentiatorScheme scheme, double tau, double eps, std::uint64_t seed) {
  HosmDifferentiator d(n, hosm_test_lipschitz(n), scheme);
  d.reset(hosm_test_signal(0, 0.0));
  std::mt19937_64 g(seed);
  std::array<double, 6> w{};
  const auto steps = static_cast<long>(std::llround(kHorizon / tau));
  for (long k = 0; k < steps; ++k) {
    const double t = static_cast<double>(k) * tau;
    if (t >= kFrom)
      for (int i = 0; i <= n; ++i) w[static_cast<std::size_t>(i)] = std::max(w[static_cast<std::size_t>(i)], std::abs(d.z(i) - hosm_test_signal(i, t)));
    const double noise = eps > 0 ? eps * uniform(g) : 0.0;
    d.step(hosm_test_signal(0, t) + noise, tau);
  }
  return w;
}


std::string range_text(const std::vector<double>& v) { return fmt(v.front()) + " … " + fmt(v.back()); }

struct Sweep {
  std::vector<double> x;
  std::vector<std::array<double, 6>> err;
};

void write_sweep(ReproduceContext& ctx, const std::string& name, const std::string& xname, int n, const Sweep& s) {
  std::ostringstream out;
  out << xname;
  for (int i = 0; i <= n; ++i) out << ",e" << i;
  out << "\n";
  for (std::size_t k = 0; k < s.x.size(); ++k) {
    out << format_double(s.x[k]);
    for (int i = 0; i <= n; ++i) out << "," << format_double(s.err[k][static_cast<std::size_t>(i)]);
    out << "\n";
  }
  write_file_atomic(ctx.path(name), out.str());
  ctx.file(name);
}

PlotPanel loglog(const std::string& csv, const std::string& xname, int n, const std::string& title) {
  PlotPanel p;
  p.title = title;
  p.xlabel = "log10 " + xname;
  p.ylabel = "log10 sup error";
  for (int i = 0; i <= n; ++i)
    p.series.push_back(PlotSeries{csv, "(log10(" + col(xname) + "))", "(log10(" + col("e" + std::to_string(i)) + "))",
                                  "z" + std::to_string(i), "linespoints"});
  return p;
}

}  // namespace

double hosm_test_signal(int k, double t) {
  double a = 0, b = 0;
  switch (k % 4) {
    case 0: a = std::sin(t), b = std::cos(t / 2); break;
    case 1: a = std::cos(t), b = -std::sin(t / 2); break;
    case 2: a = -std::sin(t), b = -std::cos(t / 2); break;
    default: a = -std::cos(t), b = std::sin(t / 2); break;
  }
  return a + 0.5 * std::ldexp(b, -k);
}
double hosm_test_lipschitz(int n) { return 1.0 + std::ldexp(1.0, -(n + 2)); }

double log_log_slope(const std::vector<double>& x, const std::vector<double>& y) {
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  const double m = static_cast<double>(x.size());
  for (std::size_t i = 0; i < x.size(); ++i) {
    const double a = std::log(x[i]), b = std::log(y[i]);
    sx += a, sy += b, sxx += a * a, sxy += a * b;
  }
  return (m * sxy - sx * sy) / (m * sxx - sx * sx);
}

void reproduce_hosm_differentiator(ReproduceContext& ctx) {
  auto& rows = ctx.report.rows;
  Figure tau_fig{"fig_tau_sweep.png", {}, 2, 5, 1800, 700};
  Figure noise_fig{"fig_noise_sweep.png", {}, 1, 5, 1800, 380};
  const std::string signal_text = "f = sin t + 0.5 cos(t/2), L = 1 + 2^-(n+2), z(0) = (f(0), 0, ...), sup over t in [20, 30] s";
  for (auto scheme : {DifferentiatorScheme::taylor, DifferentiatorScheme::euler}) {
    const std::string sname = differentiator_scheme_name(scheme);
    for (int n = 1; n <= 5; ++n) {
      ctx.note("tau sweep, " + sname + ", n = " + std::to_string(n));
      // Four halvings; the largest step is chosen so that the smallest error stays well above rounding
      // (n = 5 at τ = 1.25e-3 would put z_0's error near 1e-15).
      Sweep s;
      const double tau_max = n >= 4 ? 0.02 : 0.01;
      for (int k = 0; k < 4; ++k) {
        s.x.push_back(std::ldexp(tau_max, -k));
        s.err.push_back(sup_errors(n, scheme, s.x.back(), 0.0, 1));
      }
      const std::string csv = "tau_" + sname + "_n" + std::to_string(n) + ".csv";
      write_sweep(ctx, csv, "tau", n, s);
      tau_fig.panels.push_back(loglog(csv, "tau", n, sname + ", n = " + std::to_string(n)));
      for (int i = 0; i <= n; ++i) {
        std::vector<double> y;
        for (const auto& e : s.err) y.push_back(e[static_cast<std::size_t>(i)]);
        const double fitted = log_log_slope(s.x, y);
        ctx.report.extra["tau_slopes"][sname][std::to_string(n)].push_back(fitted);
        const bool holds = std::abs(fitted - (n - i + 1)) <= 0.15;
        const std::string why = scheme == DifferentiatorScheme::euler
                                    ? "; off by more than 0.15: Euler drops the Taylor terms tau^j/j! z_{i+j}, a local "
                                      "error of order tau^2 in z_i that the sliding terms must absorb"
                                    : "; off by more than 0.15";
        rows.push_back({"exponent tau z_" + std::to_string(i) + " n=" + std::to_string(n) +
                            (scheme == DifferentiatorScheme::euler ? " (Euler)" : ""),
                        std::to_string(n - i + 1), fmt(fitted, 3),
                        (i == 0 && n == 1 ? signal_text + "; " : std::string()) + "tau = " + range_text(s.x) + " s" +
                            (holds ? "" : why)});
      }
    }
  }
  // Noise sweep, Taylor discretisation, τ fixed: ε over three decades starting where the noise error
  // dominates the sampling error L τ^{n+1} by orders of magnitude.
  for (int n = 1; n <= 5; ++n) {
    ctx.note("noise sweep, n = " + std::to_string(n));
    const double eps_min = n <= 2 ? 1e-5 : (n == 3 ? 1e-6 : 1e-8);
    Sweep s;
    for (int k = 0; k < 4; ++k) {
      s.x.push_back(eps_min * std::pow(10.0, k));
      s.err.push_back(sup_errors(n, DifferentiatorScheme::taylor, kNoiseTau, s.x.back(), 1));
    }
    const std::string csv = "noise_n" + std::to_string(n) + ".csv";
    write_sweep(ctx, csv, "eps", n, s);
    noise_fig.panels.push_back(loglog(csv, "eps", n, "noise, n = " + std::to_string(n)));
    for (int i = 0; i <= n; ++i) {
      std::vector<double> y;
      for (const auto& e : s.err) y.push_back(e[static_cast<std::size_t>(i)]);
      const double fitted = log_log_slope(s.x, y);
      ctx.report.extra["noise_slopes"][std::to_string(n)].push_back(fitted);
      const double theory = static_cast<double>(n - i + 1) / (n + 1);
      rows.push_back({"exponent noise z_" + std::to_string(i) + " n=" + std::to_string(n),
                      std::to_string(n - i + 1) + "/" + std::to_string(n + 1) + " = " +
                          fmt(theory, 3),
                      fmt(fitted, 3),
                      (i == 0 ? "Taylor discretisation, tau = 1e-4 s, uniform noise in [-eps, eps] (seed 1), eps = " +
                                    range_text(s.x)
                              : std::string()) +
                          (std::abs(fitted - theory) <= 0.15 ? "" : "; off by more than 0.15")});
    }
  }
  figures(ctx, {tau_fig, noise_fig});
}

}  // namespace sliver::runtime
