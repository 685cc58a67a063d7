#include "runtime/pendulum_identification.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace sliver::runtime {

PendulumRegression pendulum_regression(const SimResult& run, double sample_time, const RegressionOptions& o) {
  auto column = [&](const std::string& name) {
    const auto it = std::find(run.columns.begin(), run.columns.end(), name);
    if (it == run.columns.end()) throw std::invalid_argument("identification: the run has no column " + name);
    return static_cast<std::size_t>(it - run.columns.begin());
  };
  const std::size_t ct = column("t"), cx = column("x1"), cu = column("u"), c1 = column("x1_hat"),
                    c2 = column("x2_hat"), c3 = column("x3_hat");
  const std::size_t width = run.columns.size(), n = run.row_count();
  if (o.every < 1) throw std::invalid_argument("identification: 'every' must be >= 1");
  IntegralChainDifferentiator filter(o.icd, {0, 0, 0});
  std::vector<std::array<double, 4>> rows;
  std::vector<double> taus;
  for (std::size_t k = 0; k < n; ++k) {
    const double* r = &run.rows[k * width];
    // The filtered τ at t_k (before advancing, as the law's estimates at t_k).
    if (r[ct] >= o.skip && k % static_cast<std::size_t>(o.every) == 0) {
      const double x1 = r[c1], x2 = r[c2], x3 = r[c3];
      const double s = std::sin(x1), c = std::cos(x1);
      rows.push_back({x3, -s, x2 * x2 * s * c - x3 * c * c, 0});
      taus.push_back(filter.estimate()[0]);
    }
    filter.advance(r[cu] * std::cos(r[cx]), sample_time);
  }
  if (rows.empty()) throw std::invalid_argument("identification: no rows after the skipped transient");
  PendulumRegression out;
  out.Y.resize(static_cast<Eigen::Index>(rows.size()), 3);
  out.tau.resize(static_cast<Eigen::Index>(rows.size()));
  for (std::size_t i = 0; i < rows.size(); ++i) {
    for (int j = 0; j < 3; ++j) out.Y(static_cast<Eigen::Index>(i), j) = rows[i][static_cast<std::size_t>(j)];
    out.tau(static_cast<Eigen::Index>(i)) = taus[i];
  }
  return out;
}

Eigen::Vector3d least_squares_theta(const PendulumRegression& r) { return r.Y.householderQr().solve(r.tau); }

IdentificationResult identify_theta_de(const PendulumRegression& r, const Eigen::Vector3d& lower,
                                       const Eigen::Vector3d& upper, const synthesis::DifferentialEvolutionOptions& o) {
  IdentificationResult out;
  out.de = synthesis::differential_evolution(
      [&r](const Eigen::VectorXd& theta) { return r.criterion(theta.head<3>()); }, lower, upper, o);
  out.theta = out.de.best.head<3>();
  out.criterion = out.de.best_objective;
  return out;
}

}  // namespace sliver::runtime
