// Gain tuning: the NLopt / Ipopt box search on problems with known optima, and the certified tuner
// (every candidate labelled proved is proved again independently; closed-form optimum of the Itô
// example; determinism; bad input).
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <random>

#include "numerics/mpfr_scalar.hpp"
#include "numerics/rounding.hpp"
#include "synthesis/box_search.hpp"
#include "synthesis/certified_tuning.hpp"
#include "verify/branch_and_bound.hpp"

using namespace sliver;
using synthesis::BoxNlp;
using synthesis::BoxSearchOptions;
using synthesis::GlobalMethod;
using synthesis::LocalMethod;

namespace {

// min (x - 1)^2 + (y - 2)^2 subject to x + y <= 2 over [-5, 5]^2: optimum (0.5, 1.5), value 0.5.
BoxNlp constrained_quadratic() {
  BoxNlp nlp;
  nlp.lower = Eigen::Vector2d(-5, -5);
  nlp.upper = Eigen::Vector2d(5, 5);
  nlp.has_derivatives = true;
  nlp.objective = [](const Eigen::VectorXd& k, Eigen::VectorXd* g) {
    if (g != nullptr) *g = Eigen::Vector2d(2 * (k[0] - 1), 2 * (k[1] - 2));
    return (k[0] - 1) * (k[0] - 1) + (k[1] - 2) * (k[1] - 2);
  };
  nlp.num_constraints = 1;
  nlp.constraints = [](const Eigen::VectorXd& k, Eigen::VectorXd& c, Eigen::MatrixXd* jac) {
    c.resize(1);
    c[0] = k[0] + k[1] - 2;
    if (jac != nullptr) {
      jac->resize(1, 2);
      (*jac) << 1, 1;
    }
  };
  return nlp;
}

// dx = -a x dt + p x dw, |p| <= 1.2, V = x^2/2: proved iff a > 0.72 (p^2/2 at the edge).
verify::ItoProblem ito_gain_problem() {
  UpwardRounding up;
  verify::ItoProblem p;
  p.states = {{"x", Interval(-10.0, 10.0), Interval(-10.0, 10.0)}};
  p.exclude = {{Interval(-0.01, 0.01), Interval(-0.01, 0.01)}};
  p.params = {{"p", Interval(-1.2, 1.2), Interval(-1.2, 1.2)}, {"a", Interval(0.0, 3.0), Interval(0.0, 3.0)}};
  p.drift = {"-a*x"};
  p.diffusion = {{"p*x"}};
  p.lyapunov = "0.5*x^2";
  return p;
}

// Paper 000's rig under u = -(k1 x1 + k2 x2) for all alpha in [-1.5, 4.5], beta in [30, 90].
verify::ItoProblem motor_gain_problem() {
  UpwardRounding up;
  verify::ItoProblem p;
  p.states = {{"x1", Interval(-1.0, 1.0), Interval(-1.0, 1.0)}, {"x2", Interval(-2.0, 2.0), Interval(-2.0, 2.0)}};
  p.exclude = {{Interval(-0.05, 0.05), Interval(-0.05, 0.05)}, {Interval(-0.05, 0.05), Interval(-0.05, 0.05)}};
  p.params = {{"alpha", Interval(-1.5, 4.5), Interval(-1.5, 4.5)},
              {"beta", Interval(30.0, 90.0), Interval(30.0, 90.0)},
              {"k1", Interval(0.0, 3.0), Interval(0.0, 3.0)},
              {"k2", Interval(0.0, 3.0), Interval(0.0, 3.0)}};
  p.drift = {"x2", "alpha*x2 - beta*(k1*x1 + k2*x2)"};
  p.lyapunov_matrix = {{"1.01372", "0.0125"}, {"0.0125", "0.013312"}};
  p.rates = {"0.005", "0.005"};
  return p;
}

verify::CertificateStatus recheck(verify::ItoProblem p, const std::vector<std::string>& gains, const Eigen::VectorXd& k) {
  for (std::size_t i = 0; i < gains.size(); ++i)
    for (auto& r : p.params)
      if (r.name == gains[i]) r.outer = r.inner = Interval(k[static_cast<Eigen::Index>(i)]);
  const auto condition = verify::compile_condition(p);
  verify::CertifyOptions o;
  o.min_width = p.min_width;
  o.quiet = true;
  return verify::certify_ito_condition(p, condition, o).status;
}

// Max of F over random region points at the gains k, in 256-bit MPFR (an independent check of a
// certificate: a proved condition must be negative at every point).
double sampled_max_mpfr(const verify::ItoProblem& p, const std::vector<std::string>& gains, const Eigen::VectorXd& k,
                        int points) {
  const auto condition = verify::compile_condition(p);
  const auto names = p.variable_names();
  std::mt19937_64 rng(42);
  MpfrPrecision precision(256);
  double worst = -INFINITY;
  for (int n = 0; n < points; ++n) {
    std::vector<MpfrFloat> in;
    bool inside_exclude = !p.exclude.empty();
    for (std::size_t v = 0; v < names.size(); ++v) {
      double x = 0;
      const auto gain = std::find(gains.begin(), gains.end(), names[v]);
      if (gain != gains.end()) {
        x = k[gain - gains.begin()];
      } else {
        const auto& r = p.variable(v);
        x = std::uniform_real_distribution<double>(r.inner.lower(), r.inner.upper())(rng);
        if (v < p.states.size() && !p.exclude.empty())
          inside_exclude = inside_exclude && x > p.exclude[v].outer.lower() && x < p.exclude[v].outer.upper();
      }
      in.emplace_back(x);
    }
    if (inside_exclude) continue;
    worst = std::max(worst, condition.value.evaluate(in)[0].convert_to<double>());
  }
  return worst;
}

}  // namespace

