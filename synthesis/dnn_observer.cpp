#include "synthesis/dnn_observer.hpp"

#include <stdexcept>
#include <string>

#include "numerics/rounding.hpp"
#include "synthesis/ball_matrix.hpp"
#include "synthesis/lyapunov.hpp"
#include "synthesis/verified_matrix.hpp"

namespace sliver {

namespace {

using Eigen::Index;

void require_size(const IntervalMatrix& m, Index rows, Index cols, const char* name) {
  if (m.rows() != rows || m.cols() != cols)
    throw std::invalid_argument(std::string(name) + " must be " + std::to_string(rows) + "x" + std::to_string(cols) +
                                " (it is " + std::to_string(m.rows()) + "x" + std::to_string(m.cols()) + ")");
  require_finite(m, name);
}

void require_finite_scalar(const Interval& x, const char* name) {
  if (is_empty(x) || !is_bounded(x)) throw std::invalid_argument(std::string(name) + " must be a finite number");
}

// [upward] Products and sums of interval matrices.
IntervalMatrix mul(const IntervalMatrix& a, const IntervalMatrix& b) {
  return ball::to_interval_matrix(ball::multiply(ball::to_ball(a), ball::to_ball(b)));
}

IntervalMatrix scaled(const Interval& s, const IntervalMatrix& m) {
  IntervalMatrix r(m.rows(), m.cols());
  for (Index j = 0; j < m.cols(); ++j)
    for (Index i = 0; i < m.rows(); ++i) r(i, j) = s * m(i, j);
  return r;
}

IntervalMatrix sum(const IntervalMatrix& a, const IntervalMatrix& b) {
  IntervalMatrix r(a.rows(), a.cols());
  for (Index j = 0; j < a.cols(); ++j)
    for (Index i = 0; i < a.rows(); ++i) r(i, j) = a(i, j) + b(i, j);
  return r;
}

IntervalMatrix identity_times(const Interval& s, Index n) {
  IntervalMatrix r = IntervalMatrix::Constant(n, n, Interval(0.0));
  for (Index i = 0; i < n; ++i) r(i, i) = s;
  return r;
}

IntervalMatrix inverse_of(const IntervalMatrix& m, const char* name) {
  require_symmetric(m, name);
  const auto inv = verified_inverse(m);
  if (!inv) throw std::invalid_argument(std::string(name) + " could not be proven invertible");
  return *inv;
}

// Theorem 1's hypotheses, each proved for every member of the data or reported by name.
void require_positive_definite(const IntervalMatrix& m, const char* name) {
  require_symmetric(m, name);
  const Certainty c = positive_definite(m);
  if (c == Certainty::proved) return;
  throw std::invalid_argument(std::string(name) + " must be positive definite" +
                              (c == Certainty::refuted ? "" : " (it could not be proved)"));
}

void require_positive_scalar(const Interval& x, const char* name) {
  if (!(x.lower() > 0.0)) throw std::invalid_argument(std::string(name) + " must be positive");
}

void require_nonnegative_scalar(const Interval& x, const char* name) {
  if (!(x.lower() >= 0.0)) throw std::invalid_argument(std::string(name) + " must be nonnegative");
}

Interval lambda_max(const IntervalMatrix& m, const char* name) {
  require_symmetric(m, name);
  const Interval l = symmetric_spectrum_bounds(m).lambda_max;
  if (!is_bounded(l)) throw std::invalid_argument("lambda_max(" + std::string(name) + ") could not be enclosed");
  return l;
}

}  // namespace

std::array<DnnRiccatiData, 2> dnn_riccati_data(const DnnObserverData& d) {
  require_square(d.A, "A");
  const Index n = d.A.rows();
  require_finite(d.A, "A");
  const Index p = d.C.rows();
  if (p == 0) throw std::invalid_argument("C must have at least one row");
  require_size(d.C, p, n, "C");
  require_size(d.K1, n, p, "K1");
  if (d.W1.rows() != n) throw std::invalid_argument("W1 must have " + std::to_string(n) + " rows");
  if (d.W2.rows() != n) throw std::invalid_argument("W2 must have " + std::to_string(n) + " rows");
  require_finite(d.W1, "W1");
  require_finite(d.W2, "W2");
  require_size(d.Lambda_sigma, d.W1.cols(), d.W1.cols(), "Lambda_sigma");
  require_size(d.Lambda_phi, d.W2.cols(), d.W2.cols(), "Lambda_phi");
  require_size(d.Lambda_f, n, n, "Lambda_f");
  require_size(d.Lambda_xi1, n, n, "Lambda_xi1");
  require_size(d.Lambda_xi2, p, p, "Lambda_xi2");
  require_size(d.Lambda_1, n, n, "Lambda_1");
  require_size(d.Lambda_2, n, n, "Lambda_2");
  require_size(d.Lambda_fbar, n, n, "Lambda_fbar");
  require_size(d.Lambda_ftilde, n, n, "Lambda_ftilde");
  require_size(d.Lambda_K1, n, n, "Lambda_K1");
  require_size(d.Lambda_K2, n, n, "Lambda_K2");
  require_size(d.Lambda_u, n, n, "Lambda_u");
  require_size(d.Q0, n, n, "Q0");
  require_symmetric(d.Q0, "Q0");
  require_symmetric(d.Lambda_fbar, "Lambda_fbar");
  require_symmetric(d.Lambda_u, "Lambda_u");
  require_symmetric(d.Lambda_K1, "Lambda_K1");
  require_finite_scalar(d.delta, "delta");
  require_finite_scalar(d.f1, "f1");
  require_finite_scalar(d.f2, "f2");
  require_finite_scalar(d.l_sigma, "l_sigma");
  require_finite_scalar(d.phi_plus, "phi_plus");
  require_finite_scalar(d.v1, "v1");

  const Certainty hurwitz = prove_hurwitz(d.A);
  if (hurwitz != Certainty::proved)
    throw std::invalid_argument(hurwitz == Certainty::refuted ? "A must be Hurwitz (it is proved not to be)"
                                                              : "A must be Hurwitz (it could not be proved)");
  const struct {
    const IntervalMatrix& m;
    const char* name;
  } lambdas[] = {{d.Lambda_sigma, "Lambda_sigma"}, {d.Lambda_phi, "Lambda_phi"},   {d.Lambda_f, "Lambda_f"},
                 {d.Lambda_xi1, "Lambda_xi1"},     {d.Lambda_xi2, "Lambda_xi2"},   {d.Lambda_1, "Lambda_1"},
                 {d.Lambda_2, "Lambda_2"},         {d.Lambda_fbar, "Lambda_fbar"}, {d.Lambda_ftilde, "Lambda_ftilde"},
                 {d.Lambda_K1, "Lambda_K1"},       {d.Lambda_K2, "Lambda_K2"},     {d.Lambda_u, "Lambda_u"},
                 {d.Q0, "Q0"}};
  for (const auto& l : lambdas) require_positive_definite(l.m, l.name);
  require_positive_scalar(d.delta, "delta");
  require_nonnegative_scalar(d.f1, "f1");
  require_nonnegative_scalar(d.f2, "f2");
  require_nonnegative_scalar(d.l_sigma, "l_sigma");
  require_nonnegative_scalar(d.phi_plus, "phi_plus");
  require_nonnegative_scalar(d.v1, "v1");

  const IntervalMatrix inv_sigma = inverse_of(d.Lambda_sigma, "Lambda_sigma");
  const IntervalMatrix inv_phi = inverse_of(d.Lambda_phi, "Lambda_phi");
  const IntervalMatrix inv_f = inverse_of(d.Lambda_f, "Lambda_f");
  const IntervalMatrix inv_xi1 = inverse_of(d.Lambda_xi1, "Lambda_xi1");
  const IntervalMatrix inv_xi2 = inverse_of(d.Lambda_xi2, "Lambda_xi2");
  const IntervalMatrix inv_1 = inverse_of(d.Lambda_1, "Lambda_1");
  const IntervalMatrix inv_2 = inverse_of(d.Lambda_2, "Lambda_2");
  const IntervalMatrix inv_k1 = inverse_of(d.Lambda_K1, "Lambda_K1");
  const IntervalMatrix inv_k2 = inverse_of(d.Lambda_K2, "Lambda_K2");
  const Interval max_sigma = lambda_max(d.Lambda_sigma, "Lambda_sigma");
  const Interval max_fbar = lambda_max(d.Lambda_fbar, "Lambda_fbar");
  const Interval max_ftilde = lambda_max(d.Lambda_ftilde, "Lambda_ftilde");

  UpwardRounding up;
  const IntervalMatrix w1_term = mul(mul(d.W1, inv_sigma), d.W1.transpose());
  const IntervalMatrix w2_term = mul(mul(d.W2, inv_phi), d.W2.transpose());
  const IntervalMatrix k1t = d.K1.transpose();
  const IntervalMatrix sigma_term = identity_times(max_sigma * d.l_sigma, n);
  const Interval delta2 = sqr(d.delta);

  std::array<DnnRiccatiData, 2> out;
  out[0].A = sum(d.A, scaled(Interval(-1.0), mul(d.K1, d.C)));
  out[0].R = sum(sum(sum(w1_term, w2_term), sum(inv_f, inv_xi1)), mul(mul(d.K1, inv_xi2), k1t));
  out[0].Q = sum(sum(sum(scaled(delta2, inv_1), scaled(delta2, inv_2)), sum(scaled(Interval(2.0) * d.f1, d.Lambda_fbar), sigma_term)),
                 sum(inv_k1, d.Q0));

  out[1].A = d.A;
  const IntervalMatrix inner = sum(mul(mul(d.C, d.Lambda_K1), d.C.transpose()), inv_xi2);
  out[1].R = sum(mul(mul(d.K1, inner), k1t), scaled(Interval(2.0), inv_k2));
  const Interval diag = Interval(2.0) * d.f1 * max_fbar + d.f2 * max_ftilde;
  out[1].Q = sum(sum(identity_times(diag, n), scaled(Interval(2.0) * d.phi_plus * d.v1, d.Lambda_u)),
                 sum(sum(w1_term, w2_term), sigma_term));
  return out;
}

}  // namespace sliver
