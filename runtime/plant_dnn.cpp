#include "runtime/plant_dnn.hpp"

namespace sliver::runtime {
namespace {
double projected_error(const ReferenceTrajectory* ref, const Eigen::VectorXd& c, double t, const double* x) {
  const Eigen::Map<const Eigen::VectorXd> xv(x, c.size());
  return ref ? c.dot(xv - ref->at(t)) : c.dot(xv);
}
}  // namespace

void FurutaPlant::drift(double, const double* x, double u, double* dx) const {
  const auto d = plants::furuta_drift(p_, {x[0], x[1], x[2], x[3]}, u);
  for (int i = 0; i < 4; ++i) dx[i] = d[static_cast<std::size_t>(i)];
}

double FurutaPlant::tracking_error(double t, const double* x) const { return projected_error(ref_.get(), c_, t, x); }

void OzonationPlant::drift(double, const double* x, double u, double* dx) const {
  const auto d = plants::ozonation_drift(
      p_, {x[0] * scale_(0), x[1] * scale_(1), x[2] * scale_(2), x[3] * scale_(3)}, u * input_scale_);
  for (int i = 0; i < 4; ++i) dx[i] = d[static_cast<std::size_t>(i)] / scale_(i);
}

double OzonationPlant::tracking_error(double t, const double* x) const {
  return projected_error(ref_.get(), c_, t, x);
}

}  // namespace sliver::runtime
