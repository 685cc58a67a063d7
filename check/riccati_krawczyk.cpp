#include "check/riccati_krawczyk.hpp"

#include <Eigen/LU>

#include <utility>
#include <vector>

namespace sliver::check {

namespace {

using Eigen::Index;

Index ix(std::size_t i) { return static_cast<Index>(i); }

// The E-support of unknown (k, l): E = e_k e_l^T + e_l e_k^T, or e_k e_k^T on the diagonal.
std::vector<std::pair<std::size_t, std::size_t>> support(std::size_t k, std::size_t l) {
  if (k == l) return {{k, k}};
  return {{k, l}, {l, k}};
}

}  // namespace

bool krawczyk_symmetric_equation(const MpfiMatrix& at, const MpfiMatrix& s, const MpfiMatrix& q, const MpfiMatrix& x,
                                 std::string& why) {
  const std::size_t n = at.rows();
  const std::size_t N = sym_size(n);
  const bool has_s = s.rows() != 0;
  // The symmetric interval matrix read from the upper triangle of x, and its float midpoint.
  MpfiMatrix xs(n, n);
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = 0; j < n; ++j) xs(i, j) = i <= j ? x(i, j) : x(j, i);
  const Eigen::MatrixXd xc = midpoints(xs);
  const Eigen::MatrixXd ac = midpoints(at);
  const Eigen::MatrixXd sc = has_s ? midpoints(s) : Eigen::MatrixXd::Zero(ix(n), ix(n));
  if (!xc.allFinite() || !ac.allFinite() || !sc.allFinite()) {
    why = "the data or the enclosure are not finite";
    return false;
  }
  // Float Jacobian at the midpoint and its inverse (the preconditioner).
  const Eigen::MatrixXd uc = sc * xc, vc = xc * sc;
  Eigen::MatrixXd jf = Eigen::MatrixXd::Zero(ix(N), ix(N));
  for (std::size_t k = 0; k < n; ++k)
    for (std::size_t l = k; l < n; ++l)
      for (const auto& [a, b] : support(k, l))
        for (std::size_t i = 0; i < n; ++i)
          for (std::size_t j = i; j < n; ++j) {
            double v = 0;
            if (j == b) v += ac(ix(a), ix(i)) + vc(ix(i), ix(a));
            if (i == a) v += ac(ix(b), ix(j)) + uc(ix(b), ix(j));
            jf(ix(sym_index(i, j, n)), ix(sym_index(k, l, n))) += v;
          }
  Eigen::FullPivLU<Eigen::MatrixXd> lu(jf);
  if (!lu.isInvertible()) {
    why = "the float Jacobian at the enclosure's midpoint is singular";
    return false;
  }
  const Eigen::MatrixXd r = lu.inverse();
  if (!r.allFinite()) {
    why = "the float Jacobian at the enclosure's midpoint is singular";
    return false;
  }
  // F(x~) with the interval data.
  const MpfiMatrix xt = from_doubles(xc);
  MpfiMatrix f = add(add(multiply(transpose(at), xt), multiply(xt, at)), q);
  if (has_s) f = add(f, multiply(multiply(xt, s), xt));
  // The interval Jacobian over X: columns of E -> At^T E + E At + E (S P) + (P S) E.
  MpfiMatrix u, v;
  if (has_s) {
    u = multiply(s, xs);
    v = multiply(xs, s);
  }
  MpfiMatrix jx(N, N);
  std::vector<char> nonzero(N * N, 0);
  Mpfi t(kRiccatiPrecision);
  for (std::size_t k = 0; k < n; ++k)
    for (std::size_t l = k; l < n; ++l)
      for (const auto& [a, b] : support(k, l))
        for (std::size_t i = 0; i < n; ++i)
          for (std::size_t j = i; j < n; ++j) {
            if (j != b && i != a) continue;
            Mpfi& e = jx(sym_index(i, j, n), sym_index(k, l, n));
            if (j == b) {
              mpfi_add(e.get(), e.get(), at(a, i).get());
              if (has_s) mpfi_add(e.get(), e.get(), v(i, a).get());
            }
            if (i == a) {
              mpfi_add(e.get(), e.get(), at(b, j).get());
              if (has_s) mpfi_add(e.get(), e.get(), u(b, j).get());
            }
            nonzero[sym_index(i, j, n) * N + sym_index(k, l, n)] = 1;
          }
  // K = x~ - R f + (I - R J(X)) (X - x~), entry by entry.
  std::vector<Mpfi> dx(N, Mpfi(kRiccatiPrecision)), fv(N, Mpfi(kRiccatiPrecision));
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = i; j < n; ++j) {
      mpfi_sub(dx[sym_index(i, j, n)].get(), xs(i, j).get(), xt(i, j).get());
      fv[sym_index(i, j, n)] = f(i, j);
    }
  Mpfi kk(kRiccatiPrecision), c(kRiccatiPrecision);
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = i; j < n; ++j) {
      const std::size_t row = sym_index(i, j, n);
      mpfi_set(kk.get(), xt(i, j).get());
      for (std::size_t w = 0; w < N; ++w) {
        mpfi_mul_d(t.get(), fv[w].get(), r(ix(row), ix(w)));
        mpfi_sub(kk.get(), kk.get(), t.get());
      }
      for (std::size_t col = 0; col < N; ++col) {
        mpfi_set_ui(c.get(), row == col ? 1 : 0);
        for (std::size_t w = 0; w < N; ++w) {
          if (!nonzero[w * N + col]) continue;
          mpfi_mul_d(t.get(), jx(w, col).get(), r(ix(row), ix(w)));
          mpfi_sub(c.get(), c.get(), t.get());
        }
        mpfi_mul(t.get(), c.get(), dx[col].get());
        mpfi_add(kk.get(), kk.get(), t.get());
      }
      if (!strictly_inside(kk, xs(i, j))) {
        why = "the Krawczyk image of entry [" + std::to_string(i) + "][" + std::to_string(j) +
              "] is not inside the claimed enclosure";
        return false;
      }
    }
  return true;
}

}  // namespace sliver::check
