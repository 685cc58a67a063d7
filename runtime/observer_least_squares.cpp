#include "runtime/observer_least_squares.hpp"

#include <algorithm>
#include <cmath>

#include "runtime/linear_tools.hpp"

namespace sliver::runtime {

LeastSquaresMonitor::LeastSquaresMonitor(MotorDesign design, LeastSquaresParams params)
    : design_(design), params_(params),
      observer_(motor_A(params.alpha0), motor_B(params.beta0), Eigen::RowVector2d(1.0, 0.0),
                place_motor_observer(params.alpha0, params.pole, params.pole), params.x0),
      alpha_(params.alpha0), beta_(params.beta0) {}

void LeastSquaresMonitor::set_parameters(double alpha, double beta) {
  alpha_ = std::clamp(alpha, design_.alpha_lo, design_.alpha_hi);
  beta_ = std::clamp(beta, design_.beta_lo, design_.beta_hi);
  observer_.set_model(motor_A(alpha_), motor_B(beta_), place_motor_observer(alpha_, params_.pole, params_.pole));
}

void LeastSquaresMonitor::log_values(double* out) const {
  out[0] = observer_.estimate()(0);
  out[1] = observer_.estimate()(1);
  out[2] = alpha_;
  out[3] = beta_;
}

std::vector<double> LeastSquaresMonitor::state_estimate() const {
  return {observer_.estimate()(0), observer_.estimate()(1)};
}

void LeastSquaresMonitor::advance(const StepInput& in, double u) {
  const double ts = in.sample_time, lf = params_.filter_bandwidth, y = in.y[0];
  // Regression sample at t_k from the filter states.
  const double target = lf * lf * (z_(0) - 2.0 * z_(1) + z_(2));
  const Eigen::Vector2d phi(lf * (z_(1) - z_(2)), w_(2));
  if (in.t > 0) {
    normal_ += phi * phi.transpose();
    rhs_ += phi * target;
  }
  // Filters (linear, inputs held over the sample): RK4.
  auto chain = [lf](const Eigen::Vector3d& s, double input) {
    return Eigen::Vector3d(lf * (input - s(0)), lf * (s(0) - s(1)), lf * (s(1) - s(2)));
  };
  auto rk4 = [&](Eigen::Vector3d& s, double input) {
    const Eigen::Vector3d k1 = chain(s, input);
    const Eigen::Vector3d k2 = chain(s + 0.5 * ts * k1, input);
    const Eigen::Vector3d k3 = chain(s + 0.5 * ts * k2, input);
    const Eigen::Vector3d k4 = chain(s + ts * k3, input);
    s += ts / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
  };
  rk4(z_, y);
  rk4(w_, u);
  observer_.advance(y, u, ts);
  // Cycle end between t_k and t_{k+1}: solve and adapt.
  const auto next_cycle = static_cast<long long>(std::floor((in.t + ts) / params_.cycle + 1e-9));
  if (next_cycle > cycle_index_) {
    cycle_index_ = next_cycle;
    const double det = normal_.determinant();
    if (std::abs(det) > 1e-12 * std::max(1.0, normal_.squaredNorm())) {
      const Eigen::Vector2d theta = normal_.ldlt().solve(rhs_);
      if (theta.allFinite()) {
        set_parameters(theta(0), theta(1));
        ++updates_;
      }
    }
    normal_.setZero();
    rhs_.setZero();
  }
}

}  // namespace sliver::runtime