TEST_CASE("method names round-trip", "[tuning]") {
  for (const char* name : {"GN_ISRES", "GN_ESCH", "GN_CRS2_LM", "GN_DIRECT_L"})
    CHECK(synthesis::to_string(*synthesis::global_method_from_name(name)) == name);
  for (const char* name : {"auto", "ipopt", "LN_COBYLA", "LD_SLSQP", "none"})
    CHECK(synthesis::to_string(*synthesis::local_method_from_name(name)) == name);
  CHECK_FALSE(synthesis::global_method_from_name("GN_NOPE").has_value());
  CHECK_FALSE(synthesis::local_method_from_name("LN_NOPE").has_value());
}

TEST_CASE("global search and local refinement find a constrained optimum", "[tuning]") {
  const BoxNlp nlp = constrained_quadratic();
  for (GlobalMethod g : {GlobalMethod::isres, GlobalMethod::esch, GlobalMethod::crs2_lm, GlobalMethod::direct_l}) {
    BoxSearchOptions o;
    o.global = g;
    o.global_evaluations = 3000;
    const auto global = synthesis::global_search(nlp, o);
    INFO(synthesis::to_string(g));
    CHECK(global.evaluations <= 3000);
    CHECK(global.best.objective < 2.0);  // a coarse global answer; the local step makes it exact
    CHECK(global.most_feasible.deepest <= global.best.deepest);
    for (LocalMethod l : {LocalMethod::ipopt, LocalMethod::cobyla, LocalMethod::slsqp}) {
      o.local = l;
      int evaluations = 0;
      const auto p = synthesis::local_refine(nlp, global.best.k, o, evaluations);
      INFO(synthesis::to_string(l));
      CHECK(p.violation <= 1e-8);
      CHECK(p.k[0] == Approx(0.5).margin(1e-5));
      CHECK(p.k[1] == Approx(1.5).margin(1e-5));
      CHECK(evaluations > 0);
    }
  }
}

TEST_CASE("the global search is deterministic for a seed", "[tuning]") {
  const BoxNlp nlp = constrained_quadratic();
  for (GlobalMethod g : {GlobalMethod::isres, GlobalMethod::esch, GlobalMethod::crs2_lm}) {
    BoxSearchOptions o;
    o.global = g;
    o.global_evaluations = 500;
    o.seed = 7;
    const auto a = synthesis::global_search(nlp, o);
    const auto b = synthesis::global_search(nlp, o);
    CHECK(a.best.k == b.best.k);
    CHECK(a.best.objective == b.best.objective);
  }
}

