#include "runtime/law_hosm_neuro.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace sliver::runtime {
namespace {
double sgn(double v) { return v > 0 ? 1.0 : (v < 0 ? -1.0 : 0.0); }
}  // namespace

HosmNeuroLaw::HosmNeuroLaw(DnnObserver observer, std::shared_ptr<const ReferenceTrajectory> reference,
                           HosmNeuroParams p)
    : obs_(std::move(observer)), ref_(std::move(reference)), p_(std::move(p)) {
  const auto n = p_.map.empty() ? obs_.estimate().size() : static_cast<Eigen::Index>(p_.map.size());
  if (!ref_ || ref_->dim() != n || p_.c.size() != n)
    throw std::invalid_argument("hosm-neuro: reference and c must have the plant's dimension");
  for (int q : p_.map)
    if (q >= obs_.estimate().size() || (q < 0 && (p_.integrate_from < 0 || p_.integrate_from >= obs_.estimate().size())))
      throw std::invalid_argument("hosm-neuro: map names a state the observer does not have");
  if (!(p_.W >= 0) || !(p_.lambda >= 0) || !(p_.u_lo < p_.u_hi))
    throw std::invalid_argument("hosm-neuro: W, lambda must be ≥ 0 and u_lo < u_hi");
  last_ref_ = ref_->at(0.0);
}

double HosmNeuroLaw::control(const StepInput& in) {
  last_ref_ = ref_->at(in.t);
  s_ = p_.c.dot(plant_estimate() - last_ref_);
  u_ = -(p_.W * integral_ + p_.lambda * std::sqrt(std::abs(s_)) * sgn(s_));
  return u_;
}

void HosmNeuroLaw::hold(const StepInput& in, double applied) {
  // θ̂ by the trapezoidal rule over the sample.
  const double before = p_.integrate_from >= 0 ? obs_.estimate()(p_.integrate_from) : 0.0;
  obs_.advance(in.y[0], applied, in.sample_time);
  if (p_.integrate_from >= 0) integrated_ += 0.5 * in.sample_time * (before + obs_.estimate()(p_.integrate_from));
  integral_ += in.sample_time * sgn(s_);
  // Anti-windup: W ∫ sign S stays within the input range.
  if (p_.W > 0) integral_ = std::clamp(integral_, -p_.u_hi / p_.W, -p_.u_lo / p_.W);
}

Eigen::VectorXd HosmNeuroLaw::plant_estimate() const {
  if (p_.map.empty()) return obs_.estimate();
  Eigen::VectorXd x(static_cast<Eigen::Index>(p_.map.size()));
  for (std::size_t i = 0; i < p_.map.size(); ++i)
    x(static_cast<Eigen::Index>(i)) = p_.map[i] >= 0 ? obs_.estimate()(p_.map[i]) : integrated_;
  return x;
}

std::vector<std::string> HosmNeuroLaw::log_names() const {
  std::vector<std::string> out;
  const auto n = p_.c.size();
  for (Eigen::Index i = 0; i < n; ++i) out.push_back("xhat" + std::to_string(i + 1));
  for (Eigen::Index i = 0; i < n; ++i) out.push_back("xref" + std::to_string(i + 1));
  out.insert(out.end(), {"S", "u_cmd", "W1_norm", "W2_norm", "k1", "k2"});
  return out;
}

void HosmNeuroLaw::log_values(double* out) const {
  const Eigen::VectorXd x = plant_estimate();
  const auto n = x.size();
  for (Eigen::Index i = 0; i < n; ++i) *out++ = x(i);
  for (Eigen::Index i = 0; i < n; ++i) *out++ = last_ref_(i);
  *out++ = s_;
  *out++ = u_;
  *out++ = obs_.W1().norm();
  *out++ = obs_.W2().norm();
  *out++ = obs_.k1();
  *out++ = obs_.k2();
}

std::vector<double> HosmNeuroLaw::state_estimate() const {
  const Eigen::VectorXd x = plant_estimate();
  return std::vector<double>(x.data(), x.data() + x.size());
}

}  // namespace sliver::runtime
