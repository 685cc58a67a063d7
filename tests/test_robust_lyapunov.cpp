// Common quadratic Lyapunov functions over vertex families (synthesis/robust_lyapunov) and the
// `sliver synth robust-lyap` command: families with a known answer, the affinity check, bad input.
#include <catch2/catch.hpp>

#include <Eigen/Dense>
#include <nlohmann/json.hpp>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "cli_run.hpp"
#include "numerics/rounding.hpp"
#include "synthesis/robust_lyapunov.hpp"

using namespace sliver;
using Eigen::MatrixXd;
using sliver_test::run_sliver;
using sliver_test::write_scratch_file;

namespace {

// min over vertices of lambda_min(-(F^T P + P F + Q)) in plain double arithmetic.
double float_margin(const std::vector<MatrixXd>& f, const MatrixXd& p, const MatrixXd& q) {
  double m = 1e300;
  for (const auto& fv : f) {
    const MatrixXd minus_m = -(fv.transpose() * p + p * fv + q);
    m = std::min(m, Eigen::SelfAdjointEigenSolver<MatrixXd>(minus_m).eigenvalues().minCoeff());
  }
  return m;
}

bool hurwitz(const MatrixXd& a) { return (a.eigenvalues().real().array() < 0.0).all(); }

// Shorten & Narendra: two Hurwitz 2 x 2 matrices have a common quadratic Lyapunov function iff
// A1 A2 and A1 A2^-1 have no negative real eigenvalue. For a real 2 x 2 matrix M the eigenvalues
// are real iff tr^2 - 4 det >= 0, and one is negative iff tr < 0 or det < 0 then.
bool has_negative_real_eigenvalue(const MatrixXd& m, double& discriminant) {
  const double tr = m.trace(), det = m.determinant();
  discriminant = tr * tr - 4.0 * det;
  return discriminant >= 0.0 && (tr < 0.0 || det < 0.0);
}

MatrixXd motor_a(double alpha) { return (MatrixXd(2, 2) << 0, 1, 0, alpha).finished(); }

std::vector<Interval> motor_box() { return {Interval(-1.5, 4.5), Interval(30.0, 90.0)}; }

ExprMatrix parsed(const std::vector<std::vector<std::string>>& texts) {
  ExprMatrix m;
  for (const auto& row : texts) {
    m.emplace_back();
    for (const auto& t : row) {
      m.back().push_back(expr::parse_expression(t, {"alpha", "beta"}));
      require_affine(m.back().back(), 2, "entry");
    }
  }
  return m;
}

}  // namespace

TEST_CASE("robust_lyapunov: a family with P = I feasible is proved, margin a rigorous lower bound") {
  // A_v + A_v^T + I = -I for every vertex: P = I works with Q = I.
  std::vector<MatrixXd> a;
  for (double w : {-3.0, 0.5, 2.0}) a.push_back((MatrixXd(2, 2) << -1, w, -w, -1).finished());
  RobustLyapunovProblem problem;
  problem.a = point_vertices(a);
  const RobustLyapunovResult r = robust_lyapunov(problem);
  REQUIRE(r.proved);
  CHECK(r.status == "proved");
  CHECK(r.variant == RobustLyapunovVariant::lyapunov);
  CHECK(r.gain.size() == 0);
  CHECK(r.p_min_eigenvalue > 0.0);
  CHECK(r.p_min_eigenvalue <= Eigen::SelfAdjointEigenSolver<MatrixXd>(r.p).eigenvalues().minCoeff());
  CHECK(r.margin > 0.0);
  CHECK(r.margin <= float_margin(a, r.p, MatrixXd::Identity(2, 2)) + 1e-12);
  CHECK(r.worst_vertex >= 0);
  CHECK(r.worst_vertex < 3);
}

TEST_CASE("robust_lyapunov: a vertex that is not Hurwitz is never proved") {
  const MatrixXd stable = -MatrixXd::Identity(2, 2);
  const MatrixXd unstable = (MatrixXd(2, 2) << 0.5, 0, 0, -1).finished();
  RobustLyapunovProblem problem;
  problem.a = point_vertices({stable, unstable});
  const RobustLyapunovResult r = robust_lyapunov(problem);
  CHECK_FALSE(r.proved);
  CHECK((r.status == "no_common_p" || r.status == "proof_failed"));
  CHECK_FALSE(r.reason.empty());
  CHECK_FALSE(r.margin > 0.0);
}

