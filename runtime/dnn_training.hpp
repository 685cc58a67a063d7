// Nominal weights W1*, W2* of the DNN model dx/dt = A x + W1 σ(x) + W2 φ(x) u (paper 001, training
// before the observer runs), from a record of the full state and the input at a fixed step dt:
//  * least squares (23)–(24): over windows of length h, Y = x(t) − x(t−h) − ∫ A x, X = ∫ [σ(x); φ(x) u],
//    Φ = [W1 W2] = Ψ Γ⁻¹ with Γ = Σ X Xᵀ, Ψ = Σ Y Xᵀ (integrals by the trapezoidal rule);
//  * integral sliding mode (26)–(30): s = χ + x̄, dχ/dt = −v, v = k_aux s / ‖s‖ (x̄ the record,
//    linearly interpolated), whose equivalent control, filtered by τ dv_av/dt + v_av = v, estimates
//    dx/dt; then Φ by least squares on v_av − A x̄ = Φ [σ(x̄); φ(x̄) u] over the samples after a settling
//    time.
// Γ is regularised by ridge · trace(Γ) / size · I so that a layer that the data do not excite
// gets small weights instead of a singular solve (ridge = 0 gives the plain estimate).
#pragma once

#include <Eigen/Dense>
#include <vector>

#include "runtime/dnn_observer.hpp"

namespace sliver::runtime {

struct TrainingRecord {
  double dt = 1e-3;                 // sample step (s)
  std::vector<Eigen::VectorXd> x;   // full state at k·dt
  std::vector<double> u;            // input held over [k dt, (k+1) dt)
};

struct LeastSquaresTraining {
  double window = 0.05;  // h (s)
  double ridge = 1e-9;
};

struct IsmTraining {
  double gain = 10.0;       // k_aux (above sup ‖dx/dt‖ of the record)
  double tau = 0.01;        // low-pass time constant (s)
  int substeps = 10;        // ISM steps per record step
  double settle = 0.2;      // s of the record skipped before the regression
  double ridge = 1e-9;
};

// Fills model.W1 and model.W2 (A, σ, φ are given). Throws std::invalid_argument when the record is too
// short or its sizes do not match.
void train_least_squares(DnnModel& model, const TrainingRecord& record, const LeastSquaresTraining& options);
// The same with the integral-sliding-mode derivative estimate; returns the RMS of v_av − dx/dt where
// dx/dt is taken by central differences of the record (how well the equivalent control estimates it).
double train_integral_sliding_mode(DnnModel& model, const TrainingRecord& record, const IsmTraining& options);

// RMS over the record of (dx/dt by central differences) − model.rhs(x, u), per state.
Eigen::VectorXd model_residual_rms(const DnnModel& model, const TrainingRecord& record);

}  // namespace sliver::runtime
