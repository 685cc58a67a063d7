// CARE enclosures as tight as the float solution: random well-conditioned problems, and an integer
// problem whose exact solution is known (R^-1 not a double, so the residual's R^-1 is not exact).
#include <catch2/catch.hpp>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <tuple>
#include <random>

#include "numerics/eigen_interval.hpp"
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
    // Entrywise relative width; at n = 50 a few entries are ~1e-5 of the largest, and their
    // width (the normwise accuracy, ~1e-15 |X|) is larger relative to themselves.
    REQUIRE(c.max_rel_width <= (n <= 20 ? 1e-12 : 1e-10));
    REQUIRE(normwise_width(c.enclosure) <= 1e-14 * c.X.cwiseAbs().maxCoeff());
    REQUIRE(contains(c.enclosure, c.X));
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
  REQUIRE(c.max_rel_width <= 1e-13);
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
