#include "synthesis/riccati.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <Eigen/QR>
#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <complex>
#include <optional>
#include <vector>

#include "numerics/decimal.hpp"
#include "numerics/rounding.hpp"
#include "synthesis/ball_matrix.hpp"
#include "synthesis/dd_matrix.hpp"
#include "synthesis/frequency_witness.hpp"
#include "synthesis/lyapunov_operator.hpp"
#include "synthesis/power_scaling.hpp"
#include "synthesis/structural.hpp"
#include "synthesis/undecided.hpp"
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
  double margin = 0.0;      // min |Re lambda(H)|
  bool near_axis = false;   // margin <= imaginary_axis_tolerance ||H||_F
  std::vector<cdouble> eigenvalues;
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
  for (Index k = 0; k < 2 * n; ++k) {
    out.margin = std::min(out.margin, std::abs(t(k, k).real()));
    out.eigenvalues.push_back(t(k, k));
  }
  // Near the axis the float count below may still come out right; the verification decides.
  out.near_axis = out.margin <= options.imaginary_axis_tolerance * h.norm();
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

// The same solution by the matrix sign function of H (Newton's iteration Z <- (c Z + (c Z)^-1) / 2
// with determinant scaling c = |det Z|^(-1/2n)): W = sign(H) has W [I; X] = -[I; X] on the stable
// subspace, so [W12; W22 + I] X = -[W11 + I; W21] (least squares). About ten 2n x 2n LU inverses
// instead of a complex Schur form. nullopt when the iteration does not settle or the solution does
// not look right (not stabilizing, near the axis, large residual): the caller then takes the Schur
// route, which also produces the diagnostics. margin: min |Re lambda(A - G X)| (the stable
// Hamiltonian eigenvalues are those of the closed loop). Round to nearest.
std::optional<SchurSolve> sign_function_solution(const MatrixXd& a, const MatrixXd& g, const MatrixXd& q,
                                                 const RiccatiOptions& options) {
  NearestRounding nearest;
  const Index n = a.rows();
  MatrixXd z(2 * n, 2 * n);
  z << a, -g, -q, -a.transpose();
  const double h_norm = z.norm();
  bool converged = false;
  for (int k = 0; k < 60 && !converged; ++k) {
    const Eigen::PartialPivLU<MatrixXd> lu(z);
    const MatrixXd inv = lu.inverse();
    if (!inv.allFinite()) return std::nullopt;
    double c = 1.0;
    if (k < 8) {
      // |det Z|^(-1/2n) from the LU diagonal, in logarithms (no overflow).
      double log_det = 0.0;
      for (Index i = 0; i < 2 * n; ++i) log_det += std::log(std::abs(lu.matrixLU()(i, i)));
      c = std::exp(-log_det / double(2 * n));
      if (!std::isfinite(c) || !(c > 0.0)) c = 1.0;
    }
    MatrixXd next = 0.5 * (c * z + inv / c);
    converged = (next - z).lpNorm<1>() <= 1e-13 * next.lpNorm<1>();
    z = std::move(next);
    if (!z.allFinite()) return std::nullopt;
  }
  if (!converged) return std::nullopt;
  MatrixXd lhs(2 * n, n), rhs(2 * n, n);
  lhs << z.topRightCorner(n, n), z.bottomRightCorner(n, n) + MatrixXd::Identity(n, n);
  rhs << -(z.topLeftCorner(n, n) + MatrixXd::Identity(n, n)), -z.bottomLeftCorner(n, n);
  const MatrixXd x = lhs.colPivHouseholderQr().solve(rhs);
  SchurSolve out;
  out.X = symmetrized(x);
  if (!out.X.allFinite()) return std::nullopt;
  const Eigen::EigenSolver<MatrixXd> es(a - g * out.X, false);
  if (es.info() != Eigen::Success) return std::nullopt;
  out.margin = kInf;
  for (Index k = 0; k < n; ++k) {
    if (!(es.eigenvalues()(k).real() < 0.0)) return std::nullopt;
    out.margin = std::min(out.margin, std::abs(es.eigenvalues()(k).real()));
  }
  if (out.margin <= options.imaginary_axis_tolerance * h_norm) return std::nullopt;
  out.status = SchurSolve::Status::ok;
  return out;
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

// What the floating-point PBH test suggests (an uncontrollable mode with Re lambda >= 0), or "".
std::string pbh_hint(const MatrixXd& a, const MatrixXd& b, double tol) {
  NearestRounding nearest;
  const Index n = a.rows(), m = b.cols();
  const Eigen::EigenSolver<MatrixXd> es(a, false);
  if (es.info() != Eigen::Success) return "";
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
      return "the floating-point PBH test finds the mode " + format_complex(lambda) +
             " (scaled) nearly uncontrollable";
  }
  return "";
}

