// synthesis/: Lyapunov and Riccati solvers with verified enclosures, DNN-observer Riccati conditions,
// gains. Exact solutions are built from integer data (so AᵀP + PA + Q = 0 holds exactly in doubles)
// and must lie inside the enclosures.
#include <catch2/catch.hpp>

#include <Eigen/Eigenvalues>
#include <cmath>
#include <cstdint>
#include <random>

#include "numerics/decimal.hpp"
#include "random_matrices.hpp"
#include "numerics/eigen_interval.hpp"
#include "synthesis/ball_matrix.hpp"
#include "synthesis/dnn_observer.hpp"
#include "synthesis/frequency_witness.hpp"
#include "synthesis/gains.hpp"
#include "synthesis/lyapunov.hpp"
#include "synthesis/power_scaling.hpp"
#include "synthesis/riccati.hpp"
#include "synthesis/structural.hpp"
#include "synthesis/undecided.hpp"
#include "synthesis/verified_matrix.hpp"

using namespace sliver;
using Eigen::MatrixXd;

namespace {

bool encloses(const IntervalMatrix& enclosure, const MatrixXd& exact) {
  for (Eigen::Index j = 0; j < exact.cols(); ++j)
    for (Eigen::Index i = 0; i < exact.rows(); ++i)
      if (!contains(enclosure(i, j), exact(i, j))) return false;
  return true;
}

bool subset(const IntervalMatrix& inner, const IntervalMatrix& outer) {
  for (Eigen::Index j = 0; j < inner.cols(); ++j)
    for (Eigen::Index i = 0; i < inner.rows(); ++i)
      if (!is_subset(inner(i, j), outer(i, j))) return false;
  return true;
}

using sliver::test::random_integers;
using sliver::test::random_normal;

IntervalMatrix decimal_matrix(const std::vector<std::vector<const char*>>& rows) {
  IntervalMatrix m(static_cast<Eigen::Index>(rows.size()), static_cast<Eigen::Index>(rows[0].size()));
  for (size_t i = 0; i < rows.size(); ++i)
    for (size_t j = 0; j < rows[i].size(); ++j)
      m(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j)) = enclose_decimal(rows[i][j]);
  return m;
}

MatrixXd lower_bounds(const IntervalMatrix& m) {
  return m.unaryExpr([](const Interval& x) { return x.lower(); });
}
MatrixXd upper_bounds(const IntervalMatrix& m) {
  return m.unaryExpr([](const Interval& x) { return x.upper(); });
}

}  // namespace

TEST_CASE("split products enclose the exact product tightly") {
  // Entries below 2^29 and n = 8: the exact product fits in int64 and in long double.
  std::mt19937 gen(7);
  std::uniform_int_distribution<std::int64_t> d(-(std::int64_t(1) << 29), std::int64_t(1) << 29);
  MatrixXd a(5, 8), b(8, 6);
  for (Eigen::Index j = 0; j < 8; ++j)
    for (Eigen::Index i = 0; i < 5; ++i) a(i, j) = static_cast<double>(d(gen));
  for (Eigen::Index j = 0; j < 6; ++j)
    for (Eigen::Index i = 0; i < 8; ++i) b(i, j) = static_cast<double>(d(gen));
  const ball::SplitProduct p = ball::split_product(a, b);
  const ball::RealBall total = ball::exact_sum({p.exact, p.rest.mid});
  UpwardRounding up;
  for (Eigen::Index j = 0; j < 6; ++j)
    for (Eigen::Index i = 0; i < 5; ++i) {
      std::int64_t exact = 0;
      for (Eigen::Index k = 0; k < 8; ++k)
        exact += static_cast<std::int64_t>(a(i, k)) * static_cast<std::int64_t>(b(k, j));
      const double rad = total.rad(i, j) + p.rest.rad(i, j);
      const long double lo = static_cast<long double>(-(rad - total.mid(i, j)));
      const long double hi = static_cast<long double>(total.mid(i, j) + rad);
      REQUIRE(lo <= static_cast<long double>(exact));
      REQUIRE(static_cast<long double>(exact) <= hi);
      REQUIRE(rad <= 4.0 * std::ldexp(std::abs(static_cast<double>(exact)), -52));
    }
}

TEST_CASE("verified inverse, eigenvalue bounds and positive definiteness") {
  MatrixXd s(3, 3);
  s << 4, 1, 0, 1, 3, 1, 0, 1, 2;
  const auto inv = verified_inverse(to_interval(s));
  REQUIRE(inv.has_value());
  {
    UpwardRounding up;
    // s * inv contains the identity.
    const ball::RealBall prod = ball::multiply(ball::point(s), ball::to_ball(*inv));
    const IntervalMatrix p = ball::to_interval_matrix(prod);
    REQUIRE(encloses(p, MatrixXd::Identity(3, 3)));
  }
  const SymmetricSpectrumBounds b = symmetric_spectrum_bounds(to_interval(s));
  const Eigen::SelfAdjointEigenSolver<MatrixXd> es(s);
  REQUIRE(contains(b.lambda_min, es.eigenvalues()(0)));
  REQUIRE(contains(b.lambda_max, es.eigenvalues()(2)));
  REQUIRE(width(b.lambda_max) < 1e-12);
  REQUIRE(positive_definite(to_interval(s)) == Certainty::proved);
  MatrixXd indefinite = s;
  indefinite(2, 2) = -1;
  REQUIRE(positive_definite(to_interval(indefinite)) == Certainty::refuted);
  MatrixXd singular = MatrixXd::Zero(2, 2);
  singular(0, 0) = 1;
  REQUIRE(positive_definite(to_interval(singular)) != Certainty::proved);
  REQUIRE_FALSE(verified_inverse(to_interval(singular)).has_value());
}

