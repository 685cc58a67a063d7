#include "runtime/observer_luenberger.hpp"

namespace sliver::runtime {

LuenbergerObserver::LuenbergerObserver(Eigen::MatrixXd A, Eigen::VectorXd B, Eigen::RowVectorXd C,
                                       Eigen::VectorXd L, Eigen::VectorXd x0, int substeps)
    : A_(std::move(A)), B_(std::move(B)), C_(std::move(C)), L_(std::move(L)), x_(std::move(x0)),
      substeps_(substeps) {}

void LuenbergerObserver::set_model(Eigen::MatrixXd A, Eigen::VectorXd B, Eigen::VectorXd L) {
  A_ = std::move(A);
  B_ = std::move(B);
  L_ = std::move(L);
}

void LuenbergerObserver::advance(double y, double u, double sample_time) {
  // The innovation y_k − C x̂(t_k) is held over the sample (not the measurement: holding y_k would
  // pull x̂ towards a stale value and lag it by about Ts/2).
  const double h = sample_time / substeps_;
  const Eigen::VectorXd injection = L_ * (y - (C_ * x_).value());
  auto f = [&](const Eigen::VectorXd& x) -> Eigen::VectorXd { return A_ * x + B_ * u + injection; };
  for (int s = 0; s < substeps_; ++s) {
    const Eigen::VectorXd k1 = f(x_);
    const Eigen::VectorXd k2 = f(x_ + 0.5 * h * k1);
    const Eigen::VectorXd k3 = f(x_ + 0.5 * h * k2);
    const Eigen::VectorXd k4 = f(x_ + h * k3);
    x_ += h / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
  }
}

}  // namespace sliver::runtime