// Largest singular value of m by power iteration on m^T m (a float estimate from below).
double spectral_norm_estimate(const MatrixXd& m) {
  Eigen::VectorXd v = Eigen::VectorXd::Ones(m.cols()) / std::sqrt(double(m.cols()));
  double sigma = 0.0;
  for (int k = 0; k < 30; ++k) {
    const Eigen::VectorXd w = m.transpose() * (m * v);
    const double norm = w.norm();
    if (!(norm > 0.0) || !std::isfinite(norm)) break;
    sigma = std::sqrt(norm);
    v = w / norm;
  }
  return sigma;
}

// The condition number of the closed-loop Lyapunov operator L(E) = Ac^T E + E Ac on symmetric
// matrices (spectral norm): ||L^-1|| = ||P||_2 for Ac^T P + P Ac = -I (Ac Hurwitz: -I <= C <= I
// gives -P <= L^-1(C) <= P), ||L|| <= 2 ||Ac||_2. A float estimate (round to nearest), inf when
// the solve fails; it bounds how much the residual is amplified in the enclosure.
double closed_loop_condition(const MatrixXd& ac, const LyapunovOptions& options) {
  NearestRounding nearest;
  const Index n = ac.rows();
  try {
    const MatrixXd p = lyapunov_detail::solve_mx_xmt(ac.transpose(), -MatrixXd::Identity(n, n),
                                                     options.singular_tolerance);
    const double c = 2.0 * spectral_norm_estimate(ac) * spectral_norm_estimate(p);
    return std::isfinite(c) ? std::max(c, 1.0) : kInf;
  } catch (const std::invalid_argument&) {
    return kInf;
  }
}

// R^-1 = W1 + rest for every R in the ball r: W1 the float inverse of mid(R), rest an enclosure of
// W1 E + W1 E^2 (I - E)^-1 with E = I - R W1 (R W1 = I - E, so R^-1 = W1 (I - E)^-1), whose radius
// is about eps^2 |R^-1| for point R. nullopt when ||E||_inf < 1 is not proved. Any rounding mode.
struct TwoTermInverse {
  RealBall w1;  // a point matrix (rad 0)
  RealBall rest;
};

std::optional<TwoTermInverse> two_term_inverse(const RealBall& r) {
  const Index m = r.rows();
  MatrixXd w1;
  {
    NearestRounding nearest;
    w1 = Eigen::PartialPivLU<MatrixXd>(r.mid).inverse();
  }
  if (!w1.allFinite()) return std::nullopt;
  // E's radius bounds the radius of the second term, hence of the residual: in double-double.
  const ball::DDMatrix rw = ball::dd_multiply(r.mid, ball::dd_point(w1));
  RealBall e = ball::to_ball(ball::dd_sum({ball::dd_point(MatrixXd::Identity(m, m)), ball::negate(rw)}));
  UpwardRounding up;
  e.rad += ball::nonnegative_product(r.rad, w1.cwiseAbs());
  const double e_norm = ball::infinity_norm_upper(ball::magnitude(e));
  if (!(e_norm < 1.0)) return std::nullopt;
  TwoTermInverse out{ball::point(w1), ball::multiply(w1, e)};
  const Interval tail = Interval(ball::infinity_norm_upper(ball::magnitude(out.rest))) * Interval(e_norm) /
                        (Interval(1.0) - Interval(e_norm));
  out.rest.rad.array() += tail.upper();
  if (!ball::is_finite(out.rest)) return std::nullopt;
  return out;
}