TEST_CASE("derivative-based local methods refuse a problem without derivatives", "[tuning]") {
  BoxNlp nlp = constrained_quadratic();
  nlp.has_derivatives = false;
  BoxSearchOptions o;
  int evaluations = 0;
  for (LocalMethod l : {LocalMethod::ipopt, LocalMethod::slsqp}) {
    o.local = l;
    CHECK_THROWS_AS(synthesis::local_refine(nlp, Eigen::Vector2d(0, 0), o, evaluations), std::invalid_argument);
  }
  o.local = LocalMethod::automatic;  // falls back to COBYLA
  const auto p = synthesis::local_refine(nlp, Eigen::Vector2d(0, 0), o, evaluations);
  CHECK(p.k[0] == Approx(0.5).margin(1e-4));
}

TEST_CASE("certified tuning of the Itô example reaches the closed-form threshold", "[tuning]") {
  const verify::ItoProblem problem = ito_gain_problem();
  synthesis::TuningObjective objective;
  objective.amplitude = "a*x";
  synthesis::TuningOptions options;
  const auto r = synthesis::tune_certified_gains(problem, {{"a", 0.0, 3.0}}, objective, options);
  REQUIRE(r.best_certified.has_value());
  const auto& best = r.candidates[*r.best_certified];
  const double a = best.gains[0];
  CHECK(a > 0.72);
  CHECK(a < 0.7201);
  CHECK(best.objective >= 10 * a);          // a rigorous upper bound of sup |a x| = 10 a
  CHECK(best.objective <= 10 * a * (1 + 1e-8));
  CHECK(recheck(problem, {"a"}, best.gains) == verify::CertificateStatus::proved);
  CHECK(sampled_max_mpfr(problem, {"a"}, best.gains, 5000) < 0);
  // Below the threshold the verifier must refute.
  CHECK(recheck(problem, {"a"}, Eigen::VectorXd::Constant(1, 0.719)) == verify::CertificateStatus::refuted);
  CHECK(r.local == LocalMethod::ipopt);
}

TEST_CASE("certified tuning of the motor rig: every proved candidate re-proves", "[tuning]") {
  const verify::ItoProblem problem = motor_gain_problem();
  synthesis::TuningObjective objective;
  objective.amplitude = "k1*x1 + k2*x2";
  synthesis::TuningOptions options;
  const auto r = synthesis::tune_certified_gains(problem, {{"k1", 0.0, 3.0}, {"k2", 0.0, 3.0}}, objective, options);
  REQUIRE(r.best_certified.has_value());
  std::size_t proved = 0;
  for (const auto& c : r.candidates) {
    CHECK(c.gains.minCoeff() >= 0.0);
    CHECK(c.gains.maxCoeff() <= 3.0);
    CHECK(c.objective >= std::abs(c.gains[0]) + 2 * std::abs(c.gains[1]));  // sup over the state box
    if (c.status == verify::CertificateStatus::proved) {
      ++proved;
      CHECK(recheck(problem, {"k1", "k2"}, c.gains) == verify::CertificateStatus::proved);
    }
    if (c.status == verify::CertificateStatus::refuted) {
      REQUIRE(c.witness.has_value());
      // The witness, re-evaluated in 256-bit MPFR: F >= 0 there.
      MpfrPrecision precision(256);
      const auto condition = verify::compile_condition(problem);
      std::vector<MpfrFloat> in(c.witness->point.begin(), c.witness->point.end());
      CHECK(condition.value.evaluate(in)[0].convert_to<double>() >= -1e-60);
    }
  }
  CHECK(proved >= 1);
  const auto& best = r.candidates[*r.best_certified];
  CHECK(sampled_max_mpfr(problem, {"k1", "k2"}, best.gains, 20000) < 0);
  // The paving of builtin:motor-rig-gains certifies boxes up to k1 + 2 k2 = 2.91; the tuner gets below.
  CHECK(best.objective < 2.91);
  if (r.best_uncertified) CHECK(r.candidates[*r.best_uncertified].objective < best.objective);
}