TEST_CASE("scalar Lyapunov equations, both forms") {
  MatrixXd a(1, 1), q(1, 1);
  a << -2;
  q << 3;
  for (const LyapunovForm form : {LyapunovForm::AtP_PA, LyapunovForm::AP_PAt}) {
    const LyapunovResult r = solve_lyapunov(a, q, form);
    REQUIRE(r.verified);
    REQUIRE(contains(r.enclosure(0, 0), 0.75));  // -4 p + 3 = 0
    REQUIRE(r.P(0, 0) == Approx(0.75));
    REQUIRE(r.positive_definite == Certainty::proved);
    REQUIRE(r.max_rel_width < 1e-15);
  }
  // a = -0.1 as decimal text: the exact solution 1/(2 * 1/10) = 5 lies inside, and so does the
  // solution for the double nearest to -0.1.
  IntervalMatrix ai(1, 1), qi(1, 1);
  ai(0, 0) = enclose_decimal("-0.1");
  qi(0, 0) = Interval(1.0);
  const LyapunovResult r = solve_lyapunov(ai, qi, LyapunovForm::AtP_PA);
  REQUIRE(r.verified);
  REQUIRE(contains(r.enclosure(0, 0), 5.0));
  const LyapunovResult point = solve_lyapunov(MatrixXd::Constant(1, 1, -0.1), MatrixXd::Constant(1, 1, 1.0),
                                              LyapunovForm::AtP_PA);
  REQUIRE(subset(point.enclosure, r.enclosure));
}

TEST_CASE("the two Lyapunov forms are transposes of each other") {
  MatrixXd a(2, 2), q(2, 2);
  a << -1, 2, 0, -3;
  q << 2, 1, 1, 4;
  const LyapunovResult r1 = solve_lyapunov(a, q, LyapunovForm::AP_PAt);
  const LyapunovResult r2 = solve_lyapunov(MatrixXd(a.transpose()), q, LyapunovForm::AtP_PA);
  REQUIRE(r1.verified);
  REQUIRE(r2.verified);
  REQUIRE((r1.P - r2.P).norm() < 1e-14);
  const MatrixXd residual = a * r1.P + r1.P * a.transpose() + q;
  REQUIRE(residual.norm() < 1e-13);
}

TEST_CASE("random integer Lyapunov problems: exact solution inside, tight, small residual") {
  std::mt19937 gen(11);
  for (const int n : {3, 10, 25, 50}) {
    // A stable with well separated spectrum; P symmetric integer; Q = -(A^T P + P A) exactly.
    const MatrixXd a = random_integers(gen, n, n, 3) - 2.0 * n * MatrixXd::Identity(n, n);
    MatrixXd p = random_integers(gen, n, n, 5);
    p = (p + p.transpose()).eval() + 4.0 * n * MatrixXd::Identity(n, n);
    const MatrixXd q = -(a.transpose() * p + p * a);  // integers: exact
    const LyapunovResult r = solve_lyapunov(a, q, LyapunovForm::AtP_PA);
    INFO("n = " << n);
    REQUIRE(r.verified);
    REQUIRE(encloses(r.enclosure, p));
    REQUIRE(r.max_rel_width <= 1e-8);
    REQUIRE(r.residual <= 1e-12);
    REQUIRE(r.positive_definite == Certainty::proved);
    // The dual form with the transposed data has the same exact solution.
    const LyapunovResult d = solve_lyapunov(MatrixXd(a.transpose()), q, LyapunovForm::AP_PAt);
    REQUIRE(d.verified);
    REQUIRE(encloses(d.enclosure, p));
  }
}

TEST_CASE("random real Lyapunov problems n <= 50: residual and width") {
  std::mt19937 gen(5);
  for (const int n : {5, 20, 50}) {
    const MatrixXd a = random_normal(gen, n, n) / std::sqrt(double(n)) - 2.0 * MatrixXd::Identity(n, n);
    const MatrixXd l = random_normal(gen, n, n);
    MatrixXd q = l * l.transpose() + MatrixXd::Identity(n, n);
    q = symmetrized(q);
    const LyapunovResult r = solve_lyapunov(a, q, LyapunovForm::AtP_PA);
    INFO("n = " << n);
    REQUIRE(r.verified);
    REQUIRE(r.residual <= 1e-12);
    REQUIRE(r.max_rel_width <= 1e-8);
    REQUIRE(r.positive_definite == Certainty::proved);
  }
}

