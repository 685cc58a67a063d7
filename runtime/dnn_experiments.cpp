#include "runtime/dnn_experiments.hpp"

#include <cmath>
#include <numbers>
#include <set>
#include <stdexcept>

#include "numerics/json_input.hpp"
#include "runtime/scenario.hpp"

namespace sliver::runtime {
namespace {

using nlohmann::json;

// Ozonation scaled units: x1 and u in 0.1 mmol/l, x2 in µmol, x3 and x4 in 10 µmol/l.
const Eigen::Vector4d kOzoneScale(1e-4, 1e-6, 1e-5, 1e-5);
constexpr double kOzoneInputScale = 1e-4;

Eigen::VectorXd furuta_rhs(const plants::FurutaParams& p, const Eigen::VectorXd& x, double u) {
  const auto d = plants::furuta_drift(p, {x(0), x(1), x(2), x(3)}, u);
  return Eigen::Vector4d(d[0], d[1], d[2], d[3]);
}

Eigen::VectorXd ozone_rhs(const plants::OzonationParams& p, const Eigen::VectorXd& z, double v, double q_max) {
  const auto d = plants::ozonation_drift(
      p, {z(0) * kOzoneScale(0), z(1) * kOzoneScale(1), z(2) * kOzoneScale(2), z(3) * kOzoneScale(3)},
      v * kOzoneInputScale, q_max);
  return Eigen::Vector4d(d[0] / kOzoneScale(0), d[1] / kOzoneScale(1), d[2] / kOzoneScale(2), d[3] / kOzoneScale(3));
}

// Open-loop record: RK4 with the input held over each step.
template <class F, class U>
TrainingRecord record_open_loop(const F& rhs, const U& input, Eigen::VectorXd x, double dt, double horizon) {
  TrainingRecord r;
  r.dt = dt;
  const auto n = static_cast<std::size_t>(std::round(horizon / dt)) + 1;
  for (std::size_t k = 0; k < n; ++k) {
    const double u = input(static_cast<double>(k) * dt);
    r.x.push_back(x);
    r.u.push_back(u);
    const Eigen::VectorXd k1 = rhs(x, u), k2 = rhs(x + dt / 2 * k1, u), k3 = rhs(x + dt / 2 * k2, u),
                          k4 = rhs(x + dt * k3, u);
    x += dt / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
  }
  return r;
}

Eigen::MatrixXd sigmoid_rows(std::initializer_list<std::initializer_list<double>> rows) {
  Eigen::MatrixXd c(static_cast<Eigen::Index>(rows.size()), static_cast<Eigen::Index>(rows.begin()->size()));
  Eigen::Index i = 0;
  for (const auto& r : rows) {
    Eigen::Index j = 0;
    for (double v : r) c(i, j++) = v;
    ++i;
  }
  return c;
}

// The weights Λ of (17) shared by both experiments (docs/runtime.md: why each is large or small).
void common_weights(DnnDesignOptions& o) {
  o.least_squares.ridge = 1e-2;
  o.ism.ridge = 1e-2;
  o.lambda_f = 1e8;
  o.lambda_xi1 = 1e8;
  o.lambda_xi2 = 1e12;
  o.lambda_K1 = 1.0;
  o.lambda_K2 = 1e4;
  o.lambda_sigma = 1.0;
  o.lambda_phi = 1e6;
  // Λ1, Λ2 enter (17) only as δ²Λ_j⁻¹ (1e-4 here, negligible beside Q0) but the learning law's
  // W̃ feedback as Λ_j N_δ P1 with ‖N_δ‖ = 1/δ: Λ_j = 1e4 made it so stiff that the explicit Euler
  // step overshot, the adaptive step sizes collapsed to 0 in the first milliseconds and froze a
  // biased W (docs/runtime.md).
  o.lambda_1 = 1.0;
  o.lambda_2 = 1.0;
}

}  // namespace

Eigen::VectorXd place_observer(const Eigen::MatrixXd& A, const Eigen::RowVectorXd& C, const Eigen::VectorXd& poles) {
  const Eigen::Index n = A.rows();
  if (A.cols() != n || C.size() != n || poles.size() != n)
    throw std::invalid_argument("place_observer: sizes of A, C and the poles differ");
  // Dual of Ackermann's formula: K1ᵀ = e_nᵀ O⁻ᵀ... written as K1 = p(A) O⁻¹ e_n, O the observability matrix.
  Eigen::MatrixXd O(n, n);
  Eigen::RowVectorXd row = C;
  for (Eigen::Index i = 0; i < n; ++i) {
    O.row(i) = row;
    row = row * A;
  }
  Eigen::MatrixXd pA = Eigen::MatrixXd::Identity(n, n);
  for (Eigen::Index i = 0; i < n; ++i) pA = pA * (A - poles(i) * Eigen::MatrixXd::Identity(n, n));
  Eigen::VectorXd en = Eigen::VectorXd::Zero(n);
  en(n - 1) = 1.0;
  return pA * O.fullPivLu().solve(en);
}

DnnExperiment furuta_experiment(double horizon) {
  DnnExperiment e;
  e.kind = DnnPlantKind::furuta;
  const plants::FurutaParams p;
  auto rhs = [p](const Eigen::VectorXd& x, double u) { return furuta_rhs(p, x, u); };
  // Linearisation at the hanging equilibrium by central differences.
  Eigen::MatrixXd A_lin(4, 4);
  for (int j = 0; j < 4; ++j) {
    Eigen::VectorXd d = Eigen::VectorXd::Zero(4);
    d(j) = 1e-6;
    A_lin.col(j) = (rhs(d, 0.0) - rhs(-d, 0.0)) / 2e-6;
  }
  e.c = Eigen::Vector4d(0.0, 0.0, 1.0, 1.0);
  e.reference = std::make_shared<ReferenceTrajectory>(
      [rhs](double t, const Eigen::VectorXd& x) { return rhs(x, 1.0 * std::sin(1.5 * t)); },
      Eigen::VectorXd::Zero(4), 1e-3, horizon + 1.0);
  e.plant = std::make_unique<FurutaPlant>(p, std::vector<double>{0.2, 0.0, 0.0, 0.0}, 10.0, e.reference, e.c);
  e.record = record_open_loop(
      rhs, [](double t) { return 1.2 * std::sin(1.3 * t) + 0.8 * std::sin(3.7 * t) + 0.5 * std::sin(9.1 * t); },
      Eigen::Vector4d(0.3, 0.0, 0.0, 0.0), 1e-3, 30.0);
  // θ is cyclic (no dynamics depend on it) and not observable from θ̇: the DNN observes
  // z = [α, α̇, θ̇] and θ̂ integrates θ̂̇ from θ(0) = 0 (docs/runtime.md).
  const std::vector<int> keep = {0, 1, 3};
  for (auto& x : e.record.x) x = Eigen::Vector3d(x(0), x(1), x(3));
  Eigen::MatrixXd A3(3, 3);
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) A3(i, j) = A_lin(keep[static_cast<std::size_t>(i)], keep[static_cast<std::size_t>(j)]);
  DnnDesignOptions& o = e.design;
  o.structure.A = A3;
  o.structure.sigma = SigmoidLayer::uniform(2.0, 1.0, sigmoid_rows({{0, 0, 0}, {1, 0, 0}, {2, 0, 0}, {0, 0.1, 0}, {0, 0, 0.2}}));
  o.structure.phi = SigmoidLayer::uniform(2.0, 1.0, sigmoid_rows({{0, 0, 0}, {2, 0, 0}, {-2, 0, 0}}));
  o.C = Eigen::RowVector3d(0, 0, 1);
  o.K1 = 2.0 * o.C.transpose();
  e.law.map = {0, 1, -1, 2};
  e.law.integrate_from = 2;
  common_weights(o);
  // The smallest Λf and largest Q0 of a coarse search (factors of 100) with both conditions proved:
  // the bound χ/α_Q grows with Λf and shrinks with Q0.
  o.lambda_f = 1e2;
  o.q0 = 0.1;
  o.k = 0.05;
  o.delta = 0.01;
  e.law.c = e.c;
  e.law.W = 5.0;
  e.law.lambda = 2.0;
  e.law.u_lo = -10.0;
  e.law.u_hi = 10.0;
  e.law.band = 0.05;
  e.xhat0 = Eigen::VectorXd::Zero(3);
  return e;
}

