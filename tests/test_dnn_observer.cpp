// DNN observer of paper 001: one step of the learning law against hand-computed values, the observer
// exact on a plant that is itself the DNN with the nominal weights (frozen learning), least squares
// recovering the weights of such a plant, a failed hypothesis of Theorem 1 named, Theorem 1's bound from
// the enclosure of P1 above its float evaluation, the ozonation and
// Furuta right-hand sides against hand values, and the scenario law running on both plants.
#include <catch2/catch.hpp>

#include <cmath>
#include <stdexcept>

#include "plants/furuta_pendulum.hpp"
#include "plants/ozonation.hpp"
#include "runtime/dnn_design.hpp"
#include "runtime/dnn_experiments.hpp"
#include "runtime/dnn_observer.hpp"
#include "runtime/dnn_training.hpp"
#include "runtime/scenario.hpp"

using namespace sliver::runtime;
using Catch::Matchers::Contains;

namespace {

// n = 1, one σ neuron with c = 0 (σ ≡ 1), one φ neuron.
DnnObserverParams scalar_params() {
  DnnObserverParams p;
  p.nominal.A = Eigen::MatrixXd::Constant(1, 1, -1.0);
  p.nominal.sigma = SigmoidLayer::uniform(2.0, 1.0, Eigen::MatrixXd::Zero(1, 1));
  p.nominal.phi = SigmoidLayer::uniform(2.0, 1.0, Eigen::MatrixXd::Zero(1, 1));
  p.nominal.W1 = Eigen::MatrixXd::Constant(1, 1, 0.5);
  p.nominal.W2 = Eigen::MatrixXd::Constant(1, 1, 0.0);
  p.C = Eigen::RowVectorXd::Constant(1, 1.0);
  p.K1 = Eigen::VectorXd::Zero(1);
  p.k = 0.0;
  p.P1 = Eigen::MatrixXd::Constant(1, 1, 2.0);
  p.P2 = Eigen::MatrixXd::Constant(1, 1, 1.0);
  p.delta = 1.0;
  p.lambda_xi2 = 1.0;
  p.Lambda1 = Eigen::MatrixXd::Constant(1, 1, 1.0);
  p.Lambda2 = Eigen::MatrixXd::Constant(1, 1, 1.0);
  p.k1 = 0.1;
  p.k1_min = 0.05;
  p.k2 = 0.0;
  p.c = 1.0;
  p.eps0 = 0.0;
  p.x0 = Eigen::VectorXd::Constant(1, 0.5);
  p.substeps = 1;
  return p;
}

}  // namespace

TEST_CASE("dnn: one Euler step of the learning law matches the hand computation") {
  DnnObserverParams p = scalar_params();
  p.W1_initial = Eigen::MatrixXd::Constant(1, 1, 1.5);  // W̃1 = 1
  DnnObserver obs(p);
  obs.step(1.5, 0.0, 0.01);  // y = 1.5, x̂ = 0.5: e = 1; u = 0 leaves W2 alone
  // N_δ = 1/2, P1 N_δ = 1, M = (CᵀC/Λξ2 + Λ1) N_δ P1 = 2, σ = 1:
  // Ξ = P1 N_δ (e + M W̃ σ) σ + 2 P2 x̂ σ = 3 + 1 = 4,
  // dk = −2 k² |W̃ Ξ| / (W̃² + c k (k − k_min) + ε0) = −0.08 / 1.005,
  // dW = −k Ξ + dk / (2k) · W̃ = −0.4 − 0.4 / 1.005.
  const double dk = -0.08 / 1.005;
  const double dW = -0.4 + dk / 0.2;
  CHECK(obs.k1() == Approx(0.1 + 0.01 * dk).epsilon(1e-14));
  CHECK(obs.W1()(0, 0) == Approx(1.5 + 0.01 * dW).epsilon(1e-14));
  CHECK(obs.W2()(0, 0) == 0.0);
  // x̂ advances with the weights before the step: A x̂ + W1 σ = −0.5 + 1.5 = 1.
  CHECK(obs.estimate()(0) == Approx(0.51).epsilon(1e-14));
}

