#include "runtime/simulator.hpp"

#include "numerics/interrupt.hpp"

#include <array>
#include <boost/numeric/odeint.hpp>
#include <chrono>
#include <stdexcept>

#include "runtime/noise.hpp"

namespace sliver::runtime {
namespace {

using State = std::array<double, kMaxStates>;

void rk4_step(const Plant& plant, double t, double h, double u, int n, State& x) {
  State k1, k2, k3, k4, tmp;
  plant.drift(t, x.data(), u, k1.data());
  for (int i = 0; i < n; ++i) tmp[i] = x[i] + 0.5 * h * k1[i];
  plant.drift(t + 0.5 * h, tmp.data(), u, k2.data());
  for (int i = 0; i < n; ++i) tmp[i] = x[i] + 0.5 * h * k2[i];
  plant.drift(t + 0.5 * h, tmp.data(), u, k3.data());
  for (int i = 0; i < n; ++i) tmp[i] = x[i] + h * k3[i];
  plant.drift(t + h, tmp.data(), u, k4.data());
  for (int i = 0; i < n; ++i) x[i] += h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
}

void dopri5_step(const Plant& plant, double t, double h, double u, int n, State& x, double abs_tol,
                 double rel_tol) {
  namespace odeint = boost::numeric::odeint;
  std::vector<double> state(x.begin(), x.begin() + n);
  auto system = [&](const std::vector<double>& s, std::vector<double>& ds, double tt) {
    plant.drift(tt, s.data(), u, ds.data());
  };
  auto stepper = odeint::make_controlled<odeint::runge_kutta_dopri5<std::vector<double>>>(abs_tol, rel_tol);
  odeint::integrate_adaptive(stepper, system, state, t, t + h, h);
  std::copy(state.begin(), state.end(), x.begin());
}

struct RunningStats {
  double sum_sq = 0, max_abs = 0;
  std::size_t count = 0;
  void add(double e) {
    sum_sq += e * e;
    max_abs = std::max(max_abs, std::abs(e));
    ++count;
  }
  double rms() const { return count ? std::sqrt(sum_sq / static_cast<double>(count)) : 0.0; }
};

}  // namespace

SimResult simulate(const Plant& plant, Controller& controller, std::vector<Monitor*> monitors,
                   const SimOptions& options) {
  if (!(options.sample_time > 0) || !std::isfinite(options.sample_time))
    throw std::invalid_argument("sample time must be positive and finite");
  if (!(options.horizon > 0) || !std::isfinite(options.horizon))
    throw std::invalid_argument("horizon must be positive and finite");
  if (options.substeps < 1) throw std::invalid_argument("substeps must be at least 1");
  const int n = plant.state_dim();
  const int m = plant.noise_dim();
  const int ny = plant.output_dim();
  if (n > kMaxStates || m > kMaxNoise || ny > kMaxOutputs)
    throw std::invalid_argument("plant dimensions exceed the simulator's limits");

  const double ts = options.sample_time;
  const auto samples = static_cast<std::size_t>(std::llround(options.horizon / ts));
  const double lo = options.input_lo.value_or(plant.input_lo());
  const double hi = options.input_hi.value_or(plant.input_hi());
  std::size_t record_every = 1;
  if (options.record_interval > ts)
    record_every = static_cast<std::size_t>(std::llround(options.record_interval / ts));

  SimResult result;
  result.columns.push_back("t");
  for (const auto& s : plant.state_names()) result.columns.push_back(s);
  result.columns.push_back("u_cmd");
  result.columns.push_back("u");
  result.columns.push_back("error");
  const auto plant_logs = plant.log_names();
  for (const auto& s : plant_logs) result.columns.push_back(s);
  const auto law_logs = controller.log_names();
  for (const auto& s : law_logs) result.columns.push_back(s);
  std::vector<std::size_t> monitor_width;
  for (Monitor* mon : monitors) {
    const auto names = mon->log_names();
    monitor_width.push_back(names.size());
    for (const auto& s : names) result.columns.push_back(mon->name() + "." + s);
  }
  const std::size_t width = result.columns.size();
  std::vector<double> row(width);

  State x{};
  {
    const auto x0 = plant.initial_state();
    std::copy(x0.begin(), x0.end(), x.begin());
  }
  NormalStream process(options.seed, kProcessStream);
  NormalStream sensor(options.seed, kMeasurementStream);
  const auto sensor_std = plant.measurement_noise();
  std::array<double, kMaxOutputs> y{};
  std::array<double, kMaxStates * kMaxNoise> g{};
  std::array<double, kMaxNoise> dw{};

  RunningStats tracking;
  std::vector<std::vector<RunningStats>> est(monitors.size() + 1);
  double previous_u = kNaN, total_variation = 0, energy = 0;
  std::size_t saturated = 0;
  Metrics& metrics = result.metrics;
  const double h = ts / options.substeps;
  const double sqrt_h = std::sqrt(h);
  auto last_progress = std::chrono::steady_clock::now();

  auto add_estimation = [&](std::size_t slot, const std::vector<double>& xhat) {
    auto& stats = est[slot];
    const std::size_t k = std::min<std::size_t>(xhat.size(), static_cast<std::size_t>(n));
    if (stats.size() < k) stats.resize(k);
    for (std::size_t i = 0; i < k; ++i) stats[i].add(x[i] - xhat[i]);
  };

  std::size_t k = 0;
  for (; k < samples; ++k) {
    const double t = static_cast<double>(k) * ts;
    plant.measure(t, x.data(), y.data());
    for (int i = 0; i < ny; ++i)
      if (sensor_std[static_cast<std::size_t>(i)] > 0) y[i] += sensor_std[static_cast<std::size_t>(i)] * sensor.next();
    const StepInput input{t, y.data(), ts};
    const double command = controller.control(input);
    double applied = plant.actuate(t, std::isfinite(command) ? command : 0.0, lo, hi);
    if (!std::isfinite(command)) {
      result.diverged = true;
      result.divergence_message = "controller returned a non-finite input at t = " + std::to_string(t);
    }
    if (applied <= lo || applied >= hi) ++saturated;

    // Metrics at t_k.
    const double e = plant.tracking_error(t, x.data());
    tracking.add(e);
    if (std::isnan(metrics.reaching_time) && controller.has_sliding_variable() &&
        std::abs(controller.sliding_variable()) <= controller.sliding_band())
      metrics.reaching_time = t;
    if (!std::isnan(previous_u)) total_variation += std::abs(applied - previous_u);
    previous_u = applied;
    energy += applied * applied * ts;
    metrics.max_abs_input = std::max(metrics.max_abs_input, std::abs(applied));
    if (std::isfinite(command)) metrics.max_abs_command = std::max(metrics.max_abs_command, std::abs(command));
    if (const auto xhat = controller.state_estimate(); !xhat.empty()) add_estimation(0, xhat);
    for (std::size_t j = 0; j < monitors.size(); ++j) add_estimation(j + 1, monitors[j]->state_estimate());

    if (options.keep_rows && k % record_every == 0) {
      std::size_t c = 0;
      row[c++] = t;
      for (int i = 0; i < n; ++i) row[c++] = x[i];
      row[c++] = command;
      row[c++] = applied;
      row[c++] = e;
      plant.log_values(t, x.data(), row.data() + c);
      c += plant_logs.size();
      controller.log_values(row.data() + c);
      c += law_logs.size();
      for (std::size_t j = 0; j < monitors.size(); ++j) {
        monitors[j]->log_values(row.data() + c);
        c += monitor_width[j];
      }
      result.rows.insert(result.rows.end(), row.begin(), row.end());
    }
    if (result.diverged) break;

    throw_if_interrupted();  // SIGINT/SIGTERM: stop within a sample period
    if (options.on_sample) options.on_sample(t, x.data(), applied);
    const double model_u = plant.model_input(t, applied);
    controller.hold(input, model_u);
    for (Monitor* mon : monitors) mon->advance(input, model_u);

    // Plant from t_k to t_{k+1}.
    for (int s = 0; s < options.substeps; ++s) {
      const double ti = t + s * h;
      if (m > 0) {
        plant.diffusion(ti, x.data(), g.data());
        for (int j = 0; j < m; ++j) dw[j] = sqrt_h * process.next();
      }
      if (options.integrator == Integrator::rk4)
        rk4_step(plant, ti, h, applied, n, x);
      else
        dopri5_step(plant, ti, h, applied, n, x, options.abs_tol, options.rel_tol);
      // Itô increment with G_p evaluated at the start of the step (the drift step above does not
      // read g, which was filled before it).
      for (int j = 0; j < m; ++j)
        for (int i = 0; i < n; ++i) x[i] += g[static_cast<std::size_t>(j * n + i)] * dw[j];
    }
    for (int i = 0; i < n; ++i) {
      if (!std::isfinite(x[i]) || std::abs(x[i]) > options.divergence_bound) {
        result.diverged = true;
        result.divergence_message = "state " + plant.state_names()[static_cast<std::size_t>(i)] +
                                    " left the divergence bound " + std::to_string(options.divergence_bound) +
                                    " at t = " + std::to_string(t + ts) + " s";
        break;
      }
    }
    if (result.diverged) {
      ++k;
      break;
    }
    if (options.progress && (k & 1023) == 0) {
      const auto now = std::chrono::steady_clock::now();
      if (now - last_progress > std::chrono::seconds(1)) {
        last_progress = now;
        options.progress(static_cast<double>(k) / static_cast<double>(samples));
      }
    }
  }
  result.steps = k;
  result.final_time = static_cast<double>(k) * ts;
  result.final_state.assign(x.begin(), x.begin() + n);
  const double span = std::max(result.final_time, ts);
  metrics.rms_tracking_error = tracking.rms();
  metrics.max_tracking_error = tracking.max_abs;
  metrics.chattering_index = total_variation / span;
  metrics.control_energy = energy;
  metrics.saturated_fraction = k ? static_cast<double>(saturated) / static_cast<double>(k) : 0.0;
  for (std::size_t j = 0; j < est.size(); ++j) {
    if (est[j].empty()) continue;
    EstimationError ee;
    ee.monitor = j == 0 ? "controller" : monitors[j - 1]->name();
    for (const auto& s : est[j]) {
      ee.rms.push_back(s.rms());
      ee.max_abs.push_back(s.max_abs);
    }
    metrics.estimation.push_back(ee);
  }
  return result;
}

}  // namespace sliver::runtime