TEST_CASE("robust_lyapunov: an interval vertex containing an unstable matrix is not proved") {
  // The midpoint -0.5 is stable, but [-2, 1] in entry (0,0) contains unstable members.
  IntervalMatrix a = to_interval(MatrixXd(-MatrixXd::Identity(2, 2)));
  a(0, 0) = Interval(-2.0, 1.0);
  RobustLyapunovProblem problem;
  problem.a = {a};
  CHECK_FALSE(robust_lyapunov(problem).proved);
}

TEST_CASE("robust_lyapunov: 2 x 2 pairs agree with the Shorten-Narendra condition") {
  int with = 0, without = 0;
  for (double damping : {0.1, 0.3, 0.6, 1.0})
    for (double s : {1.0, 1.2, 1.4, 1.6, 2.0, 2.5, 3.0, 5.0}) {
      const MatrixXd a1 = (MatrixXd(2, 2) << -damping, 1, -1, -damping).finished();
      MatrixXd t = MatrixXd::Identity(2, 2);
      t(1, 1) = s;
      const MatrixXd a2 = t * a1 * t.inverse();
      REQUIRE(hurwitz(a1));
      REQUIRE(hurwitz(a2));
      double d1 = 0.0, d2 = 0.0;
      const bool product = has_negative_real_eigenvalue(a1 * a2, d1);
      const bool quotient = has_negative_real_eigenvalue(a1 * a2.inverse(), d2);
      const bool obstructed = product || quotient;
      // Only pairs clearly on one side of the boundary (an eigenvalue pair about to become real).
      if (std::abs(d1) < 0.01 || (std::abs(d2) < 0.01 && s != 1.0)) continue;
      RobustLyapunovProblem problem;
      problem.a = point_vertices({a1, a2});
      const RobustLyapunovResult r = robust_lyapunov(problem);
      INFO("damping " << damping << ", s " << s << ": " << r.status << " " << r.reason);
      CHECK(r.proved == !obstructed);
      (obstructed ? without : with) += 1;
    }
  // The sweep covers both answers.
  CHECK(with >= 5);
  CHECK(without >= 5);
}

TEST_CASE("robust_lyapunov: n = 10 with 4 affine parameters (16 vertices)") {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  auto random = [&](int n) {
    MatrixXd m(n, n);
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j) m(i, j) = u(rng);
    return m;
  };
  const int n = 10;
  const MatrixXd r0 = random(n);
  const MatrixXd a0 = -3.0 * MatrixXd::Identity(n, n) + (r0 - r0.transpose());
  std::vector<MatrixXd> ai;
  for (int k = 0; k < 4; ++k) ai.push_back(0.1 * random(n));
  std::vector<MatrixXd> vertices;
  for (int v = 0; v < 16; ++v) {
    MatrixXd a = a0;
    for (int k = 0; k < 4; ++k) a += ((v >> k) & 1 ? 1.0 : -1.0) * ai[k];
    vertices.push_back(a);
  }
  RobustLyapunovProblem problem;
  problem.a = point_vertices(vertices);
  const RobustLyapunovResult r = robust_lyapunov(problem);
  REQUIRE(r.proved);
  CHECK(r.p.rows() == n);
  CHECK(r.margin <= float_margin(vertices, r.p, MatrixXd::Identity(n, n)) + 1e-12);
}

TEST_CASE("robust_lyapunov: motor rig state feedback k and observer H_p over alpha x beta") {
  const std::vector<IntervalMatrix> a = affine_vertices(parsed({{"0", "1"}, {"0", "alpha"}}), motor_box(), "A");
  REQUIRE(a.size() == 4);
  // Vertex 1 takes the upper bound of alpha (bit 0) and the lower bound of beta.
  CHECK(a[1](1, 1).lower() == 4.5);

  SECTION("state feedback") {
    RobustLyapunovProblem problem;
    problem.a = a;
    problem.b = affine_vertices(parsed({{"0"}, {"beta"}}), motor_box(), "B");
    const RobustLyapunovResult r = robust_lyapunov(problem);
    REQUIRE(r.proved);
    CHECK(r.variant == RobustLyapunovVariant::state_feedback);
    REQUIRE(r.gain.rows() == 1);
    REQUIRE(r.gain.cols() == 2);
    std::vector<MatrixXd> closed;
    for (double alpha : {-1.5, 4.5})
      for (double beta : {30.0, 90.0}) {
        const MatrixXd b = (MatrixXd(2, 1) << 0, beta).finished();
        closed.push_back(motor_a(alpha) - b * r.gain);
        CHECK(hurwitz(closed.back()));
      }
    CHECK(r.margin <= float_margin(closed, r.p, MatrixXd::Identity(2, 2)) + 1e-12);
  }
  SECTION("observer") {
    RobustLyapunovProblem problem;
    problem.a = a;
    problem.c = point_vertices(std::vector<MatrixXd>(4, (MatrixXd(1, 2) << 1, 0).finished()));
    const RobustLyapunovResult r = robust_lyapunov(problem);
    REQUIRE(r.proved);
    CHECK(r.variant == RobustLyapunovVariant::observer);
    REQUIRE(r.gain.rows() == 2);
    REQUIRE(r.gain.cols() == 1);
    const MatrixXd c = (MatrixXd(1, 2) << 1, 0).finished();
    std::vector<MatrixXd> error;
    for (double alpha : {-1.5, 4.5}) {
      error.push_back(motor_a(alpha) - r.gain * c);
      CHECK(hurwitz(error.back()));
    }
    CHECK(r.margin <= float_margin(error, r.p, MatrixXd::Identity(2, 2)) + 1e-12);
  }
}