TEST_CASE("interval data: the enclosure contains the solutions of the corner matrices") {
  const IntervalMatrix a = decimal_matrix({{"-1.3", "0.7", "0.1"}, {"0.2", "-2.9", "0.3"}, {"-0.4", "0.05", "-0.6"}});
  const IntervalMatrix q = decimal_matrix({{"1.1", "0.1", "0"}, {"0.1", "2.2", "0.3"}, {"0", "0.3", "0.7"}});
  const LyapunovResult r = solve_lyapunov(a, q, LyapunovForm::AtP_PA);
  REQUIRE(r.verified);
  REQUIRE(r.max_rel_width < 1e-13);
  for (const bool low : {true, false}) {
    const MatrixXd ac = low ? lower_bounds(a) : upper_bounds(a);
    const MatrixXd qc = low ? lower_bounds(q) : upper_bounds(q);
    const LyapunovResult c = solve_lyapunov(ac, qc, LyapunovForm::AtP_PA);
    REQUIRE(c.verified);
    REQUIRE(subset(c.enclosure, r.enclosure));
  }
  // A genuinely wide interval matrix (radius 0.01) still verifies and contains its corners.
  IntervalMatrix wide = a;
  wide(0, 0) = Interval(-1.31, -1.29);
  wide(1, 2) = Interval(0.29, 0.31);
  const LyapunovResult w = solve_lyapunov(wide, q, LyapunovForm::AtP_PA);
  REQUIRE(w.verified);
  REQUIRE(w.positive_definite == Certainty::proved);
  for (const double x : {-1.31, -1.29})
    for (const double y : {0.29, 0.31}) {
      MatrixXd ac = midpoint(a);
      ac(0, 0) = x;
      ac(1, 2) = y;
      const LyapunovResult c = solve_lyapunov(to_interval(ac), q, LyapunovForm::AtP_PA);
      REQUIRE(subset(c.enclosure, w.enclosure));
    }
}

TEST_CASE("Lyapunov special cases: no unique solution, unstable A, defective A") {
  MatrixXd saddle(2, 2);
  saddle << 1, 0, 0, -1;
  REQUIRE_THROWS_AS(solve_lyapunov(saddle, MatrixXd::Identity(2, 2), LyapunovForm::AtP_PA), std::invalid_argument);
  REQUIRE_THROWS_AS(solve_lyapunov(MatrixXd::Zero(3, 3), MatrixXd::Identity(3, 3), LyapunovForm::AtP_PA),
                    std::invalid_argument);
  MatrixXd nonsym(2, 2);
  nonsym << 1, 2, 3, 1;
  REQUIRE_THROWS_AS(solve_lyapunov(MatrixXd(-MatrixXd::Identity(2, 2)), nonsym, LyapunovForm::AtP_PA),
                    std::invalid_argument);
  REQUIRE_THROWS_AS(solve_lyapunov(MatrixXd::Identity(2, 3), MatrixXd::Identity(2, 2), LyapunovForm::AtP_PA),
                    std::invalid_argument);
  MatrixXd unstable(2, 2);
  unstable << 1, 1, 0, -2;
  const LyapunovResult u = solve_lyapunov(unstable, MatrixXd::Identity(2, 2), LyapunovForm::AtP_PA);
  REQUIRE(u.verified);
  REQUIRE(u.positive_definite == Certainty::refuted);
  REQUIRE(prove_hurwitz(to_interval(unstable)) == Certainty::refuted);
  // A Jordan block (critically damped): the eigenvector method cannot precondition it, the
  // Kronecker fallback does. Exact solution of A^T P + P A + I = 0: P = [[1/2, 1/4], [1/4, 3/4]].
  MatrixXd jordan(2, 2);
  jordan << -1, 1, 0, -1;
  const LyapunovResult j = solve_lyapunov(jordan, MatrixXd::Identity(2, 2), LyapunovForm::AtP_PA);
  REQUIRE(j.verified);
  MatrixXd pj(2, 2);
  pj << 0.5, 0.25, 0.25, 0.75;
  REQUIRE(encloses(j.enclosure, pj));
  REQUIRE(j.positive_definite == Certainty::proved);
  REQUIRE(prove_hurwitz(to_interval(jordan)) == Certainty::proved);
}

TEST_CASE("double-integrator CARE: X = [[sqrt 3, 1], [1, sqrt 3]], K = [1, sqrt 3]") {
  MatrixXd a(2, 2), b(2, 1), r(1, 1);
  a << 0, 1, 0, 0;
  b << 0, 1;
  r << 1;
  const CareResult c = solve_care(a, b, MatrixXd::Identity(2, 2), r);
  REQUIRE(c.verified);
  REQUIRE(c.stabilizing == Certainty::proved);
  REQUIRE(c.positive_definite == Certainty::proved);
  REQUIRE(c.max_rel_width < 1e-14);
  UpwardRounding up;
  const Interval sqrt3 = sqrt(Interval(3.0));
  REQUIRE(is_subset(sqrt3, c.enclosure(0, 0)));
  REQUIRE(is_subset(sqrt3, c.enclosure(1, 1)));
  REQUIRE(contains(c.enclosure(0, 1), 1.0));
  REQUIRE(contains(c.enclosure(1, 0), 1.0));
  REQUIRE(c.K(0, 0) == Approx(1.0));
  REQUIRE(c.K(0, 1) == Approx(std::sqrt(3.0)));
}

