#include "runtime/dnn_observer.hpp"

#include <cmath>
#include <stdexcept>

namespace sliver::runtime {

Eigen::VectorXd SigmoidLayer::operator()(const Eigen::VectorXd& x) const {
  Eigen::VectorXd out(a.size());
  for (Eigen::Index i = 0; i < a.size(); ++i) out(i) = a(i) / (1.0 + b(i) * std::exp(-c.row(i).dot(x)));
  return out;
}

DnnObserver::DnnObserver(DnnObserverParams p) : p_(std::move(p)) {
  const Eigen::Index n = p_.nominal.A.rows();
  const auto& m = p_.nominal;
  if (m.A.cols() != n || p_.C.size() != n || p_.K1.size() != n || p_.P1.rows() != n || p_.P1.cols() != n ||
      p_.P2.rows() != n || p_.P2.cols() != n || m.W1.rows() != n || m.W2.rows() != n ||
      m.W1.cols() != m.sigma.size() || m.W2.cols() != m.phi.size() || m.sigma.c.cols() != n ||
      m.phi.c.cols() != n || p_.Lambda1.rows() != n || p_.Lambda2.rows() != n || p_.x0.size() != n)
    throw std::invalid_argument("DNN observer: matrix sizes do not match the state dimension");
  if (!(p_.delta > 0) || !(p_.lambda_xi2 > 0) || p_.k < 0 || p_.k1 < 0 || p_.k2 < 0 || p_.substeps < 1)
    throw std::invalid_argument("DNN observer: delta, Lambda_xi2 must be positive; k, k1, k2 ≥ 0; substeps ≥ 1");
  const Eigen::MatrixXd CtC = p_.C.transpose() * p_.C;
  N_ = (CtC + p_.delta * Eigen::MatrixXd::Identity(n, n)).inverse();
  PN_ = p_.P1 * N_;
  M1_ = (CtC / p_.lambda_xi2 + p_.Lambda1) * N_ * p_.P1;
  M2_ = (CtC / p_.lambda_xi2 + p_.Lambda2) * N_ * p_.P1;
  K2_ = p_.k * p_.P1.ldlt().solve(p_.C.transpose());
  x_ = p_.x0;
  W1_ = p_.W1_initial.size() ? p_.W1_initial : m.W1;
  W2_ = p_.W2_initial.size() ? p_.W2_initial : m.W2;
  if (W1_.rows() != m.W1.rows() || W1_.cols() != m.W1.cols() || W2_.rows() != m.W2.rows() || W2_.cols() != m.W2.cols())
    throw std::invalid_argument("DNN observer: initial weights differ in size from the nominal ones");
  k1_ = p_.k1;
  k2_ = p_.k2;
}

Eigen::VectorXd DnnObserver::estimate_rate(double y, double u) const {
  const double e = y - p_.C.dot(x_);
  const double s = e > 0 ? 1.0 : (e < 0 ? -1.0 : 0.0);
  return p_.nominal.A * x_ + W1_ * p_.nominal.sigma(x_) + W2_ * (p_.nominal.phi(x_) * u) + p_.K1 * e + K2_ * s;
}

namespace {

// The weight and step-size rates of one layer (see the header), W̃ = W − W*.
void layer_rates(const Eigen::MatrixXd& PN, const Eigen::MatrixXd& M, const Eigen::MatrixXd& P2,
                 const Eigen::RowVectorXd& C, double e, const Eigen::VectorXd& x, const Eigen::VectorXd& z,
                 const Eigen::MatrixXd& Wt, double k, double k_min, double c, double eps0, Eigen::MatrixXd& dW,
                 double& dk) {
  const Eigen::MatrixXd Xi = (PN * (C.transpose() * e + M * (Wt * z)) + 2.0 * (P2 * x)) * z.transpose();
  const double num = std::abs((Wt.transpose() * Xi).trace());
  const double den = Wt.squaredNorm() + c * k * std::max(0.0, k - k_min) + eps0;
  dk = -2.0 * k * k * num / den;
  dW = -k * Xi;
  if (k > 0) dW += (dk / (2.0 * k)) * Wt;
}

}  // namespace

void DnnObserver::step(double y, double u, double h) {
  const auto& m = p_.nominal;
  const double e = y - p_.C.dot(x_);
  const Eigen::VectorXd dx = estimate_rate(y, u);
  if (k1_ > 0) {
    Eigen::MatrixXd dW;
    double dk = 0;
    layer_rates(PN_, M1_, p_.P2, p_.C, e, x_, m.sigma(x_), W1_ - m.W1, k1_, p_.k1_min, p_.c, p_.eps0, dW, dk);
    W1_ += h * dW;
    k1_ = std::max(0.0, k1_ + h * dk);
  }
  if (k2_ > 0) {
    Eigen::MatrixXd dW;
    double dk = 0;
    layer_rates(PN_, M2_, p_.P2, p_.C, e, x_, m.phi(x_) * u, W2_ - m.W2, k2_, p_.k2_min, p_.c, p_.eps0, dW, dk);
    W2_ += h * dW;
    k2_ = std::max(0.0, k2_ + h * dk);
  }
  x_ += h * dx;
}

void DnnObserver::advance(double y, double u, double sample_time) {
  const double h = sample_time / p_.substeps;
  for (int i = 0; i < p_.substeps; ++i) step(y, u, h);
}

}  // namespace sliver::runtime