TEST_CASE("robust_lyapunov: the open-loop motor rig has no common P (unstable vertices)") {
  RobustLyapunovProblem problem;
  problem.a = affine_vertices(parsed({{"0", "1"}, {"0", "alpha"}}), motor_box(), "A");
  CHECK_FALSE(robust_lyapunov(problem).proved);
}

TEST_CASE("require_affine: proved symbolically, not by the look of the text") {
  const std::vector<std::string> names = {"alpha", "beta"};
  for (const char* ok : {"3", "2*(alpha+1) - alpha", "alpha - 0.5*beta", "sqrt(2)*beta", "(alpha + beta)/4"})
    CHECK_NOTHROW(require_affine(expr::parse_expression(ok, names), 2, "e"));
  for (const char* bad : {"alpha*beta", "alpha^2", "sin(alpha)", "alpha/beta", "abs(alpha)", "jump(alpha)", "1/alpha"}) {
    INFO(bad);
    CHECK_THROWS_WITH(require_affine(expr::parse_expression(bad, names), 2, "A[1][1]"),
                      Catch::Contains("A[1][1]: not affine"));
  }
}

TEST_CASE("robust_lyapunov: shapes are checked") {
  RobustLyapunovProblem problem;
  problem.a = point_vertices({MatrixXd::Zero(2, 3)});
  CHECK_THROWS_AS(robust_lyapunov(problem), std::invalid_argument);
  problem.a = point_vertices({-MatrixXd::Identity(2, 2)});
  problem.b = point_vertices({MatrixXd::Ones(3, 1)});
  CHECK_THROWS_WITH(robust_lyapunov(problem), Catch::Contains("B"));
  problem.b.clear();
  problem.q = to_interval(MatrixXd((MatrixXd(2, 2) << 1, 2, 0, 1).finished()));
  CHECK_THROWS_WITH(robust_lyapunov(problem), Catch::Contains("Q"));
}

// ---- CLI ------------------------------------------------------------------------------------

namespace {

const char* kMotorParams = R"("params": {"alpha": ["-1.5", "4.5"], "beta": [30, 90]})";

sliver_test::CliRun robust_lyap(const std::string& body) {
  return run_sliver("synth robust-lyap --json " + write_scratch_file("{" + body + "}"));
}

}  // namespace

TEST_CASE("synth robust-lyap: motor rig state feedback and observer are proved (exit 0)") {
  const auto fb = robust_lyap(std::string(R"("A": [["0","1"],["0","alpha"]], "B": [0, "beta"], )") + kMotorParams);
  INFO(fb.err);
  REQUIRE(fb.code == 0);
  const auto j = nlohmann::json::parse(fb.out);
  CHECK(j.at("proved") == true);
  CHECK(j.at("status") == "proved");
  CHECK(j.at("vertices") == 4);
  CHECK(j.at("P").size() == 2);
  CHECK(j.at("k").size() == 1);
  CHECK(j.at("k").at(0).size() == 2);
  CHECK(j.at("margin").get<double>() > 0.0);
  CHECK_FALSE(j.contains("H_p"));

  const auto obs = robust_lyap(std::string(R"("A": [["0","1"],["0","alpha"]], "C": [[1, 0]], )") + kMotorParams);
  INFO(obs.err);
  REQUIRE(obs.code == 0);
  const auto o = nlohmann::json::parse(obs.out);
  CHECK(o.at("proved") == true);
  CHECK(o.at("H_p").size() == 2);
  CHECK_FALSE(o.contains("k"));
}