TEST_CASE("CARE with an exactly known stabilizing solution") {
  std::mt19937 gen(3);
  for (const int n : {4, 12}) {
    // B = I, R = 2 I: G = I/2; X = 8 I + S (S small integer symmetric) and A integer with
    // A - X/2 Hurwitz; Q = -(A^T X + X A - X X / 2) is exact in doubles.
    const MatrixXd a = random_integers(gen, n, n, 2);
    MatrixXd s = random_integers(gen, n, n, 1);
    s = (s + s.transpose()).eval();
    const MatrixXd x = 4.0 * n * MatrixXd::Identity(n, n) + 2.0 * s;
    const MatrixXd q = -(a.transpose() * x + x * a - 0.5 * x * x);
    const CareResult c = solve_care(a, MatrixXd::Identity(n, n), q, MatrixXd(2.0 * MatrixXd::Identity(n, n)));
    INFO("n = " << n);
    REQUIRE(c.verified);
    REQUIRE(c.stabilizing == Certainty::proved);
    REQUIRE(encloses(c.enclosure, x));
    REQUIRE(c.max_rel_width < 1e-12);
    REQUIRE(c.residual < 1e-12);
  }
}

TEST_CASE("CARE with decimal data: the enclosure contains the corner solutions") {
  const IntervalMatrix a = decimal_matrix({{"-0.1", "1"}, {"0.3", "-0.2"}});
  const IntervalMatrix b = decimal_matrix({{"0"}, {"1"}});
  const IntervalMatrix q = decimal_matrix({{"1", "0.1"}, {"0.1", "2"}});
  const IntervalMatrix r = decimal_matrix({{"0.3"}});
  const CareResult c = solve_care(a, b, q, r);
  REQUIRE(c.verified);
  REQUIRE(c.stabilizing == Certainty::proved);
  REQUIRE(c.max_rel_width < 1e-13);
  for (const bool low : {true, false}) {
    const auto corner = [low](const IntervalMatrix& m) { return low ? lower_bounds(m) : upper_bounds(m); };
    const CareResult p = solve_care(corner(a), corner(b), corner(q), corner(r));
    REQUIRE(p.verified);
    REQUIRE(subset(p.enclosure, c.enclosure));
  }
}

TEST_CASE("random CARE problems n <= 50: residual, width, stabilizing") {
  std::mt19937 gen(2);
  for (const auto& [n, m] : {std::pair{6, 2}, std::pair{20, 5}, std::pair{50, 25}}) {
    const MatrixXd a = random_normal(gen, n, n) / std::sqrt(double(n));
    const MatrixXd b = random_normal(gen, n, m);
    const CareResult c = solve_care(a, b, MatrixXd::Identity(n, n), MatrixXd(2.0 * MatrixXd::Identity(m, m)));
    INFO("n = " << n);
    REQUIRE(c.verified);
    REQUIRE(c.stabilizing == Certainty::proved);
    REQUIRE(c.positive_definite == Certainty::proved);
    REQUIRE(c.residual <= 1e-12);
    REQUIRE(c.max_rel_width <= 1e-12);  // observed ~9e-16: the double-double residual
    const Eigen::EigenSolver<MatrixXd> es(a - b * c.K, false);
    REQUIRE(es.eigenvalues().real().maxCoeff() < 0);
  }
}

TEST_CASE("CARE without a stabilizing solution fails with the reason") {
  MatrixXd b(2, 1), r(1, 1);
  b << 0, 1;
  r << 1;
  MatrixXd uncontrollable(2, 2);
  uncontrollable << 1, 0, 0, -1;  // the unstable mode x1 is not reached by u
  try {
    solve_care(uncontrollable, b, MatrixXd::Identity(2, 2), r);
    FAIL("expected NoStabilizingSolution");
  } catch (const NoStabilizingSolution& e) {
    REQUIRE(std::string(e.what()).find("not stabilizable") != std::string::npos);
  }
  MatrixXd oscillator(2, 2);
  oscillator << 0, 1, -1, 0;  // Q = 0: the undamped modes are unobservable in the cost
  try {
    solve_care(oscillator, b, MatrixXd::Zero(2, 2), r);
    FAIL("expected NoStabilizingSolution");
  } catch (const NoStabilizingSolution& e) {
    REQUIRE(std::string(e.what()).find("imaginary axis") != std::string::npos);
  }
  REQUIRE_THROWS_AS(solve_care(oscillator, b, MatrixXd::Identity(2, 2), MatrixXd(-r)), std::invalid_argument);
}