TEST_CASE("certified tuning is deterministic and rejects bad input", "[tuning]") {
  const verify::ItoProblem problem = motor_gain_problem();
  synthesis::TuningObjective objective;
  objective.amplitude = "k1*x1 + k2*x2";
  synthesis::TuningOptions options;
  options.search.global_evaluations = 400;
  options.rounds = 3;
  const std::vector<synthesis::GainRange> gains = {{"k1", 0.0, 3.0}, {"k2", 0.0, 3.0}};
  const auto a = synthesis::tune_certified_gains(problem, gains, objective, options);
  const auto b = synthesis::tune_certified_gains(problem, gains, objective, options);
  REQUIRE(a.candidates.size() == b.candidates.size());
  for (std::size_t i = 0; i < a.candidates.size(); ++i) {
    CHECK(a.candidates[i].gains == b.candidates[i].gains);
    CHECK(a.candidates[i].status == b.candidates[i].status);
  }
  CHECK_THROWS_AS(synthesis::tune_certified_gains(problem, {{"k9", 0.0, 1.0}}, objective, options), std::invalid_argument);
  CHECK_THROWS_AS(synthesis::tune_certified_gains(problem, {{"k1", 2.0, 1.0}}, objective, options), std::invalid_argument);
  CHECK_THROWS_AS(synthesis::tune_certified_gains(problem, {{"k1", 0.0, INFINITY}}, objective, options),
                  std::invalid_argument);
  CHECK_THROWS_AS(synthesis::tune_certified_gains(problem, {}, objective, options), std::invalid_argument);
  objective.amplitude = "k1*nope";
  CHECK_THROWS_AS(synthesis::tune_certified_gains(problem, gains, objective, options), std::invalid_argument);
  synthesis::TuningObjective paving;
  paving.kind = synthesis::TuningObjectiveKind::certified_box;
  paving.paved = {"k1"};  // a gain cannot be paved
  CHECK_THROWS_AS(synthesis::tune_certified_gains(problem, gains, paving, options), std::invalid_argument);
}

TEST_CASE("black-box and certified-box objectives", "[tuning]") {
  const verify::ItoProblem problem = motor_gain_problem();
  const std::vector<synthesis::GainRange> gains = {{"k1", 0.2, 3.0}, {"k2", 0.2, 3.0}};
  synthesis::TuningOptions options;
  options.search.global_evaluations = 200;
  options.search.local_evaluations = 60;
  options.rounds = 3;
  // A smooth cost with its minimum at (1, 2) inside the certified region.
  synthesis::TuningObjective cost;
  cost.kind = synthesis::TuningObjectiveKind::black_box;
  cost.black_box = [](const Eigen::VectorXd& k) { return (k[0] - 1) * (k[0] - 1) + (k[1] - 2) * (k[1] - 2); };
  const auto r = synthesis::tune_certified_gains(problem, gains, cost, options);
  REQUIRE(r.best_certified.has_value());
  CHECK(r.local == LocalMethod::cobyla);
  const auto& best = r.candidates[*r.best_certified];
  CHECK(best.objective < 0.05);
  CHECK(recheck(problem, {"k1", "k2"}, best.gains) == verify::CertificateStatus::proved);

  synthesis::TuningObjective box;
  box.kind = synthesis::TuningObjectiveKind::certified_box;
  box.paved = {"alpha", "beta"};
  box.pave_tolerance = 1.5;
  options.search.global = GlobalMethod::direct_l;
  options.search.global_evaluations = 20;
  const auto q = synthesis::tune_certified_gains(problem, gains, box, options);
  REQUIRE_FALSE(q.candidates.empty());
  CHECK(q.local == LocalMethod::none);
  for (const auto& c : q.candidates) {
    CHECK(c.objective >= -1.0);
    CHECK(c.objective <= 0.0);
  }
  // The builtin box is small enough for some gains to certify all of it.
  REQUIRE(q.best_certified.has_value());
  CHECK(q.candidates[*q.best_certified].objective < -0.99);
}
