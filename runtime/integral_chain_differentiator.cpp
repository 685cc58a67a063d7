#include "runtime/integral_chain_differentiator.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <stdexcept>

namespace sliver::runtime {

IntegralChainDifferentiator::IntegralChainDifferentiator(IcdParams params, std::array<double, 3> x0)
    : p_(params), x_(x0) {
  if (!(p_.omega > 0) || p_.substeps < 1) throw std::invalid_argument("ICD: omega must be positive, substeps >= 1");
}

void IntegralChainDifferentiator::derivative(const std::array<double, 3>& x, double y, std::array<double, 3>& dx) const {
  const double w = p_.omega;
  dx[0] = x[1];
  dx[1] = x[2];
  dx[2] = -p_.gamma1 / (w * w * w) * (x[0] - y) - p_.gamma2 / (w * w) * x[1] - p_.gamma3 / w * x[2];
}

void IntegralChainDifferentiator::advance(double y, double dt) {
  const double h = dt / p_.substeps;
  std::array<double, 3> k1, k2, k3, k4, tmp;
  for (int s = 0; s < p_.substeps; ++s) {
    derivative(x_, y, k1);
    for (int i = 0; i < 3; ++i) tmp[i] = x_[i] + 0.5 * h * k1[i];
    derivative(tmp, y, k2);
    for (int i = 0; i < 3; ++i) tmp[i] = x_[i] + 0.5 * h * k2[i];
    derivative(tmp, y, k3);
    for (int i = 0; i < 3; ++i) tmp[i] = x_[i] + h * k3[i];
    derivative(tmp, y, k4);
    for (int i = 0; i < 3; ++i) x_[i] += h / 6.0 * (k1[i] + 2 * k2[i] + 2 * k3[i] + k4[i]);
  }
}

void IntegralChainDifferentiator::advance_ramp(double y0, double y1, double dt) {
  const double h = dt / p_.substeps;
  std::array<double, 3> k1, k2, k3, k4, tmp;
  for (int s = 0; s < p_.substeps; ++s) {
    const double ya = y0 + (y1 - y0) * s / p_.substeps, yb = y0 + (y1 - y0) * (s + 0.5) / p_.substeps,
                 yc = y0 + (y1 - y0) * (s + 1.0) / p_.substeps;
    derivative(x_, ya, k1);
    for (int i = 0; i < 3; ++i) tmp[i] = x_[i] + 0.5 * h * k1[i];
    derivative(tmp, yb, k2);
    for (int i = 0; i < 3; ++i) tmp[i] = x_[i] + 0.5 * h * k2[i];
    derivative(tmp, yb, k3);
    for (int i = 0; i < 3; ++i) tmp[i] = x_[i] + h * k3[i];
    derivative(tmp, yc, k4);
    for (int i = 0; i < 3; ++i) x_[i] += h / 6.0 * (k1[i] + 2 * k2[i] + 2 * k3[i] + k4[i]);
  }
}

std::array<std::complex<double>, 3> IntegralChainDifferentiator::poles(const IcdParams& p) {
  const double w = p.omega;
  Eigen::Matrix3d companion;
  companion << 0, 1, 0, 0, 0, 1, -p.gamma1 / (w * w * w), -p.gamma2 / (w * w), -p.gamma3 / w;
  const Eigen::Vector3cd ev = Eigen::EigenSolver<Eigen::Matrix3d>(companion).eigenvalues();
  std::array<std::complex<double>, 3> out{ev(0), ev(1), ev(2)};
  std::sort(out.begin(), out.end(), [](const auto& a, const auto& b) {
    return a.real() != b.real() ? a.real() < b.real() : a.imag() < b.imag();
  });
  return out;
}

}  // namespace sliver::runtime
