// CARE enclosures as tight as the float solution: random well-conditioned problems, and an integer
// problem whose exact solution is known (R^-1 not a double, so the residual's R^-1 is not exact).
#include <catch2/catch.hpp>
#include <mpfr.h>

#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <tuple>
#include <random>
#include <memory>
#include <vector>

#include "numerics/eigen_interval.hpp"
#include "numerics/rounding.hpp"
#include "synthesis/dd_matrix.hpp"
#include "synthesis/riccati.hpp"
#include "synthesis/verified_matrix.hpp"
#include "random_matrices.hpp"

using Eigen::MatrixXd;
using sliver::CareResult;
using sliver::Certainty;

namespace {

using sliver::test::random_normal;

bool contains(const sliver::IntervalMatrix& box, const MatrixXd& x) {
  for (Eigen::Index j = 0; j < x.cols(); ++j)
    for (Eigen::Index i = 0; i < x.rows(); ++i)
      if (!(box(i, j).lower() <= x(i, j) && x(i, j) <= box(i, j).upper())) return false;
  return true;
}

double normwise_width(const sliver::IntervalMatrix& box) {
  double w = 0.0;
  for (Eigen::Index j = 0; j < box.cols(); ++j)
    for (Eigen::Index i = 0; i < box.rows(); ++i) w = std::max(w, box(i, j).upper() - box(i, j).lower());
  return w;
}

// A dense matrix of 320-bit MPFR numbers (round to nearest; a reference, not an enclosure).
class Mp {
 public:
  Mp(Eigen::Index r, Eigen::Index c) : rows_(r), cols_(c), v_(new mpfr_t[static_cast<size_t>(r * c)]) {
    for (Eigen::Index k = 0; k < r * c; ++k) mpfr_init2(v_[k], 320), mpfr_set_zero(v_[k], 1);
  }
  explicit Mp(const MatrixXd& d) : Mp(d.rows(), d.cols()) {
    for (Eigen::Index j = 0; j < cols_; ++j)
      for (Eigen::Index i = 0; i < rows_; ++i) mpfr_set_d((*this)(i, j), d(i, j), MPFR_RNDN);
  }
  Mp(const Mp&) = delete;
  Mp& operator=(const Mp&) = delete;
  ~Mp() {
    for (Eigen::Index k = 0; k < rows_ * cols_; ++k) mpfr_clear(v_[k]);
  }
  mpfr_ptr operator()(Eigen::Index i, Eigen::Index j) { return v_[static_cast<size_t>(i + rows_ * j)]; }
  MatrixXd to_double() {
    MatrixXd d(rows_, cols_);
    for (Eigen::Index j = 0; j < cols_; ++j)
      for (Eigen::Index i = 0; i < rows_; ++i) d(i, j) = mpfr_get_d((*this)(i, j), MPFR_RNDN);
    return d;
  }
  // this = sign_a * a * b + this (a: rows x k, b: k x cols).
  void add_product(Mp& a, Mp& b, int sign_a) {
    mpfr_t t;
    mpfr_init2(t, 320);
    for (Eigen::Index j = 0; j < cols_; ++j)
      for (Eigen::Index i = 0; i < rows_; ++i)
        for (Eigen::Index k = 0; k < a.cols_; ++k) {
          mpfr_mul(t, a(i, k), b(k, j), MPFR_RNDN);
          if (sign_a < 0) mpfr_neg(t, t, MPFR_RNDN);
          mpfr_add((*this)(i, j), (*this)(i, j), t, MPFR_RNDN);
        }
    mpfr_clear(t);
  }
  Eigen::Index cols() const { return cols_; }

