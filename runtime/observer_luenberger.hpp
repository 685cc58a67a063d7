// Luenberger observer dx̂/dt = A x̂ + B u + L (y − C x̂) for a single-output linear model, sampled:
// the innovation y_k − C x̂(t_k) and the input are held over [t_k, t_{k+1}], integrated with RK4
// (`substeps` steps per sample).
#pragma once

#include <Eigen/Dense>

namespace sliver::runtime {

class LuenbergerObserver {
 public:
  LuenbergerObserver(Eigen::MatrixXd A, Eigen::VectorXd B, Eigen::RowVectorXd C, Eigen::VectorXd L,
                     Eigen::VectorXd x0, int substeps = 2);
  const Eigen::VectorXd& estimate() const { return x_; }
  void advance(double y, double u, double sample_time);
  void set_model(Eigen::MatrixXd A, Eigen::VectorXd B, Eigen::VectorXd L);

 private:
  Eigen::MatrixXd A_;
  Eigen::VectorXd B_;
  Eigen::RowVectorXd C_;
  Eigen::VectorXd L_, x_;
  int substeps_;
};

}  // namespace sliver::runtime
