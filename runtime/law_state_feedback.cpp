#include "runtime/law_state_feedback.hpp"

namespace sliver::runtime {

StateFeedbackLaw::StateFeedbackLaw(MotorDesign design, Eigen::Vector2d k, Eigen::Vector3d S,
                                   LuenbergerObserver observer)
    : design_(design), k_(k), S_(S), observer_(std::move(observer)) {}

double StateFeedbackLaw::control(const StepInput& in) {
  const auto ref = design_.reference(in.t);
  u_ff_ = S_.dot(ref.w);
  const Eigen::VectorXd& x = observer_.estimate();
  const double u = state_feedback_command(u_ff_, {k_(0), k_(1)}, {x(0), x(1)});
  u_fb_ = u - u_ff_;
  return u;
}

void StateFeedbackLaw::hold(const StepInput& in, double applied) {
  observer_.advance(in.y[0], applied, in.sample_time);
}

void StateFeedbackLaw::log_values(double* out) const {
  out[0] = observer_.estimate()(0);
  out[1] = observer_.estimate()(1);
  out[2] = u_ff_;
  out[3] = u_fb_;
}

std::vector<double> StateFeedbackLaw::state_estimate() const {
  return {observer_.estimate()(0), observer_.estimate()(1)};
}

}  // namespace sliver::runtime