TEST_CASE("DNN Riccati condition: feasible with proof, infeasible with the margin") {
  // Scalar: 2 a p + r p^2 + q = 0 with a = -1, r = 1/2, q = 3/2: p = 1 (the smaller root).
  const IntervalMatrix a = decimal_matrix({{"-1"}});
  const DnnRiccatiResult f = solve_dnn_riccati(a, decimal_matrix({{"0.5"}}), decimal_matrix({{"1.5"}}));
  REQUIRE(f.feasible == Certainty::proved);
  REQUIRE(f.verified);
  REQUIRE(f.positive_definite == Certainty::proved);
  REQUIRE(f.stabilizing == Certainty::proved);
  REQUIRE(contains(f.enclosure(0, 0), 1.0));
  REQUIRE(f.margin == Approx(0.5));
  // a^2 < r q: the Hamiltonian eigenvalues are +-i, no solution.
  const DnnRiccatiResult g = solve_dnn_riccati(a, decimal_matrix({{"1"}}), decimal_matrix({{"2"}}));
  // Proved by the frequency witness: at omega = 0, x = -A^-1 R z = z and x* Q x = 2 > 1 = z* R z.
  REQUIRE(g.feasible == Certainty::refuted);
  REQUIRE(g.reason.find("no symmetric solution") != std::string::npos);
  REQUIRE(g.margin < 1e-12);
  // A not Hurwitz: no positive definite solution whatever R and Q are.
  const DnnRiccatiResult h = solve_dnn_riccati(decimal_matrix({{"0.5", "0"}, {"0", "-1"}}),
                                               decimal_matrix({{"0.1", "0"}, {"0", "0.1"}}),
                                               decimal_matrix({{"1", "0"}, {"0", "1"}}));
  REQUIRE(h.feasible == Certainty::refuted);
  REQUIRE(h.reason.find("not Hurwitz") != std::string::npos);
  // Bad input: Q not positive definite.
  REQUIRE_THROWS_AS(solve_dnn_riccati(a, decimal_matrix({{"1"}}), decimal_matrix({{"-2"}})), std::invalid_argument);
  // n = 3 with decimal data, the solution verified and its residual small.
  const DnnRiccatiResult k = solve_dnn_riccati(decimal_matrix({{"-2", "0.5", "0"}, {"0", "-1.5", "0.3"}, {"0.1", "0", "-1"}}),
                                               decimal_matrix({{"0.2", "0.05", "0"}, {"0.05", "0.1", "0"}, {"0", "0", "0.1"}}),
                                               decimal_matrix({{"1", "0", "0"}, {"0", "1", "0"}, {"0", "0", "1"}}));
  REQUIRE(k.feasible == Certainty::proved);
  REQUIRE(k.verified);
  REQUIRE(k.positive_definite == Certainty::proved);
  REQUIRE(k.residual < 1e-12);
  REQUIRE(k.max_rel_width < 1e-10);
}

TEST_CASE("DNN observer data of eq. 17: R_j and Q_j") {
  DnnObserverData d;
  d.A = decimal_matrix({{"-2", "1"}, {"0", "-3"}});
  d.C = decimal_matrix({{"1", "0"}});
  d.K1 = decimal_matrix({{"0.5"}, {"0.2"}});
  d.W1 = decimal_matrix({{"0.1", "0"}, {"0", "0.1"}});
  d.W2 = decimal_matrix({{"0.2"}, {"0.1"}});
  const IntervalMatrix i2 = decimal_matrix({{"1", "0"}, {"0", "1"}});
  const IntervalMatrix two = decimal_matrix({{"2", "0"}, {"0", "2"}});
  d.Lambda_sigma = two;
  d.Lambda_phi = decimal_matrix({{"4"}});
  d.Lambda_f = decimal_matrix({{"10", "0"}, {"0", "10"}});
  d.Lambda_xi1 = decimal_matrix({{"10", "0"}, {"0", "10"}});
  d.Lambda_xi2 = decimal_matrix({{"5"}});
  d.Lambda_1 = two;
  d.Lambda_2 = two;
  d.Lambda_fbar = decimal_matrix({{"0.1", "0"}, {"0", "0.2"}});
  d.Lambda_ftilde = decimal_matrix({{"0.3", "0"}, {"0", "0.1"}});
  d.Lambda_K1 = two;
  d.Lambda_K2 = decimal_matrix({{"20", "0"}, {"0", "20"}});
  d.Lambda_u = decimal_matrix({{"0.1", "0"}, {"0", "0.1"}});
  d.Q0 = i2;
  d.delta = enclose_decimal("0.1");
  d.f1 = enclose_decimal("0.5");
  d.f2 = enclose_decimal("0.25");
  d.l_sigma = enclose_decimal("1");
  d.phi_plus = enclose_decimal("1");
  d.v1 = enclose_decimal("0.5");
  const auto data = dnn_riccati_data(d);
  // Float evaluation of the formulas at the midpoints.
  const MatrixXd A = midpoint(d.A), C = midpoint(d.C), K1 = midpoint(d.K1), W1 = midpoint(d.W1), W2 = midpoint(d.W2);
  const MatrixXd I = MatrixXd::Identity(2, 2);
  const MatrixXd w_terms = W1 * (0.5 * I) * W1.transpose() + W2 * 0.25 * W2.transpose();
  const MatrixXd r1 = w_terms + 0.1 * I + 0.1 * I + K1 * 0.2 * K1.transpose();
  MatrixXd fbar(2, 2);
  fbar << 0.1, 0, 0, 0.2;
  const MatrixXd q1 = 0.01 * 0.5 * I + 0.01 * 0.5 * I + 2 * 0.5 * fbar + 2.0 * 1.0 * I + 0.5 * I + I;
  const MatrixXd r2 = K1 * ((C * (2.0 * I) * C.transpose())(0, 0) + 0.2) * K1.transpose() + 2 * 0.05 * I;
  const MatrixXd q2 = (2 * 0.5 * 0.2 + 0.25 * 0.3) * I + 2 * 1.0 * 0.5 * 0.1 * I + w_terms + 2.0 * I;
  auto near = [](const IntervalMatrix& enc, const MatrixXd& m) {
    return (midpoint(enc) - m).norm() <= 1e-14 * (1 + m.norm()) && max_relative_width(enc) < 1e-13;
  };
  REQUIRE(near(data[0].A, A - K1 * C));
  REQUIRE(near(data[0].R, r1));
  REQUIRE(near(data[0].Q, q1));
  REQUIRE(near(data[1].A, A));
  REQUIRE(near(data[1].R, r2));
  REQUIRE(near(data[1].Q, q2));
  for (int j = 0; j < 2; ++j) {
    const DnnRiccatiResult res = solve_dnn_riccati(data[j].A, data[j].R, data[j].Q);
    INFO("j = " << j + 1 << ": " << res.reason);
    REQUIRE(res.feasible == Certainty::proved);
    REQUIRE(res.positive_definite == Certainty::proved);
  }
  d.Lambda_phi = decimal_matrix({{"0"}});
  REQUIRE_THROWS_AS(dnn_riccati_data(d), std::invalid_argument);
}

