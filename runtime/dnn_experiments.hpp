// The two DNN-observer experiments of paper 001 as data: plant, reference model, sliding direction,
// the open-loop training record, the observer design options and the super-twisting gains.
//  * Furuta pendulum: only θ̇ measured, A = A_lin − ε I (A_lin the linearisation at the hanging
//    equilibrium, ε = 1 makes its integrator mode Hurwitz), the reference is the same pendulum driven
//    by u*(t) = 2 sin(1.5 t) V, S = (θ̂ − θ*) + (θ̂̇ − θ̇*), u = −(5 ∫ sign S + 2 |S|^{1/2} sign S).
//  * Ozonation: y = x1, the reference is the same reactor with k*_c1 = 1123, k*_c2 = 1878 and
//    Q*_max(t) = Q_max (1 + 0.5 sin(2π t / 300)) fed C*_gas; S = x̂1 − x1*; A the reactor's
//    linearisation at the training record's mean state, σ and φ one bias neuron each.
//    States are scaled (x = D z, D = diag of typical magnitudes) inside the DNN so that the sigmoids
//    see numbers of order one; the observer runs on z.
// Every number is documented in docs/runtime.md.
#pragma once

#include <memory>
#include <string>
#include <nlohmann/json.hpp>

#include "runtime/dnn_design.hpp"
#include "runtime/law_hosm_neuro.hpp"
#include "runtime/plant_dnn.hpp"

namespace sliver::runtime {

enum class DnnPlantKind { furuta, ozonation };

struct DnnExperiment {
  DnnPlantKind kind;
  std::unique_ptr<Plant> plant;
  std::shared_ptr<const ReferenceTrajectory> reference;
  Eigen::VectorXd c;
  TrainingRecord record;
  DnnDesignOptions design;
  HosmNeuroParams law;
  double learning_k1 = 1e-5, learning_k2 = 1e-5;  // k_{j,0}
  Eigen::VectorXd xhat0;
};

// The experiment for `horizon` seconds (the reference is integrated that far).
DnnExperiment furuta_experiment(double horizon);
DnnExperiment ozonation_experiment(double horizon);

// The law "hosm-neuro" for the experiment: trains the weights, decides the Riccati conditions and
// builds the observer and the super-twisting law. Law JSON keys (all optional): "W", "lambda", "k",
// "k1", "k2", "training" ("least-squares" or "ism"). Throws std::invalid_argument (bad key or value,
// failed hypothesis of Theorem 1).
struct DnnLoop {
  std::shared_ptr<const DnnDesign> design;
  std::unique_ptr<HosmNeuroLaw> law;
};
DnnLoop build_dnn_loop(const DnnExperiment& experiment, const nlohmann::json& law_json);

// furuta_experiment or ozonation_experiment by plant name (ScenarioError for another plant).
DnnExperiment dnn_experiment(const std::string& plant, double horizon);
// The scenario law "hosm-neuro" on plant "furuta" or "ozonation" (ScenarioError for bad input).
std::unique_ptr<Controller> build_hosm_neuro_law(const std::string& plant, double horizon,
                                                 const nlohmann::json& law_json);

// The Ackermann gain K1 placing the eigenvalues of A − K1 C at `poles` (real, distinct or not).
Eigen::VectorXd place_observer(const Eigen::MatrixXd& A, const Eigen::RowVectorXd& C, const Eigen::VectorXd& poles);

}  // namespace sliver::runtime
