// A reference trajectory x*(t) of the DNN-observer experiments (the desired dynamics (15) of paper
// 001, dx*/dt = φ(t, x*)), integrated once by RK4 on a fixed grid and read back by linear
// interpolation, so the plant (for its tracking error) and the law (for its sliding variable) see
// the same x*. Before 0 it is x*(0); after the grid's end, the last sample.
#pragma once

#include <Eigen/Dense>
#include <functional>
#include <vector>

namespace sliver::runtime {

class ReferenceTrajectory {
 public:
  using Rhs = std::function<Eigen::VectorXd(double t, const Eigen::VectorXd& x)>;
  ReferenceTrajectory(const Rhs& rhs, Eigen::VectorXd x0, double step, double horizon);
  Eigen::VectorXd at(double t) const;
  int dim() const { return static_cast<int>(samples_.front().size()); }

 private:
  double step_;
  std::vector<Eigen::VectorXd> samples_;
};

}  // namespace sliver::runtime
