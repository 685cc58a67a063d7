// Sampled-data closed-loop simulator.
//
// A continuous plant dx = f(t, x, u) dt + G_p(t, x) dw_p is integrated between sampling instants
// t_k = k·Ts with the input held (zero-order hold). Between samples: `substeps` steps of size
// h = Ts / substeps; each step propagates the drift (classical RK4, or Boost.Odeint's dopri5 with
// error control over the step) and then adds the Itô increment G_p(t, x) ΔW, ΔW ~ N(0, h·I)
// (Euler–Maruyama; the diffusion is evaluated at the start of the step, as Itô requires).
// At each sample: y_k = h(t_k, x_k) + G_m ξ_k (ξ_k ~ N(0, I): G_m is the standard deviation of one
// sample), the controller computes u_k from y_k, the plant maps it to its physical input (friction
// compensation, saturation), monitors (observers that do not feed the controller) advance, the row
// (t, x, u, controller and monitor logs) is recorded, and the plant is integrated to t_{k+1}.
// Invariants: the run is a deterministic function of (plant, controller, monitors, options) and the
// seed; state dimension ≤ kMaxStates; single input.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <functional>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace sliver::runtime {

constexpr int kMaxStates = 16;
constexpr int kMaxNoise = 16;
constexpr int kMaxOutputs = 16;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

class Plant {
 public:
  virtual ~Plant() = default;
  virtual std::string name() const = 0;
  virtual std::vector<std::string> state_names() const = 0;
  int state_dim() const { return static_cast<int>(state_names().size()); }
  virtual std::vector<double> initial_state() const = 0;
  // Deterministic part f(t, x, u) of the true plant, u the physical input.
  virtual void drift(double t, const double* x, double u, double* dx) const = 0;
  // Columns of G_p (0 for a deterministic plant) and G_p(t, x) column-major (n × m) into g.
  virtual int noise_dim() const { return 0; }
  virtual void diffusion(double /*t*/, const double* /*x*/, double* /*g*/) const {}
  // Noise-free measurement h(t, x) and the per-sample standard deviation of each output's noise.
  virtual int output_dim() const = 0;
  virtual void measure(double t, const double* x, double* y) const = 0;
  virtual std::vector<double> measurement_noise() const { return std::vector<double>(output_dim(), 0.0); }
  // The controller's command → the physical input (friction compensation, then saturation).
  virtual double actuate(double /*t*/, double command, double lo, double hi) const {
    return std::clamp(command, lo, hi);
  }
  // The applied physical input → the input of the control-oriented model (what observers are fed);
  // the motor rig removes its friction compensation here.
  virtual double model_input(double /*t*/, double applied) const { return applied; }
  virtual double input_lo() const { return -std::numeric_limits<double>::infinity(); }
  virtual double input_hi() const { return std::numeric_limits<double>::infinity(); }
  // The tracking error of the experiment (output minus reference, or the sliding variable).
  virtual double tracking_error(double t, const double* x) const = 0;
  // Extra logged columns of the plant (reference, disturbance), at t and x.
  virtual std::vector<std::string> log_names() const { return {}; }
  virtual void log_values(double /*t*/, const double* /*x*/, double* /*out*/) const {}
};

struct StepInput {
  double t;
  const double* y;  // noisy measurements, Plant::output_dim() values
  double sample_time;
};

class Controller {
 public:
  virtual ~Controller() = default;
  virtual std::string name() const = 0;
  // The command u_k for the sample t_k. `hold` is then called with the applied input expressed in
  // the control-oriented model (Plant::model_input), so the controller can advance its observer to
  // t_{k+1}.
  virtual double control(const StepInput& in) = 0;
  virtual void hold(const StepInput& /*in*/, double /*applied*/) {}
  virtual std::vector<std::string> log_names() const { return {}; }
  virtual void log_values(double* /*out*/) const {}
  // The primary sliding variable and the band |s| ≤ band that defines the reaching time.
  virtual bool has_sliding_variable() const { return false; }
  virtual double sliding_variable() const { return kNaN; }
  virtual double sliding_band() const { return 0.0; }
  // State estimate used by the controller (for the estimation-error metrics), or empty.
  virtual std::vector<double> state_estimate() const { return {}; }
};

// u = 0 at every sample (plants without a law, Monte-Carlo runs of an uncontrolled system).
class ZeroController : public Controller {
 public:
  std::string name() const override { return "none"; }
  double control(const StepInput&) override { return 0.0; }
};

// An estimator running beside the controller (fed the same y_k and the applied u_k).
class Monitor {
 public:
  virtual ~Monitor() = default;
  virtual std::string name() const = 0;
  virtual std::vector<std::string> log_names() const = 0;
  virtual void log_values(double* out) const = 0;  // the estimate at t_k, before advancing
  virtual std::vector<double> state_estimate() const = 0;
  virtual void advance(const StepInput& in, double model_input) = 0;
};

enum class Integrator { rk4, dopri5 };

struct SimOptions {
  double sample_time = 1e-3;  // Ts (s)
  double horizon = 1.0;       // s
  int substeps = 4;           // integration (and noise) steps per sample
  Integrator integrator = Integrator::rk4;
  double abs_tol = 1e-9, rel_tol = 1e-7;  // dopri5 error control
  std::uint64_t seed = 1;
  std::optional<double> input_lo, input_hi;  // override the plant's saturation
  double record_interval = 0.0;               // 0: every sample; else every ⌈interval/Ts⌉ samples
  double divergence_bound = 1e9;              // |x_i| above this (or non-finite) stops the run
  bool keep_rows = true;
  std::function<void(double fraction)> progress;  // called about once per second when set
  // Called at every sample with t_k, the true state x_k and the applied input (extra metrics).
  std::function<void(double t, const double* x, double applied)> on_sample;
};

struct EstimationError {
  std::string monitor;  // "controller" for the controller's own estimate
  std::vector<double> rms;  // per plant state (those the estimate covers)
  std::vector<double> max_abs;
};

struct Metrics {
  double rms_tracking_error = 0, max_tracking_error = 0;
  double reaching_time = kNaN;  // first t_k with |s| ≤ band, NaN if never
  double chattering_index = 0;  // Σ |u_k − u_{k−1}| / horizon (applied input)
  double control_energy = 0;    // ∫ u² dt (applied input, ZOH)
  double max_abs_input = 0, max_abs_command = 0;
  double saturated_fraction = 0;  // samples with command ≠ applied beyond compensation, fraction
  std::vector<EstimationError> estimation;
};

struct SimResult {
  std::vector<std::string> columns;
  std::vector<double> rows;  // row-major, columns.size() per row
  std::size_t row_count() const { return columns.empty() ? 0 : rows.size() / columns.size(); }
  Metrics metrics;
  std::size_t steps = 0;
  double final_time = 0;
  bool diverged = false;
  std::string divergence_message;
  std::vector<double> final_state;
};

SimResult simulate(const Plant& plant, Controller& controller, std::vector<Monitor*> monitors,
                   const SimOptions& options);

}  // namespace sliver::runtime