 private:
  Eigen::Index rows_, cols_;
  std::unique_ptr<mpfr_t[]> v_;
};

// The stabilizing CARE solution to far beyond double precision, by defect correction from the float
// solution x: F(X) in MPFR (with R^-1 = W (RW)^-1 refined in MPFR from the float inverse), the
// correction from the double Lyapunov solver; each step gains ~13 digits. Checks that every entry
// of the reference lies in the enclosure.
bool reference_inside(const MatrixXd& a, const MatrixXd& b, const MatrixXd& q, const MatrixXd& r, const MatrixXd& x,
                      const sliver::IntervalMatrix& box) {
  const Eigen::Index n = a.rows(), m = b.cols();
  // R^-1 in MPFR: Newton-Schulz Y <- Y (2I - R Y) from the float inverse (quadratic convergence).
  Mp rm(r), y(MatrixXd(r.inverse()));
  for (int k = 0; k < 4; ++k) {
    Mp e(MatrixXd(2.0 * MatrixXd::Identity(m, m))), next(m, m);
    e.add_product(rm, y, -1);
    next.add_product(y, e, 1);
    for (Eigen::Index j = 0; j < m; ++j)
      for (Eigen::Index i = 0; i < m; ++i) mpfr_set(y(i, j), next(i, j), MPFR_RNDN);
  }
  Mp bm(b), bt(MatrixXd(b.transpose())), by(n, m), g(n, n), am(a), at(MatrixXd(a.transpose())), xm(x);
  by.add_product(bm, y, 1);
  g.add_product(by, bt, 1);
  for (int step = 0; step < 5; ++step) {
    Mp f(q), gx(n, n);
    f.add_product(at, xm, 1);
    f.add_product(xm, am, 1);
    gx.add_product(g, xm, 1);
    f.add_product(xm, gx, -1);
    const MatrixXd closed = a - g.to_double() * xm.to_double();
    const MatrixXd d = sliver::solve_lyapunov_float(closed, f.to_double(), sliver::LyapunovForm::AtP_PA);
    Mp dm(d);
    for (Eigen::Index j = 0; j < n; ++j)
      for (Eigen::Index i = 0; i < n; ++i) mpfr_add(xm(i, j), xm(i, j), dm(i, j), MPFR_RNDN);
  }
  for (Eigen::Index j = 0; j < n; ++j)
    for (Eigen::Index i = 0; i < n; ++i)
      if (mpfr_cmp_d(xm(i, j), box(i, j).lower()) < 0 || mpfr_cmp_d(xm(i, j), box(i, j).upper()) > 0) return false;
  return true;
}

}  // namespace

TEST_CASE("random CARE n = 20 and n = 50: relative width <= 1e-12, stabilizing and X > 0 proved") {
  for (const auto& [n, m, seed] : {std::tuple{20, 10, 11u}, std::tuple{20, 10, 12u}, std::tuple{50, 25, 13u}}) {
    std::mt19937 gen(seed);
    const MatrixXd a = random_normal(gen, n, n) / std::sqrt(double(n));
    const MatrixXd b = random_normal(gen, n, m);
    const MatrixXd l = random_normal(gen, m, m) / std::sqrt(double(m));
    MatrixXd r = l * l.transpose() + MatrixXd::Identity(m, m);
    r = 0.5 * (r + r.transpose()).eval();
    const CareResult c = sliver::solve_care(a, b, MatrixXd::Identity(n, n), r);
    INFO("n = " << n << ", m = " << m << ": width " << c.max_rel_width << ", condition " << c.lyapunov_condition);
    REQUIRE(c.verified);
    REQUIRE(c.stabilizing == Certainty::proved);
    REQUIRE(c.positive_definite == Certainty::proved);
    // Entrywise relative width: at n = 50 some entries are ~1e-5 of the largest, so this needs a
    // residual far below eps |X| (double-double), not just a normwise-accurate enclosure.
    REQUIRE(c.max_rel_width <= 1e-12);
    REQUIRE(normwise_width(c.enclosure) <= 1e-15 * c.X.cwiseAbs().maxCoeff());
    REQUIRE(contains(c.enclosure, c.X));
    // The enclosure is a few ulps wide: it must hold the solution computed to 320 bits.
    REQUIRE(reference_inside(a, b, MatrixXd::Identity(n, n), r, c.X, c.enclosure));
    REQUIRE(c.lyapunov_condition >= 1.0);
    REQUIRE(c.lyapunov_condition < 1e6);
  }
}

