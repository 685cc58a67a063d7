// The two plants of the DNN-observer experiments of paper 001 as simulator plants: the Furuta
// pendulum (plants/furuta_pendulum.hpp, y = θ̇, input the motor voltage) and the ozonation reactor
// (plants/ozonation.hpp, y = x1, input the inlet ozone concentration, kept ≥ 0). The ozonation
// plant runs in scaled units z = x / scale, input v = u / input_scale (the SI values span 1e-7 to
// 1e-4), so that the observer's sigmoids and the law's gains see numbers of order one.
// Each carries the experiment's reference trajectory x*(t) and its sliding direction c: the
// tracking error is cᵀ(x − x*(t)) on the true state, the quantity the law drives to zero through
// its estimate. Deterministic (no process or sensor noise).
#pragma once

#include <memory>

#include "plants/furuta_pendulum.hpp"
#include "plants/ozonation.hpp"
#include "runtime/dnn_reference.hpp"
#include "runtime/simulator.hpp"

namespace sliver::runtime {

class FurutaPlant : public Plant {
 public:
  FurutaPlant(plants::FurutaParams p, std::vector<double> x0, double voltage_limit,
              std::shared_ptr<const ReferenceTrajectory> reference, Eigen::VectorXd c)
      : p_(p), x0_(std::move(x0)), limit_(voltage_limit), ref_(std::move(reference)), c_(std::move(c)) {}
  std::string name() const override { return "furuta"; }
  std::vector<std::string> state_names() const override { return {"alpha", "alpha_dot", "theta", "theta_dot"}; }
  std::vector<double> initial_state() const override { return x0_; }
  void drift(double t, const double* x, double u, double* dx) const override;
  int output_dim() const override { return 1; }
  void measure(double, const double* x, double* y) const override { y[0] = x[3]; }
  double input_lo() const override { return -limit_; }
  double input_hi() const override { return limit_; }
  double tracking_error(double t, const double* x) const override;
  const plants::FurutaParams& params() const { return p_; }

 private:
  plants::FurutaParams p_;
  std::vector<double> x0_;
  double limit_;
  std::shared_ptr<const ReferenceTrajectory> ref_;
  Eigen::VectorXd c_;
};

class OzonationPlant : public Plant {
 public:
  // x0, the reference, c and input_limit are in scaled units.
  OzonationPlant(plants::OzonationParams p, Eigen::Vector4d scale, double input_scale, std::vector<double> x0,
                 double input_limit, std::shared_ptr<const ReferenceTrajectory> reference, Eigen::VectorXd c)
      : p_(p), scale_(scale), input_scale_(input_scale), x0_(std::move(x0)), limit_(input_limit),
        ref_(std::move(reference)), c_(std::move(c)) {}
  std::string name() const override { return "ozonation"; }
  std::vector<std::string> state_names() const override { return {"x1", "x2", "x3", "x4"}; }
  std::vector<double> initial_state() const override { return x0_; }
  void drift(double t, const double* x, double u, double* dx) const override;
  int output_dim() const override { return 1; }
  void measure(double, const double* x, double* y) const override { y[0] = x[0]; }
  double input_lo() const override { return 0.0; }
  double input_hi() const override { return limit_; }
  double tracking_error(double t, const double* x) const override;
  const plants::OzonationParams& params() const { return p_; }

 private:
  plants::OzonationParams p_;
  Eigen::Vector4d scale_;
  double input_scale_;
  std::vector<double> x0_;
  double limit_;
  std::shared_ptr<const ReferenceTrajectory> ref_;
  Eigen::VectorXd c_;
};

}  // namespace sliver::runtime