TEST_CASE("synth robust-lyap: the motor-rig gains example, with constants and a text answer") {
  const std::string spec = std::string(R"("A": [["0","1"],["-beta*k1","alpha-beta*k2"]], "constants": {"k1": 2, "k2": 0.5}, )") +
                           kMotorParams;
  CHECK(robust_lyap(spec).code == 0);
  const auto text = run_sliver("synth robust-lyap " + write_scratch_file("{" + spec + "}"));
  CHECK(text.code == 0);
  CHECK_THAT(text.out, Catch::Contains("proved") && Catch::Contains("P ="));
  // k2 = 0.01: beta k2 - alpha < 0 at alpha = 4.5, beta = 30, an unstable vertex.
  const auto bad_gain = robust_lyap(std::string(R"("A": [["0","1"],["-beta*k1","alpha-beta*k2"]], "constants": {"k1": 2, "k2": 0.01}, )") +
                                    kMotorParams);
  CHECK(bad_gain.code == 20);
  CHECK(nlohmann::json::parse(bad_gain.out).at("proved") == false);
}

TEST_CASE("synth robust-lyap: a vertex that is not Hurwitz exits 20, never 0") {
  const auto r = robust_lyap(R"("A": [["-1", "0"], ["0", "a"]], "params": {"a": [-2, "0.5"]})");
  CHECK(r.code == 20);
  const auto j = nlohmann::json::parse(r.out);
  CHECK(j.at("proved") == false);
  CHECK(j.at("vertices") == 2);
  CHECK(j.contains("reason"));
}

TEST_CASE("synth robust-lyap: bad input exits 2 with one line naming the field") {
  const struct {
    const char* body;
    const char* field;
  } cases[] = {
      {R"("A": [["0","1"],["0","alpha*beta"]], "params": {"alpha": [0, 1], "beta": [1, 2]})", "A[1][1]"},
      {R"("A": [["0","1"],["0","alpha^2"]], "params": {"alpha": [0, 1]})", "A[1][1]"},
      {R"j("A": [["0","1"],["0","sin(alpha)"]], "params": {"alpha": [0, 1]})j", "A[1][1]"},
      {R"("A": [["0","1","2"],["0","1","2"]])", "A: must be square"},
      {R"("A": [["alpha"]], "params": {"alpha": [2, 1]})", "'alpha'"},
      {R"("A": [["-1"]], "P": [[1]])", "unknown key 'P'"},
      {R"("A": [["1/0"]])", "A[0][0]"},
      {R"("A": [["-1"]], "B": [1], "C": [[1]])", "B and C"},
      {R"("A": [["-1", 0], [0, -1]], "B": [1, 2, 3])", "B: must have 2 rows"},
      {R"("A": [["-1", 0], [0, -1]], "Q": [[1, 2], [0, 1]])", "Q"},
      {R"("A": [["-1", "x"], [0, -1]])", "A[0][1]"},
      {R"("B": [1])", "\"A\""},
      {R"("A": [[]])", "A: row 0 is empty"},
      {R"("A": [["-pi"]], "params": {"pi": [0, 1]})", "params: 'pi' is a reserved name"},
      {R"("A": [["-1"]], "constants": {"sin": 2})", "constants: 'sin' is a reserved name"},
  };
  for (const auto& c : cases) {
    const auto r = robust_lyap(c.body);
    INFO(c.body << " -> " << r.err);
    CHECK(r.code == 2);
    CHECK(sliver_test::is_one_line(r.err));
    CHECK_THAT(r.err, Catch::Contains(c.field));
    CHECK(r.out.empty());
  }
}

TEST_CASE("robust_lyapunov: the same answer when called in upward rounding mode") {
  RobustLyapunovProblem problem;
  problem.a = affine_vertices(parsed({{"0", "1"}, {"0", "alpha"}}), motor_box(), "A");
  problem.b = affine_vertices(parsed({{"0"}, {"beta"}}), motor_box(), "B");
  const RobustLyapunovResult nearest = robust_lyapunov(problem);
  RobustLyapunovResult upward;
  {
    UpwardRounding up;
    upward = robust_lyapunov(problem);
  }
  REQUIRE(nearest.proved);
  REQUIRE(upward.proved);
  CHECK(upward.p == nearest.p);
  CHECK(upward.gain == nearest.gain);
  CHECK(upward.margin == nearest.margin);
}