TEST_CASE("dnn: with frozen weights the observer is exact on a plant that is the DNN itself") {
  DnnObserverParams p;
  p.nominal.A = (Eigen::Matrix2d() << -1.0, 0.5, -0.3, -2.0).finished();
  p.nominal.sigma = SigmoidLayer::uniform(2.0, 1.0, (Eigen::MatrixXd(2, 2) << 1.0, 0.0, 0.5, -1.0).finished());
  p.nominal.phi = SigmoidLayer::uniform(1.0, 2.0, (Eigen::MatrixXd(1, 2) << 0.0, 1.0).finished());
  p.nominal.W1 = (Eigen::Matrix2d() << 0.3, -0.2, 0.1, 0.4).finished();
  p.nominal.W2 = (Eigen::MatrixXd(2, 1) << 0.0, 1.0).finished();
  p.C = Eigen::RowVector2d(1.0, 0.0);
  p.K1 = Eigen::Vector2d(3.0, 1.0);
  p.k = 0.5;
  p.P1 = Eigen::Matrix2d::Identity();
  p.P2 = Eigen::Matrix2d::Identity();
  p.Lambda1 = p.Lambda2 = Eigen::Matrix2d::Identity();
  p.x0 = Eigen::Vector2d(0.4, -0.2);
  p.substeps = 1;
  DnnObserver obs(p);  // k1 = k2 = 0: frozen weights
  Eigen::VectorXd x = p.x0;
  const double h = 1e-3;
  double moved = 0;
  for (int i = 0; i < 2000; ++i) {
    const double u = std::sin(3e-3 * i);
    obs.step(x(0), u, h);
    const Eigen::VectorXd dx = p.nominal.rhs(x, u);
    x += h * dx;
    moved = std::max(moved, (x - p.x0).norm());
    REQUIRE((obs.estimate() - x).norm() == 0.0);
  }
  CHECK(moved > 0.1);
  CHECK(obs.W1() == p.nominal.W1);

  // From a wrong start the output error term pulls x̂ onto x.
  p.x0 = Eigen::Vector2d(0.0, 0.0);
  DnnObserver late(p);
  Eigen::VectorXd z = Eigen::Vector2d(0.4, -0.2);
  for (int i = 0; i < 10000; ++i) {
    late.step(z(0), 0.0, h);
    z += h * p.nominal.rhs(z, 0.0);
  }
  CHECK((late.estimate() - z).norm() < 1e-3);
}

TEST_CASE("dnn: least squares and the ISM identifier recover the weights of a DNN plant") {
  DnnModel m;
  m.A = (Eigen::Matrix2d() << -1.0, 0.0, 0.0, -2.0).finished();
  m.sigma = SigmoidLayer::uniform(2.0, 1.0, (Eigen::MatrixXd(2, 2) << 1.0, 0.0, 0.0, 1.0).finished());
  m.phi = SigmoidLayer::uniform(2.0, 1.0, Eigen::MatrixXd::Zero(1, 2));
  m.W1 = (Eigen::Matrix2d() << 0.5, -0.3, 0.2, 0.7).finished();
  m.W2 = (Eigen::MatrixXd(2, 1) << 0.0, 1.5).finished();
  TrainingRecord r;
  r.dt = 1e-3;
  Eigen::VectorXd x = Eigen::Vector2d(0.5, -0.5);
  for (int k = 0; k <= 20000; ++k) {
    const double u = std::sin(1.7e-3 * k) + 0.5 * std::sin(4.1e-3 * k);
    r.x.push_back(x);
    r.u.push_back(u);
    const auto f = [&](const Eigen::VectorXd& v) { return m.rhs(v, u); };
    const Eigen::VectorXd k1 = f(x), k2 = f(x + r.dt / 2 * k1), k3 = f(x + r.dt / 2 * k2), k4 = f(x + r.dt * k3);
    x += r.dt / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
  }
  DnnModel ls = m;
  ls.W1.setZero();
  ls.W2.setZero();
  train_least_squares(ls, r, LeastSquaresTraining{0.05, 0.0});
  CHECK((ls.W1 - m.W1).cwiseAbs().maxCoeff() < 1e-4);
  CHECK((ls.W2 - m.W2).cwiseAbs().maxCoeff() < 1e-4);
  CHECK(model_residual_rms(ls, r).maxCoeff() < 1e-2);  // central differences of a held input
  DnnModel ism = m;
  ism.W1.setZero();
  ism.W2.setZero();
  IsmTraining io;
  io.ridge = 0.0;
  const double derivative_rms = train_integral_sliding_mode(ism, r, io);
  CHECK(derivative_rms < 0.1);
  CHECK((ism.W1 - m.W1).cwiseAbs().maxCoeff() < 0.1);
  CHECK((ism.W2 - m.W2).cwiseAbs().maxCoeff() < 0.1);
}