// F(X1 + X2) = Q + M X + X M^T - X B (W + W_rest) B^T X  (M = A^T, X = X1 + X2 symmetric) enclosed for
// every data point in the balls, with double-double products (dd_matrix.hpp) at the midpoints: for
// point data the radius is about n eps^2 |F|'s scale, far below the eps |X| that a plain evaluation
// leaves, so a Newton correction X2 computed from it brings the residual at X1 + X2 down to about
// eps^2 cond |X|. b == nullptr: G = W (no B). w_rest: optional small ball added to W.
RealBall accurate_riccati_residual(const RealBall& m, const MatrixXd& x1, const MatrixXd& x2, const RealBall& q,
                                   const RealBall* b, const RealBall& w, const RealBall* w_rest) {
  using ball::DDMatrix;
  const DDMatrix x = ball::dd_point(x1, x2);
  const DDMatrix mx = ball::dd_multiply(m.mid, x);
  const DDMatrix z = b != nullptr ? ball::dd_multiply(MatrixXd(b->mid.transpose()), x) : x;
  const DDMatrix y = ball::dd_multiply(w.mid, z);
  const DDMatrix zt = ball::transpose(z);
  std::vector<DDMatrix> terms{ball::dd_point(q.mid), mx, ball::transpose(mx), ball::negate(ball::dd_multiply(zt, y))};
  if (w_rest != nullptr) {
    // Z^T W_rest Z: W_rest is about eps |W|, so plain ball products lose only eps^2.
    const RealBall zb = ball::to_ball(z);
    UpwardRounding up;
    const RealBall wz = ball::multiply(*w_rest, zb);
    terms.push_back(ball::negate(ball::dd_from_ball(ball::multiply(ball::transpose(zb), wz))));
  }
  RealBall f = ball::to_ball(ball::dd_sum(terms));
  // Radii of the data, as in lyapunov_detail::riccati_residual: |dM| |X| + |X| |dM|^T + rQ, Z^T dW Z,
  // and the B perturbation |X| rB |W| |B|^T |X| + |X| |B| |W| rB^T |X|.
  UpwardRounding up;
  const MatrixXd x_abs = x1.cwiseAbs() + x2.cwiseAbs();
  const MatrixXd mr = ball::nonnegative_product(m.rad, x_abs);
  f.rad += q.rad + mr + mr.transpose();
  const MatrixXd z_mag = ball::magnitude(z);
  f.rad += ball::nonnegative_product(z_mag.transpose(), ball::nonnegative_product(w.rad, z_mag));
  if (b != nullptr) {
    MatrixXd w_mag = ball::magnitude(w);
    if (w_rest != nullptr) w_mag += ball::magnitude(*w_rest);
    f.rad += ball::quadratic_input_radius(x_abs, *b, w_mag);
  }
  return f;
}

