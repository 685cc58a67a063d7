#include "runtime/hosm_differentiator.hpp"

#include <cmath>
#include <stdexcept>

namespace sliver::runtime {

DifferentiatorScheme differentiator_scheme(const std::string& name) {
  if (name == "euler") return DifferentiatorScheme::euler;
  if (name == "taylor") return DifferentiatorScheme::taylor;
  throw std::invalid_argument("unknown differentiator discretisation \"" + name + "\" (euler, taylor)");
}

std::string differentiator_scheme_name(DifferentiatorScheme scheme) {
  return scheme == DifferentiatorScheme::euler ? "euler" : "taylor";
}

HosmDifferentiator::HosmDifferentiator(int order, double lipschitz, DifferentiatorScheme scheme)
    : n_(order), L_(lipschitz), scheme_(scheme) {
  if (order < 1 || order > kMaxOrder) throw std::invalid_argument("differentiator order must be in 1..5");
  if (!(lipschitz > 0) || !std::isfinite(lipschitz)) throw std::invalid_argument("differentiator L must be positive");
  for (int k = 0; k <= n_; ++k) {
    const int m = n_ - k;  // λ index and the degree below the top derivative
    gain_[static_cast<std::size_t>(k)] = kLevantLambdas[static_cast<std::size_t>(m)] * std::pow(L_, 1.0 / (m + 1));
    power_[static_cast<std::size_t>(k)] = static_cast<double>(m) / (m + 1);
  }
}

void HosmDifferentiator::reset(double f0, const std::array<double, kMaxOrder + 1>& higher) {
  z_ = higher;
  z_[0] = f0;
  for (int k = n_ + 1; k <= kMaxOrder; ++k) z_[static_cast<std::size_t>(k)] = 0;
}

namespace {
double signed_power(double x, double a) {
  if (a == 0) return x > 0 ? 1.0 : (x < 0 ? -1.0 : 0.0);
  return std::copysign(std::pow(std::fabs(x), a), x);
}
}  // namespace

void HosmDifferentiator::step(double f, double tau) {
  std::array<double, kMaxOrder + 1> v{};
  double previous = f;  // v_{k−1}, with v_{−1} := f
  for (int k = 0; k <= n_; ++k) {
    const auto i = static_cast<std::size_t>(k);
    v[i] = -gain_[i] * signed_power(z_[i] - previous, power_[i]) + (k < n_ ? z_[i + 1] : 0.0);
    previous = v[i];
  }
  std::array<double, kMaxOrder + 1> next = z_;
  for (int k = 0; k <= n_; ++k) {
    const auto i = static_cast<std::size_t>(k);
    next[i] += tau * v[i];
    if (scheme_ == DifferentiatorScheme::taylor) {
      double coefficient = tau;
      for (int j = 2; k + j <= n_; ++j) {
        coefficient *= tau / j;  // τ^j / j!
        next[i] += coefficient * z_[i + static_cast<std::size_t>(j)];
      }
    }
  }
  z_ = next;
}

}  // namespace sliver::runtime