TEST_CASE("pole placement, observer gain, LQE duality and the feedforward S") {
  MatrixXd a(2, 2), b(2, 1), c(1, 2);
  a << 0, 1, 0, 0;
  b << 0, 1;
  c << 1, 0;
  const PlaceResult p = place_poles(a, b, {{-1.0, 0.0}, {-2.0, 0.0}});
  REQUIRE(p.method == "ackermann");
  REQUIRE(p.K(0, 0) == Approx(2.0));  // s^2 + 3 s + 2
  REQUIRE(p.K(0, 1) == Approx(3.0));
  const PlaceResult pc = place_poles(a, b, {{-1.0, 2.0}, {-1.0, -2.0}});
  REQUIRE(pc.K(0, 0) == Approx(5.0));  // s^2 + 2 s + 5
  REQUIRE(pc.K(0, 1) == Approx(2.0));
  REQUIRE_THROWS_AS(place_poles(a, b, {{-1.0, 2.0}, {-1.0, 1.0}}), std::invalid_argument);
  MatrixXd b0(2, 1);
  b0 << 1, 0;  // (A, b0) is not controllable
  REQUIRE_THROWS_AS(place_poles(a, b0, {{-1.0, 0.0}, {-2.0, 0.0}}), std::invalid_argument);

  // Feedforward: the steady state of dx/dt = (A - b K) x + b S w has y = w.
  const MatrixXd s = static_feedforward(a, b, c, p.K);
  REQUIRE(s(0, 0) == Approx(2.0));
  const Eigen::VectorXd xss = -(a - b * p.K).fullPivLu().solve(b * s);
  REQUIRE((c * xss)(0) == Approx(1.0));

  // Observer by duality.
  const MatrixXd l = place_observer(a, c, {{-4.0, 0.0}, {-5.0, 0.0}});
  const Eigen::EigenSolver<MatrixXd> eo(a - l * c, false);
  std::vector<double> re{eo.eigenvalues()(0).real(), eo.eigenvalues()(1).real()};
  std::sort(re.begin(), re.end());
  REQUIRE(re[0] == Approx(-5.0));
  REQUIRE(re[1] == Approx(-4.0));

  // Several inputs: the Sylvester method, with a pole repeated more often than there are inputs.
  std::mt19937 gen(9);
  const MatrixXd a6 = random_normal(gen, 6, 6);
  const MatrixXd b6 = random_normal(gen, 6, 2);
  const std::vector<std::complex<double>> poles{{-1, 0}, {-2, 0}, {-2, 0}, {-2, 0}, {-3, 1}, {-3, -1}};
  const PlaceResult pm = place_poles(a6, b6, poles);
  REQUIRE(pm.method == "sylvester");
  REQUIRE(pm.max_pole_error < 1e-4);  // a triple pole is sensitive: errors ~ eps^(1/3)
  const PlaceResult ps = place_poles(a6, b6, {{-1, 0}, {-2, 0}, {-3, 0}, {-4, 0}, {-1, 1}, {-1, -1}});
  REQUIRE(ps.max_pole_error < 1e-9);

  // LQE: L = X C^T V^-1 and A - L C Hurwitz.
  MatrixXd v(1, 1);
  v << 0.5;
  const LqeResult e = lqe_gain(to_interval(a), to_interval(c), to_interval(MatrixXd::Identity(2, 2)), to_interval(v));
  REQUIRE(e.care.verified);
  REQUIRE(e.care.stabilizing == Certainty::proved);
  REQUIRE((e.L - e.care.X * c.transpose() / 0.5).norm() < 1e-12);
  const Eigen::EigenSolver<MatrixXd> el(a - e.L * c, false);
  REQUIRE(el.eigenvalues().real().maxCoeff() < 0);
}