TEST_CASE("dnn: a failed hypothesis of Theorem 1 is named") {
  DnnExperiment e = furuta_experiment(1.0);
  e.design.lambda_sigma = -1.0;
  CHECK_THROWS_WITH(design_dnn_observer(e.design, e.record), Contains("Lambda_sigma"));
  e = furuta_experiment(1.0);
  e.design.delta = 0.0;
  CHECK_THROWS_WITH(design_dnn_observer(e.design, e.record), Contains("delta"));
  e = furuta_experiment(1.0);
  e.design.structure.A(0, 0) = 50.0;  // not Hurwitz
  CHECK_THROWS_WITH(design_dnn_observer(e.design, e.record), Contains("Hurwitz"));
}

TEST_CASE("dnn: ozonation right-hand side against hand values") {
  const sliver::plants::OzonationParams p;
  // x = [1e-4, 2e-6, 1e-5, 2e-5], u = 2e-4: r3 = 756·2e-6·1e-5 = 1.512e-8, r4 = 1534·2e-6·2e-5 =
  // 6.136e-8, K_sat (Q_max − x2) = 4e-8.
  const auto d = sliver::plants::ozonation_drift(p, {1e-4, 2e-6, 1e-5, 2e-5}, 2e-4);
  CHECK(d[0] == Approx((0.02 * 1e-4 - 4e-8 + 1.512e-8 + 6.136e-8) / 0.4).epsilon(1e-12));
  CHECK(d[1] == Approx(4e-8 - 1.512e-8 - 6.136e-8).epsilon(1e-12));
  CHECK(d[2] == Approx(-1.512e-8 / 0.6).epsilon(1e-12));
  CHECK(d[3] == Approx(-6.136e-8 / 0.6).epsilon(1e-12));
  const auto r = sliver::plants::ozonation_drift(sliver::plants::ozonation_reference_params(), {0, 2e-6, 1e-5, 0}, 0, 8e-6);
  CHECK(r[2] == Approx(-1123.0 * 2e-6 * 1e-5 / 0.6).epsilon(1e-12));
  CHECK(r[1] == Approx(0.02 * 6e-6 - 1123.0 * 2e-11).epsilon(1e-12));
}

TEST_CASE("dnn: Furuta pendulum right-hand side against hand values") {
  const sliver::plants::FurutaParams p;
  // At rest at the hanging equilibrium with 1 V: τ = k_m / R_m = 0.005 N·m; θ̈ = J τ / det,
  // α̈ = −m_p L_r l τ / det with J = m_p L_p²/3, det = (J_r + m_p L_r²) J − (m_p L_r l)².
  const auto d = sliver::plants::furuta_drift(p, {0, 0, 0, 0}, 1.0);
  CHECK(d[0] == 0.0);
  CHECK(d[2] == 0.0);
  CHECK(d[3] == Approx(18.372783782956176).epsilon(1e-12));
  CHECK(d[1] == Approx(-18.15914676222413).epsilon(1e-12));
  const auto g = sliver::plants::furuta_drift(p, {0.1, 0, 0, 0}, 0.0);
  CHECK(g[1] < 0);  // gravity restores the hanging pendulum
  CHECK(g[3] > 0);  // and the arm reacts through the coupling
}

