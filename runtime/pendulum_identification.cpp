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
  const std::size_t ct = column("t"), cx = column("x1"), cu = column("u");
  const std::size_t width = run.columns.size(), n = run.row_count();
  if (o.every < 1) throw std::invalid_argument("identification: 'every' must be >= 1");
  if (n < 2) throw std::invalid_argument("identification: the run has fewer than 2 rows");
  // Both sides one sample late, so that both are known over [t_k, t_k+1]: the angle through a
  // first-order hold from x1_{k−1} to x1_k, τ = u cos x1 held at τ_{k−1} (u is held by the plant).
  const double x10 = run.rows[cx], tau0 = run.rows[cu] * std::cos(run.rows[cx]);
  IntegralChainDifferentiator angle(o.icd, {x10, 0, 0}), filter(o.icd, {tau0, 0, 0});
  double x_prev = x10, tau_prev = tau0;
  std::vector<std::array<double, 3>> rows;
  std::vector<double> taus;
  for (std::size_t k = 0; k < n; ++k) {
    const double* r = &run.rows[k * width];
    if (r[ct] >= o.skip && k % static_cast<std::size_t>(o.every) == 0) {
      const auto& x = angle.estimate();
      const double s = std::sin(x[0]), c = std::cos(x[0]);
      rows.push_back({x[2], -s, x[1] * x[1] * s * c - x[2] * c * c});
      taus.push_back(filter.estimate()[0]);
    }
    angle.advance_ramp(x_prev, r[cx], sample_time);
    filter.advance(tau_prev, sample_time);
    x_prev = r[cx];
    tau_prev = r[cu] * std::cos(r[cx]);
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