TEST_CASE("Structural proofs: only exact zero patterns prove the non-generic negative claims") {
  MatrixXd saddle(2, 2), rotation(2, 2), swap(2, 2), b(2, 1);
  saddle << 1, 0, 0, -1;
  rotation << 0, 1, -1, 0;
  swap << 0, 1, 1, 0;
  b << 0, 1;
  REQUIRE(prove_not_stabilizable(to_interval(saddle), to_interval(b)));
  MatrixXd integrator(2, 2);
  integrator << 0, 1, 0, 0;
  REQUIRE_FALSE(prove_not_stabilizable(to_interval(integrator), to_interval(b)));   // controllable
  MatrixXd b1(2, 1);
  b1 << 1, 0;
  REQUIRE_FALSE(prove_not_stabilizable(to_interval(saddle), to_interval(b1)));      // x2 stable on its own
  // An unreached block with trace 0 (eigenvalues +-i) is not Hurwitz either.
  MatrixXd a3 = MatrixXd::Zero(3, 3);
  a3.topLeftCorner(2, 2) = rotation;
  a3(2, 2) = -1;
  MatrixXd b3(3, 1);
  b3 << 0, 0, 1;
  REQUIRE(prove_not_stabilizable(to_interval(a3), to_interval(b3)));

  REQUIRE(prove_lyapunov_singular(to_interval(saddle)));
  REQUIRE(prove_lyapunov_singular(to_interval(rotation)));
  REQUIRE(prove_lyapunov_singular(to_interval(integrator)));  // eigenvalue 0 (a zero row)
  REQUIRE(prove_lyapunov_singular(to_interval(swap)));  // a 2x2 block with trace exactly 0: +-1
  MatrixXd a1(3, 3);  // S diag(1, -1, -2) S^-1, S = [[1, 1, 0], [0, 1, 1], [1, 0, 1]]: one dense block
  a1 << 0, -1, 1, 0.5, -1.5, -0.5, 1.5, -1.5, -0.5;
  REQUIRE_FALSE(prove_lyapunov_singular(to_interval(a1)));  // singular, but nothing structural shows it
  REQUIRE_FALSE(prove_lyapunov_singular(decimal_matrix({{"0.1", "0"}, {"0", "-0.1"}})));  // not point data
  REQUIRE_FALSE(prove_lyapunov_singular(to_interval(MatrixXd(-MatrixXd::Identity(3, 3)))));

  REQUIRE(prove_imaginary_hamiltonian_mode(to_interval(rotation), to_interval(MatrixXd::Zero(2, 2))));
  REQUIRE_FALSE(prove_imaginary_hamiltonian_mode(to_interval(rotation), to_interval(MatrixXd::Identity(2, 2))));
  MatrixXd hidden(2, 2);
  hidden << 1, 2, -1, -1;  // trace 0, det 1: eigenvalues +-i
  REQUIRE(prove_imaginary_hamiltonian_mode(to_interval(hidden), to_interval(MatrixXd::Zero(2, 2))));
  REQUIRE_FALSE(prove_imaginary_hamiltonian_mode(to_interval(swap), to_interval(MatrixXd::Zero(2, 2))));  // det < 0
  MatrixXd q1 = MatrixXd::Zero(3, 3);
  q1(2, 2) = 1;  // Q sees x3 only, and x3 does not depend on the oscillator x1, x2
  REQUIRE(prove_imaginary_hamiltonian_mode(to_interval(a3), to_interval(q1)));
  a3(2, 0) = 1;  // now x3 depends on x1: the oscillator is visible through x3
  REQUIRE_FALSE(prove_imaginary_hamiltonian_mode(to_interval(a3), to_interval(q1)));

  REQUIRE(prove_not_hurwitz(to_interval(saddle)));
  REQUIRE(prove_not_hurwitz(to_interval(MatrixXd::Zero(2, 2))));
  REQUIRE(prove_not_hurwitz(to_interval(swap)));  // the inertia test finds the eigenvalue +1
  REQUIRE_FALSE(prove_not_hurwitz(to_interval(MatrixXd(-MatrixXd::Identity(2, 2)))));
}

TEST_CASE("Power-of-two scaling: exact for doubles, outward for decimals, no overflow") {
  REQUIRE(magnitude_exponent(to_interval(MatrixXd::Constant(1, 1, 3.0))) == 1);
  REQUIRE(magnitude_exponent(to_interval(MatrixXd::Zero(2, 2))) == kZeroExponent);
  const IntervalMatrix tenth = decimal_matrix({{"0.1"}});
  const IntervalMatrix scaled = scale_by_power_of_two(tenth, -3);
  REQUIRE(scaled(0, 0).lower() == tenth(0, 0).lower() / 8);
  REQUIRE(scaled(0, 0).upper() == tenth(0, 0).upper() / 8);
  // Below the normal range the bounds are rounded outward.
  const IntervalMatrix tiny = scale_by_power_of_two(tenth, -1070);
  REQUIRE(tiny(0, 0).lower() <= std::ldexp(0.1, -1070));
  REQUIRE(tiny(0, 0).upper() >= std::ldexp(0.1, -1070));
  REQUIRE(tiny(0, 0).upper() > 0.0);
  // Hurwitz proofs and Lyapunov solves at extreme scales.
  REQUIRE(prove_hurwitz(to_interval(MatrixXd(-1e160 * MatrixXd::Identity(3, 3)))) == Certainty::proved);
  REQUIRE(prove_hurwitz(to_interval(MatrixXd(-1e-300 * MatrixXd::Identity(3, 3)))) == Certainty::proved);
  const LyapunovResult l = solve_lyapunov(MatrixXd(-1e-200 * MatrixXd::Identity(2, 2)),
                                          MatrixXd(1e100 * MatrixXd::Identity(2, 2)), LyapunovForm::AtP_PA);
  REQUIRE(l.verified);
  REQUIRE(l.positive_definite == Certainty::proved);
  REQUIRE(contains(l.enclosure(0, 0), 5e299) );
  REQUIRE(l.P(0, 0) == Approx(5e299).epsilon(1e-14));
}