TEST_CASE("dnn: scenario law hosm-neuro runs on both plants and rejects bad input") {
  for (const char* plant : {"furuta", "ozonation"}) {
    nlohmann::json j = {{"plant", plant}, {"law", {{"name", "hosm-neuro"}}}, {"Ts", 0.01}, {"horizon", 2.0}};
    Scenario sc = build_scenario(j);
    const SimResult r = simulate(*sc.plant, *sc.controller, {}, sc.options);
    CHECK_FALSE(r.diverged);
    CHECK(r.metrics.estimation.size() == 1);
  }
  nlohmann::json ism = {{"plant", "furuta"}, {"law", {{"name", "hosm-neuro"}, {"training", "ism"}}}, {"Ts", 0.01}, {"horizon", 1.0}};
  CHECK_NOTHROW(build_scenario(ism));
  nlohmann::json bad_training = {{"plant", "furuta"}, {"law", {{"name", "hosm-neuro"}, {"training", "x"}}}, {"Ts", 0.01}, {"horizon", 1.0}};
  CHECK_THROWS_WITH(build_scenario(bad_training), Contains("training"));
  nlohmann::json bad = {{"plant", "furuta"}, {"law", {{"name", "hosm-neuro"}, {"W", -1}}}, {"Ts", 0.01}, {"horizon", 1.0}};
  CHECK_THROWS_AS(build_scenario(bad), ScenarioError);
  nlohmann::json wrong = {{"plant", "motor-rig"}, {"law", {{"name", "hosm-neuro"}}}, {"Ts", 0.01}, {"horizon", 1.0}};
  CHECK_THROWS_WITH(build_scenario(wrong), Contains("furuta"));
}

TEST_CASE("dnn: Theorem 1's bound from the enclosure of P1 bounds the float evaluation from above") {
  const DnnExperiment e = furuta_experiment(1.0);
  const DnnDesign d = design_dnn_observer(e.design, e.record);
  REQUIRE(d.proved);
  DnnBoundInput in;
  in.f0 = 2.0;
  in.v0 = 0.5;
  const DnnBound b = theorem1_bound(d, e.design, in);
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(d.P1);
  const double lmin = es.eigenvalues().minCoeff(), lmax = es.eigenvalues().maxCoeff();
  CHECK(b.lambda_min <= lmin);
  CHECK(b.lambda_max >= lmax);
  CHECK(b.lambda_min > 0.99 * lmin);
  CHECK(b.lambda_max < 1.01 * lmax);
  // χ = f̃0 + k²‖C‖²/(λ_K2 λmin²) + 2 φ⁺ v0 (‖C‖ = 1, Υ = 0), α_Q = q0 / λmax, by hand in floats.
  const auto& o = e.design;
  const double chi = in.f0 + o.k * o.k / (o.lambda_K2 * lmin * lmin) + 2 * o.structure.phi.a.squaredNorm() * in.v0;
  const double ms = chi / (o.q0 / lmax);
  CHECK(b.chi >= chi);
  CHECK(b.chi < chi * (1 + 1e-6));
  CHECK(b.mean_square >= ms);
  CHECK(b.mean_square < 1.02 * ms);
  CHECK(b.mean_norm >= std::sqrt(ms));
  const Eigen::Vector3d delta(0.1, -0.2, 0.05);
  const double q = delta.dot(d.P1 * delta), qu = p1_norm_sq_upper(d, delta);
  CHECK(qu >= q);
  CHECK(qu < q * (1 + 1e-6));
  DnnDesign unproved = d;
  unproved.proved = false;
  CHECK(std::isnan(theorem1_bound(unproved, e.design, in).mean_square));
}

TEST_CASE("dnn: the ozonation design proves both conditions with a small modelling residual") {
  const DnnExperiment e = ozonation_experiment(1.0);
  const DnnDesign d = design_dnn_observer(e.design, e.record);
  CHECK(d.proved);
  // A linearised at the record's mean state with lightly regularised bias weights: the residual of
  // the measured row and of the contaminant rows on the record (scaled per s) is several times below
  // that of the linearisation at the consumed state with ridge 0.1 (0.0063, 0.0011, 0.0021).
  REQUIRE(d.residual_rms.size() == 4);
  CHECK(d.residual_rms(0) < 1e-3);
  CHECK(d.residual_rms(2) < 5e-4);
  CHECK(d.residual_rms(3) < 1e-3);
  // The record's mean state has contaminants left, so the linearisation couples x2 to their rows.
  CHECK(e.design.structure.A(2, 1) < 0);
  CHECK(e.design.structure.A(3, 1) < 0);
}