struct RiccatiVerification {
  bool verified = false;
  double lyapunov_condition = kInf;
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
// w_rest (optional): G = B (w + w_rest) B^T, with w a point matrix that the residual evaluates
// error-free and w_rest a small ball (the second term of R^-1, see two_term_inverse); without it the
// radius of an enclosed R^-1 (about eps |R^-1|) would bound the residual, and so the enclosure width,
// from below.
RiccatiVerification verify_riccati(const RealBall& a, const RealBall* b, const RealBall& w, const RealBall& g,
                                   const RealBall& q, MatrixXd& x, const LyapunovOptions& options,
                                   const RealBall* w_rest = nullptr) {
  RiccatiVerification out;
  const Index n = a.rows();
  out.enclosure = IntervalMatrix::Constant(n, n, entire_interval());
  const RealBall at = ball::transpose(a);
  const auto residual = [&](const MatrixXd& xp) {
    RealBall f = lyapunov_detail::riccati_residual(at, xp, q, b, &w);
    if (w_rest != nullptr && b != nullptr) {
      // - X B w_rest B^T X for every B in the ball b (Z = B^T X enclosed as a ball).
      UpwardRounding up;
      const RealBall z = ball::multiply(ball::transpose(*b), xp);
      f = ball::subtract(f, ball::multiply(ball::transpose(z), ball::multiply(*w_rest, z)));
    }
    return f;
  };
  RealBall f = residual(x);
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
    const RealBall f_next = residual(next);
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
  out.lyapunov_condition = closed_loop_condition(MatrixXd(a.mid - g.mid * x), options);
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
  // The center X + X2 (an unevaluated sum) with X2 the float Newton correction from the residual at X
  // in double-double: the best double X still leaves a residual of about eps ||L|| |X|, which the
  // eigenvector transformations of the Krawczyk test would amplify into the width; around X + X2 the
  // residual, also evaluated in double-double, is about eps^2 cond |X|, and the enclosure is as wide
  // as the rounding of X itself.
  MatrixXd x2 = MatrixXd::Zero(n, n);
  RealBall r0 = ball::negate(f);
  RealBall m0 = m;
  {
    const RealBall f1 = accurate_riccati_residual(at, x, x2, q, b, w, w_rest);
    MatrixXd d;
    bool ok = ball::is_finite(f1);
    if (ok) {
      try {
        NearestRounding nearest;
        d = symmetrized(lyapunov_detail::solve_mx_xmt(m.mid, -symmetrized(f1.mid), options.singular_tolerance));
      } catch (const std::invalid_argument&) {
        ok = false;
      }
    }
    if (ok && d.allFinite()) {
      const RealBall f2 = accurate_riccati_residual(at, x, d, q, b, w, w_rest);
      UpwardRounding up;
      if (ball::is_finite(f2)) {
        x2 = d;
        r0 = ball::negate(f2);
        m0 = ball::subtract(m, ball::multiply(d, g));
      }
    }
  }
  const auto correction = lyapunov_detail::enclose_correction(m0, r0, &g, options);
  if (!correction.verified) return out;
  out.verified = true;
  UpwardRounding up;
  const RealBall xb = ball::add(ball::point(x), ball::add(ball::point(x2), correction.E));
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

namespace {

std::string unscaled_margin(double margin, int a_exp) { return format_double(std::ldexp(margin, a_exp)); }

// The CARE for data scaled by power_scaling.hpp (a_exp: the Hamiltonian is 2^a_exp times the scaled
// one, used in messages). A failure of the float method is an UndecidedAnswer; solve_care turns it
// into NoStabilizingSolution when non-existence can be proved.
CareResult solve_scaled_care(const IntervalMatrix& A, const IntervalMatrix& B, const IntervalMatrix& Q,
                             const IntervalMatrix& R, const RiccatiOptions& options, int a_exp, bool verify) {
  const Index n = A.rows();
  MatrixXd am, bm, qm, rm, gm;
  Eigen::LLT<MatrixXd> r_llt;
  {
    NearestRounding nearest;
    am = sliver::midpoint(A);
    bm = sliver::midpoint(B);
    qm = symmetric_midpoint(Q);
    rm = symmetric_midpoint(R);
    r_llt.compute(rm);
    if (r_llt.info() != Eigen::Success)
      throw UndecidedAnswer("R is positive definite but too ill-conditioned for a floating-point Cholesky factor");
    gm = bm * r_llt.solve(bm.transpose());
    gm = symmetrized(gm);
  }
  const std::optional<SchurSolve> fast = sign_function_solution(am, gm, qm, options);
  const SchurSolve s = fast ? *fast : stable_subspace_solution(am, gm, qm, options);
  const auto undecided = [&](const std::string& what) {
    const std::string hint = pbh_hint(am, bm, options.stabilizability_tolerance);
    return UndecidedAnswer(what + (hint.empty() ? "" : "; " + hint) +
                           "; that no stabilizing solution exists is not proved");
  };
  switch (s.status) {
    case SchurSolve::Status::ok: break;
    case SchurSolve::Status::imaginary_axis:
      throw undecided("in floating point the Hamiltonian has eigenvalues on or near the imaginary axis (min |Re lambda| = " +
                      unscaled_margin(s.margin, a_exp) + ")");
    case SchurSolve::Status::not_graph:
      throw undecided("in floating point the stable invariant subspace of the Hamiltonian is not a graph (U11 singular)");
    default: throw undecided("the Schur decomposition of the Hamiltonian did not converge");
  }
  CareResult result;
  result.hamiltonian_margin = s.margin;
  result.X = newton_refine(am, gm, qm, s.X, options);
  const double closed_loop = max_real_eigenvalue(am - gm * result.X);
  if (!(closed_loop < 0.0))
    throw undecided("the floating-point solution is not stabilizing (max Re lambda(A - B R^-1 B^T X) = " +
                    unscaled_margin(closed_loop, a_exp) + ")");

  if (!verify) {
    NearestRounding nearest;
    result.K = r_llt.solve(bm.transpose() * result.X);
    result.enclosure = IntervalMatrix::Constant(n, n, entire_interval());
    result.verified = false;
    result.max_rel_width = kInf;
    result.positive_definite = Certainty::unknown;
    result.stabilizing = Certainty::unknown;
    result.residual = relative_float_residual(am, gm, qm, result.X);
    result.lyapunov_condition = closed_loop_condition(MatrixXd(am - gm * result.X), options.lyapunov);
    return result;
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
    const auto split = two_term_inverse(ball::to_ball(R));
    if (split)
      v = verify_riccati(ball::to_ball(A), &b, split->w1, g, ball::to_ball(Q), result.X, options.lyapunov, &split->rest);
    else
      v = verify_riccati(ball::to_ball(A), &b, *r_inv, g, ball::to_ball(Q), result.X, options.lyapunov);
  } else {
    v.enclosure = IntervalMatrix::Constant(n, n, entire_interval());
  }
  // Within the float tolerance of the axis an unverified float solution means nothing.
  if (s.near_axis && !(v.verified && v.stabilizing == Certainty::proved))
    throw undecided("in floating point the Hamiltonian has eigenvalues near the imaginary axis (min |Re lambda| = " +
                    unscaled_margin(s.margin, a_exp) + ") and the solution could not be verified");
  {
    NearestRounding nearest;
    result.K = r_llt.solve(bm.transpose() * result.X);
  }
  result.enclosure = v.enclosure;
  result.verified = v.verified;
  result.max_rel_width = v.max_rel_width;
  result.positive_definite = v.positive_definite;
  result.stabilizing = v.stabilizing;
  result.residual = v.residual;
  result.lyapunov_condition = v.lyapunov_condition;
  if (!r_inv) {
    NearestRounding nearest;
    result.residual = relative_float_residual(am, gm, qm, result.X);
  }
  return result;
}

// The magnitude exponent of G = B R^-1 B^T, from B and R scaled to size 1 (no overflow).
int gain_exponent(const IntervalMatrix& B, const IntervalMatrix& R, int b_exp, int r_exp) {
  if (b_exp == kZeroExponent) return kZeroExponent;
  NearestRounding nearest;
  const MatrixXd bh = sliver::midpoint(scale_by_power_of_two(B, -b_exp));
  const MatrixXd rh = symmetric_midpoint(scale_by_power_of_two(R, -r_exp));
  const Eigen::LLT<MatrixXd> llt(rh);
  if (llt.info() != Eigen::Success) return 2 * b_exp - r_exp;
  const MatrixXd g = bh * llt.solve(bh.transpose());
  const double top = g.cwiseAbs().maxCoeff();
  if (!(top > 0.0) || !std::isfinite(top)) return 2 * b_exp - r_exp;
  return 2 * b_exp - r_exp + std::ilogb(top);
}

}  // namespace

namespace {

CareResult solve_care_impl(const IntervalMatrix& A, const IntervalMatrix& B, const IntervalMatrix& Q,
                           const IntervalMatrix& R, const RiccatiOptions& options, bool verify) {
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
  const Certainty r_pd = positive_definite(R);
  if (r_pd == Certainty::refuted) throw std::invalid_argument("R is not positive definite");
  if (r_pd != Certainty::proved) throw std::invalid_argument("R could not be proved positive definite");

  // X = 2^s Xh, the equation divided by 2^a (power_scaling.hpp); B scaled to size 1 as well:
  // Ah = A / 2^a, Bh = B / 2^b, Rh = R 2^(a - s - 2b) (so that Gh = Bh Rh^-1 Bh^T = 2^(s - a) G),
  // Qh = Q / 2^(s + a); then X = 2^s Xh and K = R^-1 B^T X = 2^(a - b) Rh^-1 Bh^T Xh.
  const int b_raw = magnitude_exponent(B), r_exp = magnitude_exponent(R);
  const RiccatiScaling sc =
      riccati_scaling(magnitude_exponent(A), gain_exponent(B, R, b_raw, r_exp), magnitude_exponent(Q));
  const int b_exp = b_raw == kZeroExponent ? 0 : std::clamp(b_raw, -1000, 1000);
  CareResult result;
  try {
    result = solve_scaled_care(scale_by_power_of_two(A, -sc.a_exp), scale_by_power_of_two(B, -b_exp),
                               scale_by_power_of_two(Q, -(sc.s_exp + sc.a_exp)),
                               scale_by_power_of_two(R, sc.a_exp - sc.s_exp - 2 * b_exp), options, sc.a_exp, verify);
  } catch (const UndecidedAnswer&) {
    if (const auto why = prove_not_stabilizable(A, B)) throw NoStabilizingSolution(*why + ", so no stabilizing solution exists");
    if (const auto why = prove_imaginary_hamiltonian_mode(A, Q))
      throw NoStabilizingSolution(*why + ", so no stabilizing solution exists");
    throw;
  }
  result.X = scale_by_power_of_two(result.X, sc.s_exp);
  if (result.verified) result.enclosure = scale_by_power_of_two(result.enclosure, sc.s_exp);
  result.K = scale_by_power_of_two(result.K, sc.a_exp - b_exp);
  result.hamiltonian_margin = std::ldexp(result.hamiltonian_margin, sc.a_exp);
  if (!result.X.allFinite() || !result.K.allFinite())
    throw UndecidedAnswer("the solution has entries beyond the double range (X = 2^" + std::to_string(sc.s_exp) +
                          " times a matrix of size about 1)");
  return result;
}

}  // namespace

CareResult solve_care(const IntervalMatrix& A, const IntervalMatrix& B, const IntervalMatrix& Q,
                      const IntervalMatrix& R, const RiccatiOptions& options) {
  return solve_care_impl(A, B, Q, R, options, true);
}

CareResult solve_care_float(const MatrixXd& A, const MatrixXd& B, const MatrixXd& Q, const MatrixXd& R,
                            const RiccatiOptions& options) {
  return solve_care_impl(to_interval(A), to_interval(B), to_interval(Q), to_interval(R), options, false);
}

CareResult solve_care_point(const MatrixXd& A, const MatrixXd& B, const MatrixXd& Q, const MatrixXd& R,
                            const RiccatiOptions& options) {
  return solve_care(to_interval(A), to_interval(B), to_interval(Q), to_interval(R), options);
}

DnnRiccatiResult solve_dnn_riccati(const IntervalMatrix& A, const IntervalMatrix& R, const IntervalMatrix& Q,
                                   const RiccatiOptions& options, const DnnRiccatiAssumptions& assumed) {
  require_riccati_data(A, Q, "Q");
  require_riccati_data(A, R, "R");
  const Index n = A.rows();
  const Certainty q_pd = positive_definite(Q);
  if (q_pd != Certainty::proved && !assumed.q_positive_semidefinite)
    throw std::invalid_argument(q_pd == Certainty::refuted ? "Q must be positive definite"
                                                           : "Q must be positive definite (it could not be proved)");
  const Certainty r_psd = assumed.r_positive_semidefinite ? Certainty::proved : positive_semidefinite(R);
  if (r_psd == Certainty::refuted) throw std::invalid_argument("R must be positive semidefinite");

  DnnRiccatiResult result;
  result.feasible = Certainty::unknown;
  result.verified = false;
  result.max_rel_width = kInf;
  result.positive_definite = Certainty::unknown;
  result.stabilizing = Certainty::unknown;
  result.residual = kInf;
  result.enclosure = IntervalMatrix::Constant(n, n, entire_interval());

  // The CARE with G = -R, scaled as in solve_care: P = 2^s Ph, Ah = A / 2^a, Rh = R 2^(s - a),
  // Qh = Q / 2^(s + a).
  const RiccatiScaling sc = riccati_scaling(magnitude_exponent(A), magnitude_exponent(R), magnitude_exponent(Q));
  const IntervalMatrix as = scale_by_power_of_two(A, -sc.a_exp);
  const IntervalMatrix rs = scale_by_power_of_two(R, sc.s_exp - sc.a_exp);
  const IntervalMatrix qs = scale_by_power_of_two(Q, -(sc.s_exp + sc.a_exp));
  MatrixXd am, rm, qm;
  {
    NearestRounding nearest;
    am = sliver::midpoint(as);
    rm = symmetric_midpoint(rs);
    qm = symmetric_midpoint(qs);
  }
  const SchurSolve s = stable_subspace_solution(am, MatrixXd(-rm), qm, options);
  result.margin = std::ldexp(s.margin, sc.a_exp);
  // A positive definite P gives A^T P + P A = -(Q + P R P) < 0, so A must be Hurwitz.
  if (q_pd == Certainty::proved && r_psd == Certainty::proved)
    if (const auto why = prove_not_hurwitz(A)) {
      result.feasible = Certainty::refuted;
      result.reason = "A is not Hurwitz (" + *why +
                      "): a positive definite P would make A^T P + P A = -(Q + P R P) negative definite";
      return result;
    }
  std::string why_not;
  if (s.status == SchurSolve::Status::ok) {
    MatrixXd p = newton_refine(am, -rm, qm, s.X, options);
    bool float_pd;
    {
      NearestRounding nearest;
      float_pd = Eigen::LLT<MatrixXd>(p).info() == Eigen::Success;
    }
    if (float_pd) {
      const RealBall g = ball::negate(ball::to_ball(rs));
      const RiccatiVerification v = verify_riccati(ball::to_ball(as), nullptr, g, g, ball::to_ball(qs), p, options.lyapunov);
      if (v.verified && v.stabilizing == Certainty::proved && v.positive_definite == Certainty::proved) {
        result.feasible = Certainty::proved;
        result.P = scale_by_power_of_two(p, sc.s_exp);
        result.enclosure = scale_by_power_of_two(v.enclosure, sc.s_exp);
        result.verified = true;
        result.max_rel_width = v.max_rel_width;
        result.positive_definite = v.positive_definite;
        result.stabilizing = v.stabilizing;
        result.residual = v.residual;
        result.reason = "the stabilizing solution (A + R P Hurwitz) is enclosed and proved positive definite";
        return result;
      }
      why_not = v.verified ? "the floating-point solution is enclosed but not proved stabilizing and positive definite"
                           : "the floating-point solution could not be verified";
    } else {
      why_not = "the floating-point stabilizing solution is not positive definite";
    }
  } else if (s.status == SchurSolve::Status::imaginary_axis) {
    why_not = "in floating point the Hamiltonian [[A, R], [-Q, -A^T]] has eigenvalues on or near the imaginary axis (min |Re lambda| = " +
              format_double(result.margin) + ")";
  } else if (s.status == SchurSolve::Status::not_graph) {
    why_not = "in floating point the stable invariant subspace of the Hamiltonian is not a graph";
  } else {
    why_not = "the Schur decomposition of the Hamiltonian did not converge";
  }

  if (r_psd == Certainty::proved) {
    // Frequencies where the gain bound is most likely violated: 0, the imaginary parts of the
    // Hamiltonian eigenvalues near the axis, the points between them, and a logarithmic grid.
    std::vector<double> omegas{0.0};
    std::vector<double> crossings;
    for (const cdouble& l : s.eigenvalues)
      if (std::abs(l.real()) <= 1e-3 * (1.0 + std::abs(l))) crossings.push_back(std::abs(l.imag()));
    std::sort(crossings.begin(), crossings.end());
    for (size_t k = 0; k < crossings.size(); ++k) {
      omegas.push_back(crossings[k]);
      if (k > 0) omegas.push_back(0.5 * (crossings[k - 1] + crossings[k]));
    }
    for (int k = -12; k <= 12; ++k) omegas.push_back(std::pow(2.0, k));
    if (const auto w = riccati_frequency_witness(as, rs, qs, omegas)) {
      result.feasible = Certainty::refuted;
      result.reason = "no symmetric solution exists: at omega = " + format_double(std::ldexp(w->omega, sc.a_exp)) +
                      " a vector z with x = (j omega I - A)^-1 R z gives x* Q x > z* R z (proved in interval "
                      "arithmetic), while every symmetric solution forces x* Q x <= z* R z";
      return result;
    }
  }
  result.reason = why_not + (r_psd == Certainty::proved ? "; no certificate of infeasibility was found"
                                                        : "; R is not proved positive semidefinite, so infeasibility "
                                                          "cannot be certified");
  return result;
}

}  // namespace sliver