TEST_CASE("Lyapunov and CARE: unproved negative claims are undecided, proved ones are errors") {
  MatrixXd swap(2, 2);
  swap << 0, 1, 1, 0;
  REQUIRE_THROWS_AS(solve_lyapunov(swap, MatrixXd::Identity(2, 2), LyapunovForm::AtP_PA), std::invalid_argument);
  MatrixXd a1(3, 3);  // eigenvalues 1, -1, -2 in one dense block
  a1 << 0, -1, 1, 0.5, -1.5, -0.5, 1.5, -1.5, -0.5;
  REQUIRE_THROWS_AS(solve_lyapunov(a1, MatrixXd::Identity(3, 3), LyapunovForm::AtP_PA), UndecidedAnswer);
  MatrixXd b(2, 1), r(1, 1);
  b << 0, 1;
  r << 1;
  MatrixXd hidden(2, 2);
  hidden << 1, 2, -1, -1;  // eigenvalues +-i (trace 0, det 1), Q = 0: proved
  REQUIRE_THROWS_AS(solve_care(hidden, b, MatrixXd::Zero(2, 2), r), NoStabilizingSolution);
  MatrixXd a2(3, 3);  // S [[0, 1, 0], [-1, 0, 0], [0, 0, -1]] S^-1: +-i and -1 in one dense block
  a2 << 0, 1, -1, 0, 0, -1, 1, 0, -1;
  MatrixXd b3(3, 1);
  b3 << 0, 0, 1;
  REQUIRE_THROWS_AS(solve_care(a2, b3, MatrixXd::Zero(3, 3), r), UndecidedAnswer);
  // Q = 1e12 I, R = 1e-10: solved and verified.
  MatrixXd integrator(2, 2);
  integrator << 0, 1, 0, 0;
  const CareResult big = solve_care(integrator, b, MatrixXd(1e12 * MatrixXd::Identity(2, 2)), r);
  REQUIRE(big.stabilizing == Certainty::proved);
  REQUIRE(big.K(0, 0) == Approx(1e6).epsilon(1e-12));
  // A = 0 with B = e2: x1 is reached by no input and does not decay, proved.
  REQUIRE_THROWS_AS(solve_care(MatrixXd::Zero(2, 2), b, MatrixXd(1e12 * MatrixXd::Identity(2, 2)), r),
                    NoStabilizingSolution);
  const CareResult small = solve_care(MatrixXd::Zero(2, 2), MatrixXd::Identity(2, 2), MatrixXd::Identity(2, 2),
                                      MatrixXd(1e-10 * MatrixXd::Identity(2, 2)));
  REQUIRE(small.stabilizing == Certainty::proved);
  // A = 0, B = I, Q = I, R = rI: X = sqrt(r) I, K = I / sqrt(r).
  REQUIRE(small.enclosure(0, 0).lower() <= 1e-5 * (1 + 1e-15));
  REQUIRE(small.enclosure(0, 0).upper() >= 1e-5 * (1 - 1e-15));
  REQUIRE(small.K(0, 0) == Approx(1e5).epsilon(1e-12));
}

TEST_CASE("DNN Riccati: the frequency witness proves that no symmetric solution exists") {
  // 2 a p + r p^2 + q = 0 has no real root when a^2 < r q.
  const auto w = riccati_frequency_witness(decimal_matrix({{"-1"}}), decimal_matrix({{"1"}}), decimal_matrix({{"2"}}), {0.0});
  REQUIRE(w);
  REQUIRE(w->gain.lower() > w->reference.upper());
  // Feasible data (p = 1 for a = -1, r = 1/2, q = 3/2): no frequency violates the bound.
  std::vector<double> grid;
  for (int k = -20; k <= 20; ++k) grid.push_back(std::pow(2.0, k * 0.5));
  REQUIRE_FALSE(riccati_frequency_witness(decimal_matrix({{"-1"}}), decimal_matrix({{"0.5"}}), decimal_matrix({{"1.5"}}), grid));
  // An oscillatory 2x2 example: lightly damped A, the gain peak at omega ~ 1 exceeds the bound while
  // omega = 0 does not (|G(0)|^2 = q r / |det A|^2 ...): the solver finds the witness itself.
  const DnnRiccatiResult d = solve_dnn_riccati(decimal_matrix({{"0", "1"}, {"-1", "-0.1"}}),
                                               decimal_matrix({{"0", "0"}, {"0", "0.1"}}),
                                               decimal_matrix({{"0.1", "0"}, {"0", "0.1"}}));
  REQUIRE(d.feasible == Certainty::refuted);
  REQUIRE(d.reason.find("no symmetric solution") != std::string::npos);
  // The boundary case a = -1, r = q = 1 (p = 1 solves it, not stabilizing) is left unknown.
  const DnnRiccatiResult u = solve_dnn_riccati(decimal_matrix({{"-1"}}), decimal_matrix({{"1"}}), decimal_matrix({{"1"}}));
  REQUIRE(u.feasible == Certainty::unknown);
}