DnnExperiment ozonation_experiment(double horizon) {
  DnnExperiment e;
  e.kind = DnnPlantKind::ozonation;
  const plants::OzonationParams p;
  const plants::OzonationParams pr = plants::ozonation_reference_params();
  e.c = Eigen::Vector4d(1.0, 0.0, 0.0, 0.0);
  const double w = 2 * std::numbers::pi / 300.0;
  e.reference = std::make_shared<ReferenceTrajectory>(
      [pr, w](double t, const Eigen::VectorXd& z) {
        return ozone_rhs(pr, z, 1.0, pr.q_max * (1.0 + 0.5 * std::sin(w * t)));
      },
      Eigen::Vector4d(0.0, 0.0, 1.0, 1.0), 0.01, horizon + 1.0);
  e.plant = std::make_unique<OzonationPlant>(p, kOzoneScale, kOzoneInputScale, std::vector<double>{0.0, 0.0, 1.0, 0.8},
                                             5.0, e.reference, e.c);
  auto rhs = [p](const Eigen::VectorXd& z, double v) { return ozone_rhs(p, z, v, p.q_max); };
  const double two_pi = 2 * std::numbers::pi;
  e.record = record_open_loop(
      rhs, [two_pi](double t) { return 1.0 + 0.5 * std::sin(two_pi * t / 50) + 0.3 * std::sin(two_pi * t / 13); },
      Eigen::Vector4d(0.0, 0.0, 1.0, 1.0), 0.01, 600.0);
  DnnDesignOptions& o = e.design;
  // A = the reactor's linearisation at the mean state of the training record (z ≈ (0.97, 2.76, 0.49,
  // 0.31), v = 1): Hurwitz (−0.05, −0.030, −0.0058, −0.0028 1/s), observable from y = x1, and the
  // point about which the record's bilinear kinetics deviate least on average, so the trained bias
  // neurons leave the smallest mean residual r (the linearisation at the consumed state z = (1, 4, 0, 0)
  // left r̄ 16 to 55 times larger in x2..x4 and the x3, x4 errors 2.4 to 3.2 times larger, with the
  // same ridge and frozen weights; docs/runtime.md).
  Eigen::Vector4d z_op = Eigen::Vector4d::Zero();
  for (const auto& x : e.record.x) z_op += x;
  z_op /= static_cast<double>(e.record.x.size());
  Eigen::MatrixXd A_lin(4, 4);
  for (int j = 0; j < 4; ++j) {
    Eigen::VectorXd a = z_op, b = z_op;
    a(j) += 1e-6;
    b(j) -= 1e-6;
    A_lin.col(j) = (rhs(a, 1.0) - rhs(b, 1.0)) / 2e-6;
  }
  o.structure.A = A_lin;
  // One bias neuron in each layer: the slow modes leave (17) little room for the Lipschitz term
  // λmax(Λσ) l_σ of state-dependent neurons (with them a condition was refuted at ω = 0, or, where
  // both were proved, the estimates got no better), so W1* σ is a trained offset and W2* φ u the
  // trained input gain.
  o.structure.sigma = SigmoidLayer::uniform(2.0, 1.0, sigmoid_rows({{0, 0, 0, 0}}));
  o.structure.phi = SigmoidLayer::uniform(2.0, 1.0, sigmoid_rows({{0, 0, 0, 0}}));
  o.C = Eigen::RowVector4d(1, 0, 0, 0);
  o.K1 = Eigen::Vector4d(0.01, 0.0, 0.0, 0.0);
  common_weights(o);
  // A coarse search (factors of 10) with both conditions proved: a large Λσ (R1's W1* Λσ⁻¹ W1*ᵀ; l_σ = 0
  // leaves Q free of it), a large Λ_K1 with a small K1 (Q1's Λ_K1⁻¹ against R2's K1 Λ_K1 K1ᵀ), Λf
  // large enough for the slow modes of this A (Λf = 100 with Q0 = 1e-4 was refuted at ω = 0) and the largest Q0 that
  // keeps them proved (the bound shrinks with Q0 and grows with Λf). Ridge 1e-4: the bias weights
  // need no shrinking (ridge 0.1 left a mean residual 0.0014 in the measured row, ten times what x3
  // adds to dx1/dt over the run's second half).
  o.least_squares.ridge = 1e-4;
  o.ism.ridge = 1e-4;
  o.lambda_f = 1e4;
  o.lambda_K1 = 1e4;
  o.lambda_sigma = 1e3;
  o.q0 = 1e-5;
  o.k = 0.01;
  o.delta = 0.01;
  e.law.c = e.c;
  e.law.W = 0.5;
  e.law.lambda = 0.3;
  e.law.u_lo = 0.0;
  e.law.u_hi = 5.0;
  e.law.band = 0.01;
  e.xhat0 = Eigen::Vector4d(0.0, 0.0, 1.0, 1.0);
  // Learning steps k_{j,0} = 0.01 (1e-5 leaves W at W*): the learning law absorbs part of the residual
  // left in the x4 row (x4's RMS error 0.049 -> 0.028, x3's 0.022 -> 0.017, x2's 0.062 -> 0.15); 0.1
  // and above make x4 worse again (docs/runtime.md).
  e.learning_k1 = 1e-2;
  e.learning_k2 = 1e-2;
  return e;
}

