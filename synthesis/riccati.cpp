#include "synthesis/riccati.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <Eigen/SVD>
#include <cmath>
#include <complex>
#include <optional>

#include "numerics/decimal.hpp"
#include "numerics/rounding.hpp"
#include "synthesis/ball_matrix.hpp"
#include "synthesis/lyapunov_operator.hpp"
#include "synthesis/verified_matrix.hpp"

namespace sliver {

using ball::RealBall;
using Eigen::Index;
using Eigen::MatrixXcd;
using Eigen::MatrixXd;

namespace {

using cdouble = std::complex<double>;

std::string format_complex(cdouble z) {
  if (z.imag() == 0.0) return format_double(z.real());
  return format_double(z.real()) + (z.imag() < 0 ? " - " : " + ") + format_double(std::abs(z.imag())) + "i";
}

// LAPACK zlartg: cs real, sn complex with [cs, sn; -conj(sn), cs] [f; g] = [r; 0].
void givens(cdouble f, cdouble g, double& cs, cdouble& sn) {
  if (g == cdouble(0.0)) {
    cs = 1.0;
    sn = 0.0;
  } else if (f == cdouble(0.0)) {
    cs = 0.0;
    sn = std::conj(g) / std::abs(g);
  } else {
    const double f1 = std::abs(f), d = std::hypot(f1, std::abs(g));
    cs = f1 / d;
    sn = (f / f1) * std::conj(g) / d;
  }
}

// Swaps the adjacent diagonal entries j, j+1 of the upper triangular T, updating U (as ztrexc).
void swap_adjacent(MatrixXcd& t, MatrixXcd& u, Index j) {
  const Index n = t.rows();
  const cdouble t11 = t(j, j), t22 = t(j + 1, j + 1);
  double cs;
  cdouble sn;
  givens(t(j, j + 1), t22 - t11, cs, sn);
  for (Index c = j + 2; c < n; ++c) {
    const cdouble x = t(j, c), y = t(j + 1, c);
    t(j, c) = cs * x + sn * y;
    t(j + 1, c) = cs * y - std::conj(sn) * x;
  }
  for (Index r = 0; r < j; ++r) {
    const cdouble x = t(r, j), y = t(r, j + 1);
    t(r, j) = cs * x + std::conj(sn) * y;
    t(r, j + 1) = cs * y - sn * x;
  }
  t(j, j) = t22;
  t(j + 1, j + 1) = t11;
  for (Index r = 0; r < n; ++r) {
    const cdouble x = u(r, j), y = u(r, j + 1);
    u(r, j) = cs * x + std::conj(sn) * y;
    u(r, j + 1) = cs * y - sn * x;
  }
}

struct SchurSolve {
  enum class Status { ok, imaginary_axis, not_graph, failed } status = Status::failed;
  MatrixXd X;
  double margin = 0.0;  // min |Re lambda(H)|
};

// The solution of A^T X + X A - X G X + Q = 0 spanned by the stable invariant subspace of
// H = [[A, -G], [-Q, -A^T]] (round to nearest).
SchurSolve stable_subspace_solution(const MatrixXd& a, const MatrixXd& g, const MatrixXd& q,
                                    const RiccatiOptions& options) {
  NearestRounding nearest;
  const Index n = a.rows();
  MatrixXd h(2 * n, 2 * n);
  h << a, -g, -q, -a.transpose();
  SchurSolve out;
  Eigen::ComplexSchur<MatrixXcd> schur(h.cast<cdouble>());
  if (schur.info() != Eigen::Success) return out;
  MatrixXcd t = schur.matrixT();
  MatrixXcd u = schur.matrixU();
  out.margin = kInf;
  for (Index k = 0; k < 2 * n; ++k) out.margin = std::min(out.margin, std::abs(t(k, k).real()));
  if (out.margin <= options.imaginary_axis_tolerance * h.norm()) {
    out.status = SchurSolve::Status::imaginary_axis;
    return out;
  }
  Index target = 0;
  for (Index k = 0; k < 2 * n; ++k)
    if (t(k, k).real() < 0.0) {
      for (Index j = k - 1; j >= target; --j) swap_adjacent(t, u, j);
      ++target;
    }
  if (target != n) {
    out.status = SchurSolve::Status::imaginary_axis;
    return out;
  }
  const MatrixXcd u11 = u.topLeftCorner(n, n), u21 = u.bottomLeftCorner(n, n);
  // X U11 = U21; ||U11|| <= 1, so the reciprocal condition estimate measures sigma_min(U11).
  const Eigen::PartialPivLU<MatrixXcd> lu(u11.transpose());
  if (!(lu.rcond() > options.graph_tolerance)) {
    out.status = SchurSolve::Status::not_graph;
    return out;
  }
  const MatrixXcd xt = lu.solve(u21.transpose());
  const MatrixXd x = xt.transpose().real();
  out.X = symmetrized(x);
  out.status = out.X.allFinite() ? SchurSolve::Status::ok : SchurSolve::Status::not_graph;
  return out;
}

MatrixXd float_residual(const MatrixXd& a, const MatrixXd& g, const MatrixXd& q, const MatrixXd& x) {
  const MatrixXd atx = a.transpose() * x;
  return atx + atx.transpose() - x * g * x + q;
}

double relative_float_residual(const MatrixXd& a, const MatrixXd& g, const MatrixXd& q, const MatrixXd& x) {
  const double xn = x.norm();
  const double den = q.norm() + 2.0 * a.norm() * xn + g.norm() * xn * xn;
  const double num = float_residual(a, g, q, x).norm();
  return den > 0 ? num / den : num;
}

// Kleinman's Newton iteration in correction form: (A - G X)^T D + D (A - G X) = -F(X).
MatrixXd newton_refine(const MatrixXd& a, const MatrixXd& g, const MatrixXd& q, MatrixXd x,
                       const RiccatiOptions& options) {
  NearestRounding nearest;
  double best = relative_float_residual(a, g, q, x);
  for (int step = 0; step < options.newton_steps; ++step) {
    const MatrixXd ac = a - g * x;
    MatrixXd d;
    try {
      d = lyapunov_detail::solve_mx_xmt(ac.transpose(), -float_residual(a, g, q, x),
                                        options.lyapunov.singular_tolerance);
    } catch (const std::invalid_argument&) {
      break;
    }
    MatrixXd next = x + d;
    next = symmetrized(next);
    const double r = relative_float_residual(a, g, q, next);
    if (!(r < best)) break;
    best = r;
    x = std::move(next);
  }
  return x;
}

double max_real_eigenvalue(const MatrixXd& m) {
  NearestRounding nearest;
  const Eigen::EigenSolver<MatrixXd> es(m, false);
  return es.eigenvalues().real().maxCoeff();
}

void require_stabilizable(const MatrixXd& a, const MatrixXd& b, double tol) {
  NearestRounding nearest;
  const Index n = a.rows(), m = b.cols();
  const Eigen::EigenSolver<MatrixXd> es(a, false);
  MatrixXd ab(n, n + m);
  ab << a, b;
  const double scale = ab.norm(), a_norm = a.norm();
  for (Index k = 0; k < n; ++k) {
    const cdouble lambda = es.eigenvalues()(k);
    if (lambda.real() < -tol * a_norm) continue;
    MatrixXcd pbh(n, n + m);
    pbh << a.cast<cdouble>() - lambda * MatrixXcd::Identity(n, n), b.cast<cdouble>();
    const Eigen::JacobiSVD<MatrixXcd> svd(pbh);
    if (svd.singularValues().minCoeff() <= tol * scale)
      throw NoStabilizingSolution("(A, B) is not stabilizable: the mode " + format_complex(lambda) +
                                  " of A is not controllable, so no stabilizing solution exists");
  }
}

struct RiccatiVerification {
  bool verified = false;
  IntervalMatrix enclosure;
  Certainty stabilizing = Certainty::unknown;
  Certainty positive_definite = Certainty::unknown;
  double max_rel_width = kInf;
  double residual = kInf;
};

// G = B W B^T (b == nullptr: G = W); g is the enclosure of G used by the Krawczyk operator.
// x is first refined by Newton steps on the accurately enclosed residual (the float Newton iteration
// cannot see residuals below the rounding error of evaluating them), which keeps the Krawczyk
// box small enough for the quadratic term to contract.
RiccatiVerification verify_riccati(const RealBall& a, const RealBall* b, const RealBall& w, const RealBall& g,
                                   const RealBall& q, MatrixXd& x, const LyapunovOptions& options) {
  RiccatiVerification out;
  const Index n = a.rows();
  out.enclosure = IntervalMatrix::Constant(n, n, entire_interval());
  const RealBall at = ball::transpose(a);
  RealBall f = lyapunov_detail::riccati_residual(at, x, q, b, &w);
  for (int step = 0; step < 2; ++step) {
    MatrixXd next;
    try {
      NearestRounding nearest;
      const MatrixXd ac = a.mid - g.mid * x;
      next = x + lyapunov_detail::solve_mx_xmt(ac.transpose(), -f.mid, options.singular_tolerance);
      next = symmetrized(next);
    } catch (const std::invalid_argument&) {
      break;
    }
    if (!next.allFinite()) break;
    const RealBall f_next = lyapunov_detail::riccati_residual(at, next, q, b, &w);
    double before, after;
    {
      UpwardRounding up;
      before = ball::frobenius_norm_upper(ball::magnitude(f));
      after = ball::frobenius_norm_upper(ball::magnitude(f_next));
    }
    if (!(after < 0.5 * before)) break;
    x = std::move(next);
    f = f_next;
  }
  RealBall m;
  {
    UpwardRounding up;
    const Interval xn(ball::frobenius_norm_lower(ball::point(x)));
    const Interval den = Interval(ball::frobenius_norm_lower(q)) +
                         Interval(2.0) * Interval(ball::frobenius_norm_lower(a)) * xn +
                         Interval(ball::frobenius_norm_lower(g)) * xn * xn;
    const Interval num(ball::frobenius_norm_upper(ball::magnitude(f)));
    out.residual = den.lower() > 0 ? (num / den).upper() : num.upper();
    m = ball::subtract(at, ball::multiply(x, g));  // (A - G X)^T for symmetric G
  }
  const auto correction = lyapunov_detail::enclose_correction(m, ball::negate(f), &g, options);
  if (!correction.verified) return out;
  out.verified = true;
  UpwardRounding up;
  const RealBall xb = ball::add(ball::point(x), correction.E);
  out.enclosure = ball::to_interval_matrix(xb);
  out.max_rel_width = max_relative_width(out.enclosure);
  const RealBall closed_loop = ball::subtract(a, ball::multiply(g, xb));
  out.stabilizing = lyapunov_detail::prove_hurwitz(closed_loop);
  // The enclosed solution is unique in the box; once it is proven stabilizing it is the stabilizing
  // solution, which is symmetric, so the symmetric-member test below applies to it.
  if (out.stabilizing == Certainty::proved) out.positive_definite = positive_definite(xb);
  return out;
}

void require_riccati_data(const IntervalMatrix& a, const IntervalMatrix& q, const char* q_name) {
  require_square(a, "A");
  require_finite(a, "A");
  if (q.rows() != a.rows() || q.cols() != a.cols())
    throw std::invalid_argument(std::string(q_name) + " must have the size of A (" + std::to_string(a.rows()) +
                                "x" + std::to_string(a.cols()) + ")");
  require_symmetric(q, q_name);
  require_finite(q, q_name);
}

}  // namespace

CareResult solve_care(const IntervalMatrix& A, const IntervalMatrix& B, const IntervalMatrix& Q,
                      const IntervalMatrix& R, const RiccatiOptions& options) {
  require_riccati_data(A, Q, "Q");
  const Index n = A.rows();
  if (B.rows() != n || B.cols() == 0)
    throw std::invalid_argument("B must have " + std::to_string(n) + " rows and at least one column");
  require_finite(B, "B");
  require_symmetric(R, "R");
  require_finite(R, "R");
  if (R.rows() != B.cols())
    throw std::invalid_argument("R must be " + std::to_string(B.cols()) + "x" + std::to_string(B.cols()) +
                                " (B has " + std::to_string(B.cols()) + " columns)");

  MatrixXd am, bm, qm, rm, gm;
  Eigen::LLT<MatrixXd> r_llt;
  {
    NearestRounding nearest;
    am = sliver::midpoint(A);
    bm = sliver::midpoint(B);
    qm = symmetric_midpoint(Q);
    rm = symmetric_midpoint(R);
    r_llt.compute(rm);
    if (r_llt.info() != Eigen::Success) throw std::invalid_argument("R is not positive definite");
    gm = bm * r_llt.solve(bm.transpose());
    gm = symmetrized(gm);
  }
  const SchurSolve s = stable_subspace_solution(am, gm, qm, options);
  // A stabilizing solution implies (A, B) stabilizable; the PBH test only runs to name the reason
  // of a failure.
  if (s.status != SchurSolve::Status::ok) require_stabilizable(am, bm, options.stabilizability_tolerance);
  switch (s.status) {
    case SchurSolve::Status::ok: break;
    case SchurSolve::Status::imaginary_axis:
      throw NoStabilizingSolution("the Hamiltonian has eigenvalues on the imaginary axis (min |Re lambda| = " +
                                  format_double(s.margin) + "), so no stabilizing solution exists");
    case SchurSolve::Status::not_graph:
      throw NoStabilizingSolution(
          "the stable invariant subspace of the Hamiltonian is not a graph (U11 singular): no stabilizing solution");
    default: throw NoStabilizingSolution("the Schur decomposition of the Hamiltonian did not converge");
  }
  CareResult result;
  result.hamiltonian_margin = s.margin;
  result.X = newton_refine(am, gm, qm, s.X, options);
  const double closed_loop = max_real_eigenvalue(am - gm * result.X);
  if (!(closed_loop < 0.0)) require_stabilizable(am, bm, options.stabilizability_tolerance);
  if (!(closed_loop < 0.0))
    throw NoStabilizingSolution("the computed solution is not stabilizing (max Re lambda(A - B R^-1 B^T X) = " +
                                format_double(closed_loop) + ")");
  {
    NearestRounding nearest;
    result.K = r_llt.solve(bm.transpose() * result.X);
  }

  const auto r_inv = verified_inverse(ball::to_ball(R));
  RiccatiVerification v;
  if (r_inv) {
    RealBall g;
    const RealBall b = ball::to_ball(B);
    {
      UpwardRounding up;
      g = ball::multiply(ball::multiply(b, *r_inv), ball::transpose(b));
    }
    v = verify_riccati(ball::to_ball(A), &b, *r_inv, g, ball::to_ball(Q), result.X, options.lyapunov);
    NearestRounding nearest;
    result.K = r_llt.solve(bm.transpose() * result.X);
  } else {
    v.enclosure = IntervalMatrix::Constant(n, n, entire_interval());
  }
  result.enclosure = v.enclosure;
  result.verified = v.verified;
  result.max_rel_width = v.max_rel_width;
  result.positive_definite = v.positive_definite;
  result.stabilizing = v.stabilizing;
  result.residual = v.residual;
  if (!r_inv) {
    NearestRounding nearest;
    result.residual = relative_float_residual(am, gm, qm, result.X);
  }
  return result;
}

CareResult solve_care_point(const MatrixXd& A, const MatrixXd& B, const MatrixXd& Q, const MatrixXd& R,
                            const RiccatiOptions& options) {
  return solve_care(to_interval(A), to_interval(B), to_interval(Q), to_interval(R), options);
}

DnnRiccatiResult solve_dnn_riccati(const IntervalMatrix& A, const IntervalMatrix& R, const IntervalMatrix& Q,
                                   const RiccatiOptions& options) {
  require_riccati_data(A, Q, "Q");
  require_riccati_data(A, R, "R");
  const Index n = A.rows();
  MatrixXd am, rm, qm;
  {
    NearestRounding nearest;
    am = sliver::midpoint(A);
    rm = symmetric_midpoint(R);
    qm = symmetric_midpoint(Q);
    const Eigen::SelfAdjointEigenSolver<MatrixXd> r_eig(rm, Eigen::EigenvaluesOnly);
    if (r_eig.eigenvalues().minCoeff() < -1e-12 * rm.norm())
      throw std::invalid_argument("R must be positive semidefinite (its smallest eigenvalue is " +
                                  format_double(r_eig.eigenvalues().minCoeff()) + ")");
    const Eigen::SelfAdjointEigenSolver<MatrixXd> q_eig(qm, Eigen::EigenvaluesOnly);
    if (!(q_eig.eigenvalues().minCoeff() > 0.0))
      throw std::invalid_argument("Q must be positive definite (its smallest eigenvalue is " +
                                  format_double(q_eig.eigenvalues().minCoeff()) + ")");
  }
  const MatrixXd gm = -rm;
  DnnRiccatiResult result;
  result.feasible = false;
  result.verified = false;
  result.max_rel_width = kInf;
  result.positive_definite = Certainty::unknown;
  result.stabilizing = Certainty::unknown;
  result.residual = kInf;
  result.enclosure = IntervalMatrix::Constant(n, n, entire_interval());
  const SchurSolve s = stable_subspace_solution(am, gm, qm, options);
  result.margin = s.margin;
  const double a_max = max_real_eigenvalue(am);
  if (!(a_max < 0.0)) {
    result.reason = "A is not Hurwitz (max Re lambda = " + format_double(a_max) +
                    "): a positive definite P would make A^T P + P A = -(Q + P R P) negative definite";
    return result;
  }
  if (s.status == SchurSolve::Status::imaginary_axis) {
    result.reason = "the Hamiltonian [[A, R], [-Q, -A^T]] has eigenvalues on the imaginary axis (min |Re lambda| = " +
                    format_double(s.margin) + "): no stabilizing solution";
    return result;
  }
  if (s.status != SchurSolve::Status::ok) {
    result.reason = "the stable invariant subspace of the Hamiltonian [[A, R], [-Q, -A^T]] is not a graph";
    return result;
  }
  result.P = newton_refine(am, gm, qm, s.X, options);
  {
    NearestRounding nearest;
    if (Eigen::LLT<MatrixXd>(result.P).info() != Eigen::Success) {
      result.reason = "the stabilizing solution is not positive definite";
      return result;
    }
  }
  result.feasible = true;
  const RealBall g = ball::negate(ball::to_ball(R));
  const RiccatiVerification v =
      verify_riccati(ball::to_ball(A), nullptr, g, g, ball::to_ball(Q), result.P, options.lyapunov);
  result.enclosure = v.enclosure;
  result.verified = v.verified;
  result.max_rel_width = v.max_rel_width;
  result.positive_definite = v.positive_definite;
  result.stabilizing = v.stabilizing;
  result.residual = v.residual;
  result.reason = "A is Hurwitz and the Hamiltonian has no eigenvalues on the imaginary axis (min |Re lambda| = " +
                  format_double(s.margin) + "): the stabilizing solution is positive definite" +
                  (v.positive_definite == Certainty::proved ? " (proved)" : " (not proved)");
  return result;
}

}  // namespace sliver
