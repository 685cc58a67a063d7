#include "runtime/dnn_training.hpp"

#include <cmath>
#include <stdexcept>

namespace sliver::runtime {
namespace {

Eigen::VectorXd regressor(const DnnModel& m, const Eigen::VectorXd& x, double u) {
  const Eigen::VectorXd s = m.sigma(x);
  const Eigen::VectorXd p = m.phi(x) * u;
  Eigen::VectorXd z(s.size() + p.size());
  z << s, p;
  return z;
}

void check(const DnnModel& m, const TrainingRecord& r) {
  if (r.x.size() < 3 || r.u.size() != r.x.size() || !(r.dt > 0))
    throw std::invalid_argument("training record: needs ≥ 3 samples, one input per sample and dt > 0");
  for (const auto& x : r.x)
    if (x.size() != m.A.rows()) throw std::invalid_argument("training record: state size differs from A");
}

void solve_weights(DnnModel& m, const Eigen::MatrixXd& Gamma, const Eigen::MatrixXd& Psi, double ridge) {
  const Eigen::Index q = Gamma.rows();
  const double scale = Gamma.trace() / static_cast<double>(q);
  const Eigen::MatrixXd G = Gamma + ridge * (scale > 0 ? scale : 1.0) * Eigen::MatrixXd::Identity(q, q);
  // Φ = Ψ Γ⁻¹  ⇔  Γ Φᵀ = Ψᵀ (Γ symmetric)
  const Eigen::MatrixXd Phi = G.ldlt().solve(Psi.transpose()).transpose();
  m.W1 = Phi.leftCols(m.sigma.size());
  m.W2 = Phi.rightCols(m.phi.size());
}

}  // namespace

void train_least_squares(DnnModel& m, const TrainingRecord& r, const LeastSquaresTraining& o) {
  check(m, r);
  const auto w = static_cast<std::size_t>(std::max(1.0, std::round(o.window / r.dt)));
  if (r.x.size() <= w) throw std::invalid_argument("training record: shorter than the window");
  const Eigen::Index n = m.A.rows(), q = m.sigma.size() + m.phi.size();
  std::vector<Eigen::VectorXd> z(r.x.size());
  std::vector<Eigen::VectorXd> ax(r.x.size());
  for (std::size_t k = 0; k < r.x.size(); ++k) {
    z[k] = regressor(m, r.x[k], r.u[k]);
    ax[k] = m.A * r.x[k];
  }
  // Running trapezoidal integrals, so each window is a difference of two prefix sums.
  std::vector<Eigen::VectorXd> iz(r.x.size(), Eigen::VectorXd::Zero(q)), iax(r.x.size(), Eigen::VectorXd::Zero(n));
  for (std::size_t k = 1; k < r.x.size(); ++k) {
    // u is held over a step: the input of [t_{k−1}, t_k) is u_{k−1} at both ends of the step.
    const Eigen::VectorXd zr = regressor(m, r.x[k], r.u[k - 1]);
    iz[k] = iz[k - 1] + 0.5 * r.dt * (z[k - 1] + zr);
    iax[k] = iax[k - 1] + 0.5 * r.dt * (ax[k - 1] + ax[k]);
  }
  Eigen::MatrixXd Gamma = Eigen::MatrixXd::Zero(q, q), Psi = Eigen::MatrixXd::Zero(n, q);
  for (std::size_t k = w; k < r.x.size(); ++k) {
    const Eigen::VectorXd X = iz[k] - iz[k - w];
    const Eigen::VectorXd Y = r.x[k] - r.x[k - w] - (iax[k] - iax[k - w]);
    Gamma += X * X.transpose() * r.dt;
    Psi += Y * X.transpose() * r.dt;
  }
  solve_weights(m, Gamma, Psi, o.ridge);
}

double train_integral_sliding_mode(DnnModel& m, const TrainingRecord& r, const IsmTraining& o) {
  check(m, r);
  if (!(o.gain > 0) || !(o.tau > 0) || o.substeps < 1)
    throw std::invalid_argument("ISM training: gain and tau must be positive, substeps ≥ 1");
  const Eigen::Index n = m.A.rows(), q = m.sigma.size() + m.phi.size();
  const double h = r.dt / o.substeps;
  Eigen::VectorXd chi = -r.x[0], v_av = Eigen::VectorXd::Zero(n);  // s(0) = χ(0) + x̄(0) = 0
  Eigen::MatrixXd Gamma = Eigen::MatrixXd::Zero(q, q), Psi = Eigen::MatrixXd::Zero(n, q);
  double err2 = 0;
  std::size_t used = 0;
  for (std::size_t k = 0; k + 1 < r.x.size(); ++k) {
    for (int i = 0; i < o.substeps; ++i) {
      const double f = static_cast<double>(i) / o.substeps;
      const Eigen::VectorXd xbar = (1 - f) * r.x[k] + f * r.x[k + 1];
      const Eigen::VectorXd s = chi + xbar;
      const double ns = s.norm();
      const Eigen::VectorXd v = ns > 0 ? Eigen::VectorXd(o.gain * s / ns) : Eigen::VectorXd::Zero(n);
      chi -= h * v;
      v_av += (h / o.tau) * (v - v_av);
    }
    const std::size_t j = k + 1;
    if (static_cast<double>(j) * r.dt < o.settle || j + 1 >= r.x.size()) continue;
    const Eigen::VectorXd z = regressor(m, r.x[j], r.u[j]);
    const Eigen::VectorXd Y = v_av - m.A * r.x[j];
    Gamma += z * z.transpose() * r.dt;
    Psi += Y * z.transpose() * r.dt;
    const Eigen::VectorXd xdot = (r.x[j + 1] - r.x[j - 1]) / (2 * r.dt);
    err2 += (v_av - xdot).squaredNorm();
    ++used;
  }
  if (used == 0) throw std::invalid_argument("ISM training: the record ends before the settling time");
  solve_weights(m, Gamma, Psi, o.ridge);
  return std::sqrt(err2 / static_cast<double>(used));
}

Eigen::VectorXd model_residual_rms(const DnnModel& m, const TrainingRecord& r) {
  check(m, r);
  Eigen::VectorXd acc = Eigen::VectorXd::Zero(m.A.rows());
  for (std::size_t k = 1; k + 1 < r.x.size(); ++k) {
    const Eigen::VectorXd xdot = (r.x[k + 1] - r.x[k - 1]) / (2 * r.dt);
    acc += (xdot - m.rhs(r.x[k], r.u[k])).cwiseAbs2();
  }
  return (acc / static_cast<double>(r.x.size() - 2)).cwiseSqrt();
}

}  // namespace sliver::runtime
