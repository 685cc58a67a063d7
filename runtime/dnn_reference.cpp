#include "runtime/dnn_reference.hpp"

#include <cmath>
#include <stdexcept>

namespace sliver::runtime {

ReferenceTrajectory::ReferenceTrajectory(const Rhs& f, Eigen::VectorXd x0, double step, double horizon)
    : step_(step) {
  if (!(step > 0) || !(horizon >= 0) || horizon / step > 1e8)
    throw std::invalid_argument("reference trajectory: step must be positive and horizon / step ≤ 1e8");
  const auto n = static_cast<std::size_t>(std::ceil(horizon / step)) + 1;
  samples_.reserve(n);
  samples_.push_back(std::move(x0));
  for (std::size_t k = 1; k < n; ++k) {
    const double t = static_cast<double>(k - 1) * step;
    const Eigen::VectorXd& x = samples_.back();
    const Eigen::VectorXd k1 = f(t, x);
    const Eigen::VectorXd k2 = f(t + step / 2, x + step / 2 * k1);
    const Eigen::VectorXd k3 = f(t + step / 2, x + step / 2 * k2);
    const Eigen::VectorXd k4 = f(t + step, x + step * k3);
    samples_.push_back(x + step / 6 * (k1 + 2 * k2 + 2 * k3 + k4));
  }
}

Eigen::VectorXd ReferenceTrajectory::at(double t) const {
  if (!(t > 0)) return samples_.front();
  const double s = t / step_;
  const auto i = static_cast<std::size_t>(std::floor(s));
  if (i + 1 >= samples_.size()) return samples_.back();
  const double f = s - static_cast<double>(i);
  return (1 - f) * samples_[i] + f * samples_[i + 1];
}

}  // namespace sliver::runtime
