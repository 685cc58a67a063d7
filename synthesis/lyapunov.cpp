#include "synthesis/lyapunov.hpp"

#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <complex>
#include <limits>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "numerics/decimal.hpp"
#include "numerics/rounding.hpp"
#include "synthesis/lyapunov_operator.hpp"
#include "synthesis/power_scaling.hpp"
#include "synthesis/structural.hpp"
#include "synthesis/undecided.hpp"
#include "synthesis/verified_matrix.hpp"

namespace sliver {

using ball::ComplexBall;
using ball::RealBall;
using Eigen::Index;
using Eigen::MatrixXcd;
using Eigen::MatrixXd;

namespace lyapunov_detail {
namespace {

using cdouble = std::complex<double>;

std::string format_complex(cdouble z) {
  if (z.imag() == 0.0) return format_double(z.real());
  return format_double(z.real()) + (z.imag() < 0 ? " - " : " + ") + format_double(std::abs(z.imag())) + "i";
}

// Diagonal blocks (start, size) of a real quasi-triangular Schur factor.
std::vector<std::pair<Index, Index>> schur_blocks(const MatrixXd& t) {
  std::vector<std::pair<Index, Index>> blocks;
  const Index n = t.rows();
  for (Index k = 0; k < n;) {
    const Index size = (k + 1 < n && t(k + 1, k) != 0.0) ? 2 : 1;
    blocks.emplace_back(k, size);
    k += size;
  }
  return blocks;
}

std::vector<cdouble> block_eigenvalues(const MatrixXd& t, const std::vector<std::pair<Index, Index>>& blocks) {
  std::vector<cdouble> ev;
  for (const auto& [k, size] : blocks) {
    if (size == 1) {
      ev.emplace_back(t(k, k), 0.0);
    } else {
      const double a = t(k, k), b = t(k, k + 1), c = t(k + 1, k), d = t(k + 1, k + 1);
      const double mean = 0.5 * (a + d), half = 0.5 * (a - d);
      const cdouble root = std::sqrt(cdouble(half * half + b * c, 0.0));
      ev.push_back(mean + root);
      ev.push_back(mean - root);
    }
  }
  return ev;
}


// The bi x bj block Z of T_ii Z + Z T_jj^T = r (bi, bj in {1, 2}): closed form for 1 x 1, a
// fixed-size LU otherwise (no heap allocation in the inner loop of the triangular solve).
inline void solve_small(const double* tii, Index ldt, const double* tjj, Index bi, Index bj, double* r, Index ldr) {
  if (bi == 1 && bj == 1) {
    r[0] /= tii[0] + tjj[0];
    return;
  }
  using Small = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, 4, 4>;
  using SmallVec = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, 4, 1>;
  const Index size = bi * bj;
  Small k = Small::Zero(size, size);
  // vec Z column-major: (I (x) T_ii + T_jj (x) I) vec Z = vec r.
  for (Index q = 0; q < bj; ++q)
    for (Index a = 0; a < bi; ++a) {
      for (Index b = 0; b < bi; ++b) k(q * bi + a, q * bi + b) += tii[a + b * ldt];
      for (Index p = 0; p < bj; ++p) k(q * bi + a, p * bi + a) += tjj[q + p * ldt];
    }
  SmallVec rhs(size);
  for (Index q = 0; q < bj; ++q)
    for (Index a = 0; a < bi; ++a) rhs(q * bi + a) = r[a + q * ldr];
  const SmallVec z = Eigen::FullPivLU<Small>(k).solve(rhs);
  for (Index q = 0; q < bj; ++q)
    for (Index a = 0; a < bi; ++a) r[a + q * ldr] = z(q * bi + a);
}

// T Y + Y T^T = C for the quasi-triangular T, general C.
MatrixXd solve_quasi_triangular(const MatrixXd& t, const std::vector<std::pair<Index, Index>>& blocks,
                                const MatrixXd& ct) {
  const Index n = t.rows();
  MatrixXd y = ct;
  for (auto jb = blocks.rbegin(); jb != blocks.rend(); ++jb) {
    const auto [j0, bj] = *jb;
    const Index right = n - j0 - bj;
    if (right > 0) y.middleCols(j0, bj).noalias() -= y.rightCols(right) * t.block(j0, j0 + bj, bj, right).transpose();
    // Column block j from the bottom: solve row block i, then remove it from the rows above.
    for (auto ib = blocks.rbegin(); ib != blocks.rend(); ++ib) {
      const auto [i0, bi] = *ib;
      solve_small(&t(i0, i0), n, &t(j0, j0), bi, bj, &y(i0, j0), n);
      if (i0 > 0) y.block(0, j0, i0, bj).noalias() -= t.block(0, i0, i0, bi) * y.block(i0, j0, bi, bj);
    }
  }
  return y;
}

// The same for symmetric C: only the blocks on and above the diagonal are solved (the others are
// their mirror images), which halves the work.
MatrixXd solve_quasi_triangular_symmetric(const MatrixXd& t, const std::vector<std::pair<Index, Index>>& blocks,
                                          const MatrixXd& ct) {
  const Index n = t.rows();
  MatrixXd y = ct;
  for (auto jb = blocks.rbegin(); jb != blocks.rend(); ++jb) {
    const auto [j0, bj] = *jb;
    const Index right = n - j0 - bj, top = j0 + bj;
    if (right > 0) {
      // Rows 0..top of the block column: - Y(:, right) T(j, right)^T - T(:, right) Y(right, j),
      // with Y(right, j) = Y(j, right)^T already known from the columns to the right.
      y.block(0, j0, top, bj).noalias() -= y.block(0, top, top, right) * t.block(j0, top, bj, right).transpose();
      y.block(0, j0, top, bj).noalias() -= t.block(0, top, top, right) * y.block(j0, top, bj, right).transpose();
    }
    for (auto ib = jb; ib != blocks.rend(); ++ib) {
      const auto [i0, bi] = *ib;
      solve_small(&t(i0, i0), n, &t(j0, j0), bi, bj, &y(i0, j0), n);
      if (i0 > 0) y.block(0, j0, i0, bj).noalias() -= t.block(0, i0, i0, bi) * y.block(i0, j0, bi, bj);
    }
    if (j0 > 0) y.block(j0, 0, bj, j0) = y.block(0, j0, j0, bj).transpose();
    if (bj == 2) y(j0 + 1, j0) = y(j0, j0 + 1) = 0.5 * (y(j0 + 1, j0) + y(j0, j0 + 1));
  }
  return y;
}

}  // namespace

MatrixXd solve_mx_xmt(const MatrixXd& M, const MatrixXd& C, double singular_tolerance) {
  NearestRounding nearest;
  const Index n = M.rows();
  if (M.cols() != n || C.rows() != n || C.cols() != n)
    throw std::invalid_argument("Lyapunov equation: matrices of mismatched sizes");
  if (!M.allFinite() || !C.allFinite()) throw std::invalid_argument("Lyapunov equation: non-finite entries");
  if (n == 0) return MatrixXd(0, 0);
  Eigen::RealSchur<MatrixXd> schur(M);
  if (schur.info() != Eigen::Success)
    throw std::invalid_argument("Lyapunov equation: the Schur decomposition did not converge");
  const MatrixXd& t = schur.matrixT();
  const MatrixXd& u = schur.matrixU();
  const auto blocks = schur_blocks(t);

  // Unique solvability: lambda_i + lambda_j != 0 for all eigenvalue pairs.
  const auto ev = block_eigenvalues(t, blocks);
  const double threshold = singular_tolerance * M.norm();
  for (size_t i = 0; i < ev.size(); ++i)
    for (size_t j = i; j < ev.size(); ++j)
      if (std::abs(ev[i] + ev[j]) <= threshold)
        throw std::invalid_argument("the eigenvalues " + format_complex(ev[i]) + " and " + format_complex(ev[j]) +
                                    " of A have lambda_i + lambda_j ~ 0 in floating point");

  // T Y + Y T^T = U^T C U, by block columns from the right and block rows from the bottom.
  const bool symmetric = C == C.transpose();
  MatrixXd ct = u.transpose() * C * u;
  if (symmetric) ct = symmetrized(ct);
  const MatrixXd y = symmetric ? solve_quasi_triangular_symmetric(t, blocks, ct) : solve_quasi_triangular(t, blocks, ct);
  MatrixXd x = u * y * u.transpose();
  if (!x.allFinite()) throw std::invalid_argument("the floating-point Lyapunov solve overflowed");
  return x;
}

RealBall riccati_residual(const RealBall& m, const MatrixXd& x, const RealBall& q, const RealBall* b,
                          const RealBall* w) {
  const ball::SplitProduct mx = ball::split_product(m.mid, x);
  std::vector<MatrixXd> exact{q.mid, mx.exact, mx.exact.transpose()};
  RealBall quadratic_rest;
  MatrixXd quadratic_data_rad;
  if (w != nullptr) {
    // X G X = Z^T W Z with Z = B^T X = Z1 + Zr, W Z1 = Y1 + Yr, Z1^T Y1 = T1 + Tr (T1 exact):
    // Z^T W Z = T1 + Tr + Z1^T Yr + Zr^T W Z1 + Z1^T W Zr + Zr^T W Zr   (W, B at their midpoints).
    MatrixXd z1;
    RealBall zr;
    if (b != nullptr) {
      const ball::SplitProduct z = ball::split_product(MatrixXd(b->mid.transpose()), x);
      z1 = z.exact;
      zr = z.rest;
    } else {
      z1 = x;
      zr = ball::point(MatrixXd::Zero(x.rows(), x.cols()));
    }
    const ball::SplitProduct y = ball::split_product(w->mid, z1);
    const MatrixXd z1t = z1.transpose();
    const ball::SplitProduct t = ball::split_product(z1t, y.exact);
    exact.push_back(-t.exact);
    UpwardRounding up;
    const RealBall zrt = ball::transpose(zr);
    const RealBall wz1 = ball::add(ball::point(y.exact), y.rest);
    quadratic_rest = ball::add(t.rest, ball::multiply(z1t, y.rest));
    quadratic_rest = ball::add(quadratic_rest, ball::multiply(zrt, wz1));
    quadratic_rest = ball::add(quadratic_rest, ball::multiply(z1t, ball::multiply(w->mid, zr)));
    quadratic_rest = ball::add(quadratic_rest, ball::multiply(zrt, ball::multiply(w->mid, zr)));
    // Radii of the data: Z^T dW Z and the B perturbation X dB W B^T X + X B W dB^T X + ...
    const MatrixXd x_abs = x.cwiseAbs();
    const MatrixXd z_mag = z1.cwiseAbs() + ball::magnitude(zr);
    quadratic_data_rad = ball::nonnegative_product(z_mag.transpose(), ball::nonnegative_product(w->rad, z_mag));
    if (b != nullptr) {
      quadratic_data_rad += ball::quadratic_input_radius(x_abs, *b, ball::magnitude(*w));
    }
  }
  RealBall f = ball::exact_sum(exact);
  UpwardRounding up;
  f = ball::add(f, ball::add(mx.rest, ball::transpose(mx.rest)));
  const MatrixXd x_abs = x.cwiseAbs();
  const MatrixXd mr = ball::nonnegative_product(m.rad, x_abs);
  f.rad += q.rad + mr + mr.transpose();
  if (w != nullptr) {
    f = ball::subtract(f, quadratic_rest);
    f.rad += quadratic_data_rad;
  }
  return f;
}

namespace {

// Entrywise (complex) division of a complex ball by the complex balls delta (mid dre + i dim, radius
// drad), all entries of delta bounded away from 0. [upward]
ComplexBall divide_entrywise(const ComplexBall& z, const MatrixXd& dre, const MatrixXd& dim, const MatrixXd& drad) {
  ComplexBall q{MatrixXd(z.rows(), z.cols()), MatrixXd(z.rows(), z.cols()), MatrixXd(z.rows(), z.cols())};
  for (Index j = 0; j < z.cols(); ++j)
    for (Index i = 0; i < z.rows(); ++i) {
      const Interval zr(z.re(i, j)), zi(z.im(i, j)), dr(dre(i, j)), di(dim(i, j)), rho(drad(i, j));
      const Interval den = sqr(dr) + sqr(di);
      const Interval qre = (zr * dr + zi * di) / den;
      const Interval qim = (zi * dr - zr * di) / den;
      const double q_re = sliver::midpoint(qre), q_im = sliver::midpoint(qim);
      // |q_re + i q_im - zm/dm| <= the distances to the enclosing rectangle's corners.
      const double err_re = std::max(qre.upper() - q_re, q_re - qre.lower());
      const double err_im = std::max(qim.upper() - q_im, q_im - qim.lower());
      // |z/delta - zm/dm| <= (rz |dm| + |zm| rho) / (|dm| (|dm| - rho)).
      const Interval abs_d = sqrt(den);
      const Interval abs_z = sqrt(sqr(zr) + sqr(zi));
      const Interval spread =
          (Interval(z.rad(i, j)) * abs_d + abs_z * rho) / (abs_d * (abs_d - rho));
      q.re(i, j) = q_re;
      q.im(i, j) = q_im;
      q.rad(i, j) = err_re + err_im + spread.upper();
    }
  return q;
}

// Inflated copy of a box: radius 1.1 r + 1e-6 max(r) + the smallest normal double.
template <typename Ball>
Ball inflate(const Ball& b) {
  Ball r = b;
  const double top = b.rad.allFinite() ? b.rad.maxCoeff() : kInf;
  r.rad = ((b.rad * 1.1).array() + (top * 1e-6 + std::numeric_limits<double>::min())).matrix();
  return r;
}

struct EigenPreconditioner {
  ComplexBall v, v_inv, h;
  MatrixXd dre, dim, drad;      // d_i + d_j as complex balls
  std::vector<Index> partner;   // conj(V) = V Pi exactly: partner[i] is the column conjugate to i
};

std::optional<EigenPreconditioner> eigen_preconditioner(const RealBall& m, std::string& why) {
  const Index n = m.rows();
  Eigen::MatrixXcd vc, w;
  Eigen::VectorXcd d;
  {
    NearestRounding nearest;
    Eigen::EigenSolver<MatrixXd> es(m.mid, true);
    if (es.info() != Eigen::Success) {
      why = "the eigendecomposition did not converge";
      return std::nullopt;
    }
    vc = es.eigenvectors();
    d = es.eigenvalues();
    // Make conjugate eigenpairs exact conjugates (the quadratic term of the Krawczyk operator
    // relies on conj(V) = V Pi holding exactly).
    for (Index j = 0; j < n; ++j) {
      if (d(j).imag() == 0.0) {
        vc.col(j) = vc.col(j).real().cast<std::complex<double>>();
        continue;
      }
      if (j + 1 >= n || d(j + 1) != std::conj(d(j))) {
        why = "the eigenvalues are not in conjugate pairs";
        return std::nullopt;
      }
      vc.col(j + 1) = vc.col(j).conjugate();
      ++j;
    }
    w = vc.partialPivLu().inverse();
    if (!w.allFinite()) {
      why = "the eigenvector matrix is singular";
      return std::nullopt;
    }
  }
  UpwardRounding up;
  EigenPreconditioner p;
  p.partner.resize(n);
  for (Index j = 0; j < n; ++j) {
    if (d(j).imag() == 0.0) {
      p.partner[j] = j;
    } else {
      p.partner[j] = j + 1;
      p.partner[j + 1] = j;
      ++j;
    }
  }
  p.v = ball::point(vc.real(), vc.imag());
  const ComplexBall wb = ball::point(w.real(), w.imag());
  // V^-1 = W + (I - W V) V^-1, enclosed as in verified_inverse.
  const ComplexBall c = ball::identity_minus(ball::multiply(wb, p.v));
  const MatrixXd c_mag = ball::magnitude(c);
  const double alpha = ball::infinity_norm_upper(c_mag);
  if (!(alpha < 1.0)) {
    why = "the eigenvector matrix is too ill-conditioned (||I - V^-1 V|| >= 1)";
    return std::nullopt;
  }
  const MatrixXd w_mag = ball::magnitude(wb);
  const Interval beta =
      Interval(ball::infinity_norm_upper(w_mag)) * Interval(alpha) / (Interval(1.0) - Interval(alpha));
  const MatrixXd w_bound = (w_mag.array() + beta.upper()).matrix();
  p.v_inv = ComplexBall{wb.re, wb.im, ball::nonnegative_product(c_mag, w_bound)};

  // F = M V - V D (the eigen-residual, exactly enclosed for every M in the ball).
  const ComplexBall mv = ball::multiply(ball::to_complex(m), p.v);
  ComplexBall vd{MatrixXd(n, n), MatrixXd(n, n), MatrixXd(n, n)};
  for (Index j = 0; j < n; ++j)
    for (Index i = 0; i < n; ++i) {
      const Interval vr(p.v.re(i, j)), vi(p.v.im(i, j)), dr(d(j).real()), di(d(j).imag());
      const Interval re = vr * dr - vi * di, im = vr * di + vi * dr;
      vd.re(i, j) = sliver::midpoint(re);
      vd.im(i, j) = sliver::midpoint(im);
      vd.rad(i, j) = radius_upper(re) + radius_upper(im);
    }
  const ComplexBall f = ball::subtract(mv, vd);
  p.h = ball::multiply(p.v_inv, f);
  if (!ball::is_finite(p.h) || !ball::is_finite(p.v_inv)) {
    why = "the eigen-residual overflowed";
    return std::nullopt;
  }

  p.dre.resize(n, n);
  p.dim.resize(n, n);
  p.drad.resize(n, n);
  for (Index j = 0; j < n; ++j)
    for (Index i = 0; i < n; ++i) {
      const Interval re = Interval(d(i).real()) + Interval(d(j).real());
      const Interval im = Interval(d(i).imag()) + Interval(d(j).imag());
      p.dre(i, j) = sliver::midpoint(re);
      p.dim(i, j) = sliver::midpoint(im);
      p.drad(i, j) = radius_upper(re) + radius_upper(im);
      const Interval modulus = sqrt(sqr(Interval(p.dre(i, j))) + sqr(Interval(p.dim(i, j))));
      if (!((modulus - Interval(p.drad(i, j))).lower() > 0.0)) {
        why = "an eigenvalue sum lambda_i + lambda_j is not bounded away from 0";
        return std::nullopt;
      }
    }
  return p;
}

// S = (Y + Pi conj(Y) Pi^T) / 2, so that Re(V Y V^T) = V S V^T exactly. [upward]
ComplexBall real_symmetrize(const EigenPreconditioner& p, const ComplexBall& y) {
  const Index n = y.rows();
  ComplexBall s{MatrixXd(n, n), MatrixXd(n, n), MatrixXd(n, n)};
  for (Index j = 0; j < n; ++j)
    for (Index i = 0; i < n; ++i) {
      const Index pi = p.partner[i], pj = p.partner[j];
      const Interval re = (Interval(y.re(i, j)) + Interval(y.re(pi, pj))) * 0.5;
      const Interval im = (Interval(y.im(i, j)) - Interval(y.im(pi, pj))) * 0.5;
      s.re(i, j) = sliver::midpoint(re);
      s.im(i, j) = sliver::midpoint(im);
      s.rad(i, j) = (y.rad(i, j) + y.rad(pi, pj)) * 0.5 + radius_upper(re) + radius_upper(im);
    }
  return s;
}

// Y-coordinates of a real ball: V^-1 R V^-T. [upward]
ComplexBall to_eigen_coordinates(const EigenPreconditioner& p, const RealBall& r) {
  return ball::multiply(ball::multiply(p.v_inv, ball::to_complex(r)), ball::transpose(p.v_inv));
}

// E = Re(V Y V^T). [upward]
RealBall from_eigen_coordinates(const EigenPreconditioner& p, const ComplexBall& y) {
  return ball::real_part(ball::multiply(ball::multiply(p.v, y), ball::transpose(p.v)));
}

CorrectionEnclosure enclose_by_eigenvectors(const RealBall& m, const RealBall& r0, const RealBall* g,
                                            const LyapunovOptions& options) {
  CorrectionEnclosure out;
  const auto p = eigen_preconditioner(m, out.failure);
  if (!p) return out;
  UpwardRounding up;
  const ComplexBall g0 = to_eigen_coordinates(*p, r0);
  const MatrixXd h_mag = ball::magnitude(p->h);
  const MatrixXd h_mag_t = h_mag.transpose();
  // The quadratic term in Y-coordinates: V^-1 E G E V^-T = S (V^T G V) S with E = V S V^T.
  MatrixXd g_hat_mag;
  if (g != nullptr)
    g_hat_mag = ball::magnitude(ball::multiply(ball::multiply(ball::transpose(p->v), ball::to_complex(*g)), p->v));
  ComplexBall y = divide_entrywise(g0, p->dre, p->dim, p->drad);
  for (int step = 0; step < options.max_krawczyk_steps; ++step) {
    if (!ball::is_finite(y)) break;
    const ComplexBall y_try = inflate(y);
    const MatrixXd y_mag = ball::magnitude(y_try);
    ComplexBall numerator = g0;
    numerator.rad += ball::nonnegative_product(h_mag, y_mag) + ball::nonnegative_product(y_mag, h_mag_t);
    if (g != nullptr) {
      // 2 |S| |G^| |S| bounds S G^ S (existence) and the derivative term S(D) G^ S + S G^ S(D)
      // (uniqueness), as a ball centred at 0.
      const MatrixXd s_mag = ball::magnitude(real_symmetrize(*p, y_try));
      numerator.rad += 2.0 * ball::nonnegative_product(ball::nonnegative_product(s_mag, g_hat_mag), s_mag);
    }
    const ComplexBall k = divide_entrywise(numerator, p->dre, p->dim, p->drad);
    if (ball::is_finite(k) && ball::strictly_inside(k, y_try)) {
      out.E = from_eigen_coordinates(*p, k);
      out.verified = ball::is_finite(out.E);
      if (!out.verified) out.failure = "the enclosure overflowed";
      return out;
    }
    y = k;
  }
  out.failure = "the Krawczyk operator did not contract (eigenvector preconditioner)";
  return out;
}

RealBall vec(const RealBall& m) {
  return RealBall{Eigen::Map<const MatrixXd>(m.mid.data(), m.mid.size(), 1),
                  Eigen::Map<const MatrixXd>(m.rad.data(), m.rad.size(), 1)};
}

RealBall unvec(const RealBall& v, Index n) {
  return RealBall{Eigen::Map<const MatrixXd>(v.mid.data(), n, n), Eigen::Map<const MatrixXd>(v.rad.data(), n, n)};
}

CorrectionEnclosure enclose_by_kronecker(const RealBall& m, const RealBall& r0, const RealBall* g,
                                         const LyapunovOptions& options) {
  CorrectionEnclosure out;
  const Index n = m.rows(), nn = n * n;
  // L = I (x) M + M (x) I acting on vec E (column-major: entry (i, j) at i + n j).
  RealBall l{MatrixXd::Zero(nn, nn), MatrixXd::Zero(nn, nn)};
  {
    UpwardRounding up;
    for (Index j = 0; j < n; ++j)
      for (Index i = 0; i < n; ++i) {
        const Index row = i + n * j;
        for (Index k = 0; k < n; ++k) {
          l.mid(row, k + n * j) = m.mid(i, k);  // (M E)_ij
          l.rad(row, k + n * j) = m.rad(i, k);
        }
        for (Index k = 0; k < n; ++k) {
          if (k == j) continue;
          l.mid(row, i + n * k) = m.mid(j, k);  // (E M^T)_ij
          l.rad(row, i + n * k) = m.rad(j, k);
        }
        const Interval diag = Interval(m.mid(i, i)) + Interval(m.mid(j, j));
        l.mid(row, row) = sliver::midpoint(diag);
        l.rad(row, row) = radius_upper(diag) + m.rad(i, i) + m.rad(j, j);
      }
  }
  MatrixXd r;
  {
    NearestRounding nearest;
    r = Eigen::PartialPivLU<MatrixXd>(l.mid).inverse();
  }
  if (!r.allFinite()) {
    out.failure = "the Kronecker form is singular";
    return out;
  }
  UpwardRounding up;
  const RealBall c = ball::identity_minus(ball::multiply(r, l));
  const RealBall b = ball::multiply(r, vec(r0));
  const MatrixXd r_abs = r.cwiseAbs();
  const MatrixXd g_mag = g != nullptr ? ball::magnitude(*g) : MatrixXd();
  RealBall e = b;
  for (int step = 0; step < options.max_krawczyk_steps; ++step) {
    if (!ball::is_finite(e) || !ball::is_finite(c)) break;
    const RealBall e_try = inflate(e);
    RealBall k = ball::add(b, ball::multiply(c, e_try));
    if (g != nullptr) {
      // As above: the quadratic term as the ball <0, 2 |E| |G| |E|>.
      const MatrixXd em = ball::magnitude(unvec(e_try, n));
      const MatrixXd quadratic = 2.0 * ball::nonnegative_product(ball::nonnegative_product(em, g_mag), em);
      const MatrixXd q_vec = Eigen::Map<const MatrixXd>(quadratic.data(), quadratic.size(), 1);
      k.rad += ball::nonnegative_product(r_abs, q_vec);
    }
    if (ball::is_finite(k) && ball::strictly_inside(k, e_try)) {
      out.E = unvec(k, n);
      out.verified = true;
      return out;
    }
    e = k;
  }
  out.failure = "the Krawczyk operator did not contract (Kronecker form)";
  return out;
}

}  // namespace

CorrectionEnclosure enclose_correction(const RealBall& M, const RealBall& R0, const RealBall* g,
                                       const LyapunovOptions& options) {
  CorrectionEnclosure first = enclose_by_eigenvectors(M, R0, g, options);
  if (first.verified || M.rows() > options.kronecker_fallback_max_n) return first;
  CorrectionEnclosure second = enclose_by_kronecker(M, R0, g, options);
  if (!second.verified) second.failure = first.failure + "; " + second.failure;
  return second;
}

Certainty prove_hurwitz(const RealBall& a) {
  const Index n = a.rows();
  if (n == 0 || a.cols() != n) return Certainty::unknown;
  MatrixXd p;
  try {
    NearestRounding nearest;
    p = solve_mx_xmt(a.mid.transpose(), -MatrixXd::Identity(n, n), 1e-12);
    p = symmetrized(p);
  } catch (const std::invalid_argument&) {
    return Certainty::unknown;
  }
  UpwardRounding up;
  const RealBall atp = ball::multiply(ball::transpose(a), p);
  const RealBall minus_s = ball::negate(ball::add(atp, ball::transpose(atp)));  // -(A^T P + P A)
  if (positive_definite(minus_s) != Certainty::proved) return Certainty::unknown;
  const Certainty p_pd = positive_definite(ball::point(p));
  if (p_pd == Certainty::proved) return Certainty::proved;
  if (p_pd == Certainty::refuted) return Certainty::refuted;
  return Certainty::unknown;
}

}  // namespace lyapunov_detail

namespace {

IntervalMatrix entire_matrix(Index rows, Index cols) {
  return IntervalMatrix::Constant(rows, cols, entire_interval());
}

}  // namespace

MatrixXd solve_lyapunov_float(const MatrixXd& A, const MatrixXd& Q, LyapunovForm form, double singular_tolerance) {
  if (A.rows() != A.cols() || A.rows() == 0)
    throw std::invalid_argument("A must be a nonempty square matrix");
  if (Q.rows() != A.rows() || Q.cols() != A.cols()) throw std::invalid_argument("Q must have the size of A");
  NearestRounding nearest;
  const MatrixXd m = form == LyapunovForm::AtP_PA ? MatrixXd(A.transpose()) : A;
  return lyapunov_detail::solve_mx_xmt(m, -Q, singular_tolerance);
}

namespace {

// The solve for data scaled to size about 1 (see solve_lyapunov). `original` names A in messages.
LyapunovResult solve_scaled_lyapunov(const IntervalMatrix& A, const IntervalMatrix& Q, LyapunovForm form,
                                     const LyapunovOptions& options, const IntervalMatrix& original) {
  const Index n = A.rows();
  RealBall m = ball::to_ball(A);
  if (form == LyapunovForm::AtP_PA) m = ball::transpose(m);
  RealBall q = ball::to_ball(Q);
  const MatrixXd q_mid = symmetric_midpoint(Q);

  LyapunovResult result;
  std::string near_singular;  // set when the float test suggests that the operator is singular
  {
    NearestRounding nearest;
    try {
      result.P = lyapunov_detail::solve_mx_xmt(m.mid, -q_mid, options.singular_tolerance);
    } catch (const std::invalid_argument& e) {
      // A singular operator is a negative claim: made only when the zero pattern proves it.
      if (const auto why = prove_lyapunov_singular(original)) throw std::invalid_argument(*why);
      near_singular = e.what();
      try {
        result.P = lyapunov_detail::solve_mx_xmt(m.mid, -q_mid, 0.0);
      } catch (const std::invalid_argument&) {
        throw UndecidedAnswer(near_singular + ": whether the solution is unique is neither proved nor refuted");
      }
    }
    result.P = symmetrized(result.P);
  }
  const MatrixXd& p = result.P;

  RealBall r0;
  {
    r0 = ball::negate(lyapunov_detail::riccati_residual(m, p, q, nullptr, nullptr));
    UpwardRounding up;
    const Interval numerator(ball::frobenius_norm_upper(ball::magnitude(r0)));
    const Interval p_norm(ball::frobenius_norm_lower(ball::point(p)));
    const Interval denominator = Interval(2.0) * Interval(ball::frobenius_norm_lower(m)) * p_norm +
                                 Interval(ball::frobenius_norm_lower(q));
    result.residual = denominator.lower() > 0 ? (numerator / denominator).upper() : numerator.upper();
  }

  const auto correction = lyapunov_detail::enclose_correction(m, r0, nullptr, options);
  result.verified = correction.verified;
  if (correction.verified) {
    UpwardRounding up;
    result.enclosure = ball::to_interval_matrix(ball::add(ball::point(p), correction.E));
    result.positive_definite = positive_definite(result.enclosure);
    result.max_rel_width = max_relative_width(result.enclosure);
  } else {
    if (!near_singular.empty())
      throw UndecidedAnswer(near_singular + " and the solution could not be verified (" + correction.failure +
                            "): whether it is unique is neither proved nor refuted");
    result.enclosure = entire_matrix(n, n);
    result.positive_definite = Certainty::unknown;
    result.max_rel_width = kInf;
  }
  return result;
}

}  // namespace

LyapunovResult solve_lyapunov(const IntervalMatrix& A, const IntervalMatrix& Q, LyapunovForm form,
                              const LyapunovOptions& options) {
  require_square(A, "A");
  require_finite(A, "A");
  if (Q.rows() != A.rows() || Q.cols() != A.cols())
    throw std::invalid_argument("Q must have the size of A (" + std::to_string(A.rows()) + "x" +
                                std::to_string(A.cols()) + ")");
  require_symmetric(Q, "Q");
  require_finite(Q, "Q");
  // A^T P + P A + Q = 0 with A = 2^a Ah, Q = 2^q Qh and P = 2^(q - a) Ph is Ah^T Ph + Ph Ah + Qh = 0:
  // the float solve and its tolerances see data of size about 1 and no norm overflows. Positive
  // definiteness and the relative width and residual do not change with the factor.
  const int a_exp = magnitude_exponent(A), q_exp_raw = magnitude_exponent(Q);
  if (a_exp == kZeroExponent) {
    if (const auto why = prove_lyapunov_singular(A)) throw std::invalid_argument(*why);
  }
  const int a_shift = a_exp == kZeroExponent ? 0 : std::clamp(a_exp, -1000, 1000);
  const int q_shift = q_exp_raw == kZeroExponent ? 0 : std::clamp(q_exp_raw, -1000, 1000);
  LyapunovResult result = solve_scaled_lyapunov(scale_by_power_of_two(A, -a_shift), scale_by_power_of_two(Q, -q_shift),
                                                form, options, A);
  const int p_shift = q_shift - a_shift;
  if (p_shift != 0) {
    result.P = scale_by_power_of_two(result.P, p_shift);
    if (result.verified) result.enclosure = scale_by_power_of_two(result.enclosure, p_shift);
  }
  if (!result.P.allFinite())
    throw UndecidedAnswer("the solution has entries beyond the double range (P = 2^" + std::to_string(p_shift) +
                          " times a matrix of size about 1)");
  return result;
}

LyapunovResult solve_lyapunov(const IntervalMatrix& A, const IntervalMatrix& Q, LyapunovForm form) {
  return solve_lyapunov(A, Q, form, LyapunovOptions{});
}

LyapunovResult solve_lyapunov_point(const MatrixXd& A, const MatrixXd& Q, LyapunovForm form) {
  return solve_lyapunov(to_interval(A), to_interval(Q), form, LyapunovOptions{});
}

Certainty prove_hurwitz(const IntervalMatrix& A) {
  if (A.rows() != A.cols()) return Certainty::unknown;
  // Hurwitz is invariant under positive scaling; scaled to size about 1, the float Lyapunov solve
  // inside neither overflows nor meets its tolerance for no reason.
  for (Index j = 0; j < A.cols(); ++j)
    for (Index i = 0; i < A.rows(); ++i)
      if (is_empty(A(i, j)) || !is_bounded(A(i, j))) return Certainty::unknown;
  const int e = magnitude_exponent(A);
  if (e == kZeroExponent) return Certainty::refuted;
  return lyapunov_detail::prove_hurwitz(ball::to_ball(scale_by_power_of_two(A, -std::clamp(e, -1000, 1000))));
}

}  // namespace sliver
