#include "runtime/law_levant.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace sliver::runtime {
namespace {
double sgn(double v) { return v > 0 ? 1.0 : (v < 0 ? -1.0 : 0.0); }
double spw(double x, double a) { return std::copysign(std::pow(std::fabs(x), a), x); }
}  // namespace

double levant_control(int r, double alpha, const double* s) {
  switch (r) {
    case 1:
      return -alpha * sgn(s[0]);
    case 2:
      return -alpha * sgn(s[1] + spw(s[0], 0.5));
    case 3: {
      const double n = std::pow(std::pow(std::fabs(s[1]), 3) + s[0] * s[0], 1.0 / 6.0);
      return -alpha * sgn(s[2] + 2.0 * n * sgn(s[1] + spw(s[0], 2.0 / 3.0)));
    }
    case 4: {
      const double a0 = std::pow(std::fabs(s[0]), 3), a1 = std::pow(s[1], 4), a2 = std::pow(s[2], 6);
      const double inner = sgn(s[1] + 0.5 * spw(s[0], 0.75));
      const double middle = sgn(s[2] + std::pow(a1 + a0, 1.0 / 6.0) * inner);
      return -alpha * sgn(s[3] + 3.0 * std::pow(a2 + a1 + a0, 1.0 / 12.0) * middle);
    }
    default:
      throw std::invalid_argument("Levant's controller: r must be in 1..4");
  }
}

LevantLaw::LevantLaw(const LevantParams& params) : p_(params) {
  if (p_.r < 1 || p_.r > 4) throw std::invalid_argument("Levant's controller: r must be in 1..4");
  if (p_.r >= 2) differentiator_.emplace(p_.r - 1, p_.lipschitz, p_.scheme);
}

double LevantLaw::control(const StepInput& in) {
  const double s = in.y[0];
  if (differentiator_) {
    if (!started_) differentiator_->reset(s);
    started_ = true;
    // The estimates at t_k, then the step to t_{k+1} with the sample S(t_k).
    for (int k = 0; k < p_.r; ++k) estimate_[static_cast<std::size_t>(k)] = differentiator_->z(k);
    differentiator_->step(s, in.sample_time);
  } else {
    estimate_[0] = s;
  }
  return levant_control(p_.r, p_.alpha, estimate_.data());
}

std::vector<std::string> LevantLaw::log_names() const {
  std::vector<std::string> names;
  for (int k = 1; k < p_.r; ++k) names.push_back("z" + std::to_string(k));
  return names;
}

void LevantLaw::log_values(double* out) const {
  for (int k = 1; k < p_.r; ++k) out[k - 1] = estimate_[static_cast<std::size_t>(k)];
}

}  // namespace sliver::runtime