TEST_CASE("CARE with R^-1 not a double and a known integer solution: contained, width near eps") {
  // G = B R^-1 B^T = 3 I with B = 3 I, R = 3 I; Q = -(A^T X0 + X0 A - 3 X0^2) is an exact integer
  // matrix, so X0 solves the CARE; A - 3 X0 is Hurwitz (X0 > 0 dominates), so X0 is the stabilizing
  // solution and must lie in the enclosure.
  const int n = 20;
  std::mt19937 gen(5);
  std::uniform_int_distribution<int> small(-2, 2);
  MatrixXd x0 = MatrixXd::Zero(n, n), a(n, n);
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) a(i, j) = small(gen);
  for (int j = 0; j < n; ++j)
    for (int i = 0; i <= j; ++i) x0(i, j) = x0(j, i) = (i == j) ? 3 * n : small(gen);
  const MatrixXd q = -(a.transpose() * x0 + x0 * a - 3.0 * x0 * x0);
  const MatrixXd b = 3.0 * MatrixXd::Identity(n, n), r = 3.0 * MatrixXd::Identity(n, n);
  const CareResult c = sliver::solve_care(a, b, q, r);
  INFO("width " << c.max_rel_width << ", condition " << c.lyapunov_condition);
  REQUIRE(c.verified);
  REQUIRE(c.stabilizing == Certainty::proved);
  REQUIRE(c.positive_definite == Certainty::proved);
  REQUIRE(contains(c.enclosure, x0));
  REQUIRE(c.max_rel_width <= 1e-14);
}

TEST_CASE("solve_care_float matches the verified solve and proves nothing") {
  std::mt19937 gen(3);
  const int n = 12, m = 4;
  const MatrixXd a = random_normal(gen, n, n) / std::sqrt(double(n));
  const MatrixXd b = random_normal(gen, n, m);
  const MatrixXd q = MatrixXd::Identity(n, n), r = MatrixXd::Identity(m, m);
  const CareResult f = sliver::solve_care_float(a, b, q, r);
  const CareResult v = sliver::solve_care(a, b, q, r);
  REQUIRE_FALSE(f.verified);
  REQUIRE(f.stabilizing == Certainty::unknown);
  REQUIRE(v.verified);
  REQUIRE((f.X - v.X).norm() <= 1e-12 * v.X.norm());
  REQUIRE(f.residual <= 1e-14);
}

TEST_CASE("double-double products enclose the exact product with a radius near eps^2") {
  // a = a0 + 2^-40 a1 with integers |a0|, |a1| <= 1000 (51 bits: a double): a * b for an integer b
  // is then known exactly as the unevaluated sum a0 b + 2^-40 a1 b (each product exact in doubles),
  // while a plain double product of a and b is off by about 2^-53 of its entries.
  std::mt19937 gen(7);
  const int n = 40;
  const MatrixXd a0 = sliver::test::random_integers(gen, n, n, 1000), a1 = sliver::test::random_integers(gen, n, n, 1000);
  const MatrixXd b = sliver::test::random_integers(gen, n, n, 1000);
  const MatrixXd a = a0 + std::ldexp(1.0, -40) * a1;
  REQUIRE((a - a0) == std::ldexp(1.0, -40) * a1);
  const MatrixXd exact_hi = a0 * b, exact_lo = std::ldexp(1.0, -40) * (a1 * b);
  const sliver::ball::DDMatrix p = sliver::ball::dd_multiply(a, sliver::ball::dd_point(b));
  const sliver::ball::DDMatrix q = sliver::ball::dd_multiply(sliver::ball::dd_point(a), sliver::ball::dd_point(b));
  for (const auto* r : {&p, &q}) {
    double worst = 0.0;
    for (Eigen::Index j = 0; j < n; ++j)
      for (Eigen::Index i = 0; i < n; ++i) {
        // |(hi - exact_hi) + (lo - exact_lo)| <= rad: hi - exact_hi is exact (Sterbenz: exact_lo is
        // about 2^-40 of exact_hi), the rest is rounded, which the tolerance covers.
        const double d = (r->hi(i, j) - exact_hi(i, j)) + (r->lo(i, j) - exact_lo(i, j));
        const double tol = 1e-15 * (std::abs(r->lo(i, j)) + std::abs(exact_lo(i, j)) + std::abs(d));
        REQUIRE(std::abs(d) <= r->rad(i, j) + tol);
        worst = std::max(worst, r->rad(i, j) / (std::abs(exact_hi(i, j)) + 1.0));
      }
    INFO("largest radius relative to the entry: " << worst);
    REQUIRE(worst <= 1e-25);
  }
  // The ball form contains the exact sum and is about one rounding wide.
  const sliver::ball::RealBall ball = sliver::ball::to_ball(p);
  REQUIRE((ball.rad.array() <= 1e-15 * exact_hi.cwiseAbs().array() + 1e-300).all());
}