DnnLoop build_dnn_loop(const DnnExperiment& e, const json& law_json) {
  const json lj = law_json.is_object() ? law_json : json::object();
  require_known_keys(lj, {"name", "W", "lambda", "k", "k1", "k2", "training"}, "law \"hosm-neuro\"");
  auto number = [&](const char* key, double fallback) {
    if (!lj.contains(key)) return fallback;
    if (!lj.at(key).is_number() || !std::isfinite(lj.at(key).get<double>()) || lj.at(key).get<double>() < 0)
      throw std::invalid_argument(std::string("law \"hosm-neuro\": \"") + key + "\" must be a number ≥ 0");
    return lj.at(key).get<double>();
  };
  DnnDesignOptions o = e.design;
  o.k = number("k", o.k);
  if (lj.contains("training")) {
    const json& t = lj.at("training");
    if (t == "least-squares")
      o.training = DnnTraining::least_squares;
    else if (t == "ism")
      o.training = DnnTraining::integral_sliding_mode;
    else
      throw std::invalid_argument("law \"hosm-neuro\": \"training\" must be \"least-squares\" or \"ism\"");
  }
  HosmNeuroParams lp = e.law;
  lp.W = number("W", lp.W);
  lp.lambda = number("lambda", lp.lambda);
  DnnLoop loop;
  auto design = std::make_shared<DnnDesign>(design_dnn_observer(o, e.record));
  DnnObserverParams op = observer_params(*design, o);
  op.x0 = e.xhat0;
  op.k1 = number("k1", e.learning_k1);
  op.k2 = number("k2", e.learning_k2);
  op.k1_min = 0.1 * op.k1;
  op.k2_min = 0.1 * op.k2;
  loop.law = std::make_unique<HosmNeuroLaw>(DnnObserver(op), e.reference, lp);
  loop.law->set_design(design);
  loop.design = std::move(design);
  return loop;
}

DnnExperiment dnn_experiment(const std::string& plant, double horizon) {
  if (plant == "furuta") return furuta_experiment(horizon);
  if (plant == "ozonation") return ozonation_experiment(horizon);
  throw ScenarioError("law \"hosm-neuro\" needs plant \"furuta\" or \"ozonation\"");
}

std::unique_ptr<Controller> build_hosm_neuro_law(const std::string& plant, double horizon, const json& law_json) {
  const DnnExperiment e = dnn_experiment(plant, horizon);
  try {
    return std::move(build_dnn_loop(e, law_json).law);
  } catch (const std::invalid_argument& ex) {
    throw ScenarioError(ex.what());
  }
}

}  // namespace sliver::runtime
