#include "runtime/dnn_design.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>

#include "numerics/eigen_interval.hpp"
#include "numerics/rounding.hpp"
#include "synthesis/certainty.hpp"
#include "synthesis/verified_matrix.hpp"

namespace sliver::runtime {
namespace {

IntervalMatrix scaled_identity(double v, Eigen::Index n) {
  return to_interval(Eigen::MatrixXd((v * Eigen::MatrixXd::Identity(n, n)).eval()));
}

}  // namespace

double sigmoid_lipschitz(const SigmoidLayer& s) {
  double l = 0;
  for (int i = 0; i < s.size(); ++i) {
    const double g = std::abs(s.a(i)) * s.c.row(i).norm() / 4.0;
    l += g * g;
  }
  return l;
}

double sigmoid_bound(const SigmoidLayer& s) { return s.a.squaredNorm(); }

DnnDesign design_dnn_observer(const DnnDesignOptions& o, const TrainingRecord& record) {
  DnnDesign d;
  d.nominal = o.structure;
  if (o.training == DnnTraining::least_squares)
    train_least_squares(d.nominal, record, o.least_squares);
  else
    d.ism_derivative_rms = train_integral_sliding_mode(d.nominal, record, o.ism);
  d.residual_rms = model_residual_rms(d.nominal, record);
  const Eigen::Index n = o.structure.A.rows();
  const Eigen::Index l = o.structure.sigma.size(), s = o.structure.phi.size();
  d.l_sigma = sigmoid_lipschitz(o.structure.sigma);
  d.phi_plus = sigmoid_bound(o.structure.phi);
  DnnObserverData& x = d.data;
  x.A = to_interval(o.structure.A);
  x.C = to_interval(Eigen::MatrixXd(o.C));
  x.K1 = to_interval(Eigen::MatrixXd(o.K1));
  x.W1 = to_interval(d.nominal.W1);
  x.W2 = to_interval(d.nominal.W2);
  x.Lambda_sigma = scaled_identity(o.lambda_sigma, l);
  x.Lambda_phi = scaled_identity(o.lambda_phi, s);
  x.Lambda_f = scaled_identity(o.lambda_f, n);
  x.Lambda_xi1 = scaled_identity(o.lambda_xi1, n);
  x.Lambda_xi2 = scaled_identity(o.lambda_xi2, 1);
  x.Lambda_1 = scaled_identity(o.lambda_1, n);
  x.Lambda_2 = scaled_identity(o.lambda_2, n);
  x.Lambda_fbar = scaled_identity(o.lambda_fbar, n);
  x.Lambda_ftilde = scaled_identity(o.lambda_ftilde, n);
  x.Lambda_K1 = scaled_identity(o.lambda_K1, n);
  x.Lambda_K2 = scaled_identity(o.lambda_K2, n);
  x.Lambda_u = scaled_identity(o.lambda_u, n);
  x.Q0 = scaled_identity(o.q0, n);
  x.delta = Interval(o.delta);
  x.f1 = Interval(0.0);
  x.f2 = Interval(0.0);
  // l_sigma and phi_plus are float sums: widen them by a relative 1e-12 so that the enclosure holds.
  x.l_sigma = Interval(d.l_sigma, d.l_sigma * (1 + 1e-12));
  x.phi_plus = Interval(d.phi_plus, d.phi_plus * (1 + 1e-12));
  x.v1 = Interval(0.0);
  const auto data = dnn_riccati_data(x);  // throws for a failed hypothesis
  DnnRiccatiAssumptions assumed;
  assumed.q_positive_semidefinite = true;
  assumed.r_positive_semidefinite = true;
  d.proved = true;
  for (int j = 0; j < 2; ++j) {
    d.riccati[j] = solve_dnn_riccati(data[static_cast<std::size_t>(j)].A, data[static_cast<std::size_t>(j)].R,
                                     data[static_cast<std::size_t>(j)].Q, {}, assumed);
    if (d.riccati[j].feasible != Certainty::proved) d.proved = false;
  }
  d.P1 = d.riccati[0].feasible == Certainty::proved ? d.riccati[0].P : Eigen::MatrixXd::Identity(n, n);
  d.P2 = d.riccati[1].feasible == Certainty::proved ? d.riccati[1].P : Eigen::MatrixXd::Identity(n, n);
  return d;
}

DnnBound theorem1_bound(const DnnDesign& d, const DnnDesignOptions& o, const DnnBoundInput& in) {
  DnnBound b;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  b.chi = b.alpha_q = b.lambda_min = b.lambda_max = b.mean_square = b.mean_norm = nan;
  if (!d.proved) return b;
  const SymmetricSpectrumBounds spec = symmetric_spectrum_bounds(d.riccati[0].enclosure);
  if (!(spec.lambda_min.lower() > 0) || !std::isfinite(spec.lambda_max.upper())) return b;
  UpwardRounding up;
  const Interval lmin(spec.lambda_min.lower()), lmax(spec.lambda_max.upper());
  // C P1⁻¹ Λ_K2⁻¹ P1⁻¹ Cᵀ = ‖P1⁻¹Cᵀ‖² / Λ_K2 ≤ ‖C‖² / (Λ_K2 λmin(P1)²) for Λ_K2 = λ_K2 I.
  Interval c2(0.0);
  for (Eigen::Index i = 0; i < o.C.size(); ++i) c2 += sqr(Interval(o.C(i)));
  const Interval k(o.k);
  const Interval k2_term = sqr(k) * c2 / (Interval(o.lambda_K2) * sqr(lmin));
  Interval phi_plus(0.0);
  for (Eigen::Index i = 0; i < d.nominal.phi.a.size(); ++i) phi_plus += sqr(Interval(d.nominal.phi.a(i)));
  Interval chi = Interval(in.f0) + Interval(in.upsilon1) + Interval(4.0) * Interval(in.upsilon2) + k2_term +
                 Interval(2.0) * phi_plus * Interval(in.v0);
  if (in.upsilon2 > 0) chi += Interval(2.0) * sqrt(Interval(o.lambda_xi2) * Interval(in.upsilon2) / k);
  // λmin(P1^{-1/2} Q0 P1^{-1/2}) = q0 λmin(P1⁻¹) = q0 / λmax(P1) for Q0 = q0 I.
  const Interval alpha = Interval(o.q0) / lmax;
  const Interval ms = chi / alpha;
  b.chi = chi.upper();
  b.alpha_q = alpha.lower();
  b.lambda_min = lmin.lower();
  b.lambda_max = lmax.upper();
  b.mean_square = ms.upper();
  b.mean_norm = sqrt(Interval(ms.upper())).upper();
  return b;
}

double p1_norm_sq_upper(const DnnDesign& d, const Eigen::VectorXd& delta) {
  UpwardRounding up;
  const IntervalVector x = to_interval(delta);
  // Not proved: the float P1 (the identity) stands in, enclosed as a point matrix.
  return quadratic_form(x, d.proved ? d.riccati[0].enclosure : to_interval(d.P1)).upper();
}

DnnObserverParams observer_params(const DnnDesign& d, const DnnDesignOptions& o) {
  DnnObserverParams p;
  p.nominal = d.nominal;
  p.C = o.C;
  p.K1 = o.K1;
  p.k = o.k;
  p.P1 = d.P1;
  p.P2 = d.P2;
  p.delta = o.delta;
  p.lambda_xi2 = o.lambda_xi2;
  const Eigen::Index n = o.structure.A.rows();
  p.Lambda1 = o.lambda_1 * Eigen::MatrixXd::Identity(n, n);
  p.Lambda2 = o.lambda_2 * Eigen::MatrixXd::Identity(n, n);
  p.x0 = Eigen::VectorXd::Zero(n);
  return p;
}

}  // namespace sliver::runtime
