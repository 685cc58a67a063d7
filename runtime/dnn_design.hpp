// The design of the DNN observer of paper 001 from a record of the plant: nominal weights W1*, W2*
// (dnn_training.hpp), the observer data of Theorem 1 (every Λ a positive multiple of I), the two
// Riccati conditions (17) decided by the verified solver (synthesis/riccati.hpp: hypotheses checked
// by dnn_riccati_data, which throws std::invalid_argument naming a failed one), and Theorem 1's
// bound on the averaged estimation error.
//
// Bound (reading of (18)–(19), docs/runtime.md): with α_Q = λmin(P1^{-1/2} Q0 P1^{-1/2}) and
//   χ = f̃0 + Υ1 + 4 Υ2 + 2 √(λmax(Λξ2) Υ2 / k) + k² C P1⁻¹ Λ_K2⁻¹ P1⁻¹ Cᵀ + 2 φ⁺ v0,
// the mean over time of ‖Δ‖²_{P1} (Δ = x − x̂) is at most χ / α_Q, and by Jensen the mean of
// ‖Δ‖_{P1} at most √(χ / α_Q) (the sign term's −2k|CΔ| ≤ 0 is dropped: α̃ = 0). f̃0 bounds
// ‖f − f0‖²_{Λf} (f̃1 = f̃2 = 0 here), v0 bounds u² (v1 = 0), Υ1, Υ2 the disturbance powers.
// Evaluated in interval arithmetic from the verified enclosure of P1 (eigenvalue bounds of the
// enclosure, every operation rounded outward): the result is an upper bound for every P1 in it.
#pragma once

#include <Eigen/Dense>
#include <string>

#include "runtime/dnn_observer.hpp"
#include "runtime/dnn_training.hpp"
#include "synthesis/dnn_observer.hpp"
#include "synthesis/riccati.hpp"

namespace sliver::runtime {

enum class DnnTraining { least_squares, integral_sliding_mode };

struct DnnDesignOptions {
  DnnModel structure;          // A, σ, φ (its W1, W2 are replaced by the trained weights)
  Eigen::RowVectorXd C;
  Eigen::VectorXd K1;
  double k = 0.1;              // K2 = k P1⁻¹ Cᵀ
  double delta = 0.1;          // δ
  // Λ = value · I for each weight of (17) (Λσ, Λφ of the layers' sizes, the others n × n or 1 × 1).
  double lambda_sigma = 1, lambda_phi = 1, lambda_f = 1, lambda_xi1 = 1e6, lambda_xi2 = 1e6;
  double lambda_1 = 1, lambda_2 = 1, lambda_fbar = 1, lambda_ftilde = 1, lambda_K1 = 1, lambda_K2 = 1;
  double lambda_u = 1, q0 = 1;
  DnnTraining training = DnnTraining::least_squares;
  LeastSquaresTraining least_squares;
  IsmTraining ism;
};

struct DnnDesign {
  DnnModel nominal;            // A, σ, φ, W1*, W2*
  DnnObserverData data;        // the data of Theorem 1 (interval point matrices)
  DnnRiccatiResult riccati[2];
  bool proved = false;         // both P_j ≻ 0 proved
  Eigen::MatrixXd P1, P2;      // the float solutions (identity when not proved)
  double ism_derivative_rms = 0;  // ISM training only: RMS of v_av − dx/dt
  Eigen::VectorXd residual_rms;   // of the trained model on the record
  double l_sigma = 0, phi_plus = 0;
};

// Throws std::invalid_argument for malformed data or a failed hypothesis of Theorem 1.
DnnDesign design_dnn_observer(const DnnDesignOptions& options, const TrainingRecord& record);

// Lipschitz constant l of ‖σ(x) − σ(y)‖² ≤ l ‖x − y‖² (Σ_i (a_i ‖c_i‖ / 4)²) and the bound
// ‖σ‖² ≤ Σ a_i² of a sigmoid layer.
double sigmoid_lipschitz(const SigmoidLayer& s);
double sigmoid_bound(const SigmoidLayer& s);

struct DnnBoundInput {
  double f0 = 0;      // f̃0
  double v0 = 0;      // v0 (sup u²)
  double upsilon1 = 0, upsilon2 = 0;
};
// Upper bounds (lower for α_Q and λmin) proved from the enclosure of P1; every field NaN when the
// design is not proved or P1's eigenvalue bounds cannot be established.
struct DnnBound {
  double chi = 0;          // upper bound of χ
  double alpha_q = 0;      // lower bound of α_Q
  double lambda_min = 0, lambda_max = 0;  // lower bound of λmin(P1), upper bound of λmax(P1)
  double mean_square = 0;  // upper bound of χ / α_Q, the bound on the mean of ‖Δ‖²_{P1}
  double mean_norm = 0;    // upper bound of √(χ / α_Q), the bound on the mean of ‖Δ‖_{P1}
};
// The inputs are taken as exact bounds (the caller rounds measured values up).
DnnBound theorem1_bound(const DnnDesign& design, const DnnDesignOptions& options, const DnnBoundInput& in);
// An upper bound of max over P1 in the design's enclosure of Δᵀ P1 Δ (interval arithmetic; with the
// design's float P1 when it is not proved).
double p1_norm_sq_upper(const DnnDesign& design, const Eigen::VectorXd& delta);

// The observer parameters of a design (x̂(0), learning step sizes from the caller).
DnnObserverParams observer_params(const DnnDesign& design, const DnnDesignOptions& options);

}  // namespace sliver::runtime
