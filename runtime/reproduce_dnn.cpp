#include "runtime/reproduce_dnn.hpp"

#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "numerics/decimal.hpp"
#include "numerics/rounding.hpp"
#include "runtime/dnn_experiments.hpp"
#include "runtime/output_set.hpp"
#include "runtime/riccati_certificate.hpp"
#include "synthesis/certainty.hpp"

namespace sliver::runtime {
namespace {

using nlohmann::json;
using namespace repro;

struct DnnSetup {
  std::string plant;
  double Ts, horizon;
  std::vector<int> observed;     // plant state of each observer coordinate
  std::vector<std::string> names, units;
  std::string paper_gains;
};

// What the run measures for Theorem 1 and the convergence rows (second half of the run: after the
// transient).
struct BoundStats {
  double sum_sq = 0, sum_norm = 0, n = 0, f0 = 0, v0 = 0, t_last = 0, u_last = 0;
  std::vector<double> x_last;  // the plant state at the last sample
  std::vector<double> sq;     // Σ (x_i − x̂_i)² per plant state, second half
  std::vector<double> state;  // Σ x_i², second half
  Eigen::VectorXd residual;   // Σ (f − f_DNN)(x, u) at the true state, second half (observed coordinates)
  Eigen::VectorXd error;      // Σ (z − ẑ), second half (observed coordinates)
};

// v to `digits` significant digits rounded up (up) or down: a bound printed as one (summary.json keeps
// the double).
std::string bound_text(double v, int digits, bool up) {
  if (!std::isfinite(v) || v == 0) return format_double(v);
  const double step = std::pow(10.0, std::floor(std::log10(std::abs(v))) - digits + 1);
  double w = v;
  for (int k = 0; k < 4; ++k, w += (up ? 0.5 : -0.5) * step) {
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.*g", digits, w);
    if (up ? decimal_lower(buf) >= v : decimal_upper(buf) <= v) return buf;
  }
  return format_double(v);
}

// The sampled maxima f̃0, v0 rounded up by a relative 1e-9 (their float evaluation's error).
double widened(double v) { return v * (1 + 1e-9); }

// Singular values of the observability matrix [C; CJ; …; CJ^{n−1}] (float SVD: a diagnostic).
Eigen::VectorXd observability_singular_values(const Eigen::MatrixXd& J, const Eigen::RowVectorXd& C) {
  const Eigen::Index n = J.rows();
  Eigen::MatrixXd O(n, n);
  Eigen::RowVectorXd row = C;
  for (Eigen::Index i = 0; i < n; ++i) {
    O.row(i) = row;
    row = row * J;
  }
  return Eigen::JacobiSVD<Eigen::MatrixXd>(O).singularValues();
}

// "rank r of n, σmin/σmax = q" (rank: singular values above 1e-10 σmax).
std::string observability_text(const Eigen::MatrixXd& J, const Eigen::RowVectorXd& C) {
  const Eigen::VectorXd sv = observability_singular_values(J, C);
  const double top = sv.maxCoeff();
  Eigen::Index rank = 0;
  for (Eigen::Index i = 0; i < sv.size(); ++i) rank += sv(i) > 1e-10 * top ? 1 : 0;
  return "rank " + std::to_string(rank) + " of " + std::to_string(sv.size()) + ", σmin/σmax = " +
         fmt(sv.minCoeff() / top, 3);
}

// The Jacobian of f at x by central differences (steps 1e-6 · max(1, |x_i|)).
template <class F>
Eigen::MatrixXd jacobian(const F& f, const Eigen::VectorXd& x) {
  const Eigen::Index n = x.size();
  Eigen::MatrixXd J(n, n);
  for (Eigen::Index j = 0; j < n; ++j) {
    const double h = 1e-6 * std::max(1.0, std::abs(x(j)));
    Eigen::VectorXd a = x, b = x;
    a(j) += h;
    b(j) -= h;
    J.col(j) = (f(a) - f(b)) / (2 * h);
  }
  return J;
}

std::string riccati_verdict(const DnnRiccatiResult& r) {
  switch (r.feasible) {
    case Certainty::proved: return "proved: P ≻ 0 enclosed (verified, stabilizing)";
    case Certainty::refuted: return "refuted: " + r.reason;
    default: return "unknown: " + r.reason;
  }
}

json matrix_json(const Eigen::MatrixXd& m) {
  json a = json::array();
  for (Eigen::Index i = 0; i < m.rows(); ++i) {
    json row = json::array();
    for (Eigen::Index j = 0; j < m.cols(); ++j) row.push_back(m(i, j));
    a.push_back(row);
  }
  return a;
}

// The observer-data spec of `sliver synth dnn-riccati` for the design (doubles print round-trip, so
// the CLI re-decides the same conditions).
json riccati_spec(const DnnDesign& d, const DnnDesignOptions& o) {
  return {{"A", matrix_json(o.structure.A)},
          {"C", matrix_json(Eigen::MatrixXd(o.C))},
          {"K1", matrix_json(Eigen::MatrixXd(o.K1))},
          {"W1", matrix_json(d.nominal.W1)},
          {"W2", matrix_json(d.nominal.W2)},
          {"Lambda_sigma", o.lambda_sigma}, {"Lambda_phi", o.lambda_phi}, {"Lambda_f", o.lambda_f},
          {"Lambda_xi1", o.lambda_xi1}, {"Lambda_xi2", o.lambda_xi2}, {"Lambda_1", o.lambda_1},
          {"Lambda_2", o.lambda_2}, {"Lambda_fbar", o.lambda_fbar}, {"Lambda_ftilde", o.lambda_ftilde},
          {"Lambda_K1", o.lambda_K1}, {"Lambda_K2", o.lambda_K2}, {"Lambda_u", o.lambda_u}, {"Q0", o.q0},
          {"delta", o.delta}, {"f1", 0}, {"f2", 0},
          // the upper ends of the enclosures the design used
          {"l_sigma", d.l_sigma * (1 + 1e-12)}, {"phi_plus", d.phi_plus * (1 + 1e-12)}, {"v1", 0}};
}

void run_dnn(ReproduceContext& ctx, const DnnSetup& s) {
  const DnnExperiment e = dnn_experiment(s.plant, s.horizon);
  const Eigen::Index n = static_cast<Eigen::Index>(s.names.size());
  json sc = {{"plant", s.plant}, {"law", {{"name", "hosm-neuro"}}}, {"Ts", s.Ts}, {"horizon", s.horizon},
             {"substeps", 4}, {"record_interval", s.horizon / 2000}};
  BoundStats b;
  b.sq.assign(static_cast<std::size_t>(n), 0.0);
  b.state.assign(static_cast<std::size_t>(n), 0.0);
  const HosmNeuroLaw* law = nullptr;
  Run r = run(ctx, "hosm_neuro", sc, [&](Scenario& scen) {
    law = dynamic_cast<const HosmNeuroLaw*>(scen.controller.get());
    const Plant* plant = scen.plant.get();
    scen.options.on_sample = [&, plant](double t, const double* x, double applied) {
      const DnnDesign& d = *law->design();
      const Eigen::VectorXd& z_hat = law->observer().estimate();
      Eigen::VectorXd z(z_hat.size());
      for (Eigen::Index i = 0; i < z.size(); ++i) z(i) = x[s.observed[static_cast<std::size_t>(i)]];
      // Modelling error f − f0 of the observed coordinates at the true state, weighted by Λf.
      std::vector<double> dx(static_cast<std::size_t>(n));
      plant->drift(t, x, applied, dx.data());
      Eigen::VectorXd f(z.size());
      for (Eigen::Index i = 0; i < z.size(); ++i) f(i) = dx[static_cast<std::size_t>(s.observed[static_cast<std::size_t>(i)])];
      b.f0 = std::max(b.f0, e.design.lambda_f * (f - d.nominal.rhs(z, applied)).squaredNorm());
      b.v0 = std::max(b.v0, applied * applied);
      b.t_last = t;
      b.u_last = applied;
      b.x_last.assign(x, x + n);
      if (t < s.horizon / 2) return;
      // Upper bounds for every P1 in the verified enclosure, summed rounding upward: the averages
      // below bound the averaged error of the proved P1 from above.
      const double q = p1_norm_sq_upper(d, z - z_hat);
      {
        UpwardRounding up;
        b.sum_sq += q;
        b.sum_norm += std::sqrt(q);
      }
      b.n += 1;
      if (b.residual.size() == 0) {
        b.residual = Eigen::VectorXd::Zero(z.size());
        b.error = Eigen::VectorXd::Zero(z.size());
      }
      b.residual += f - d.nominal.rhs(z, applied);
      b.error += z - z_hat;
      const Eigen::VectorXd xh = law->plant_estimate();
      for (Eigen::Index i = 0; i < n; ++i) {
        b.sq[static_cast<std::size_t>(i)] += (x[i] - xh(i)) * (x[i] - xh(i));
        b.state[static_cast<std::size_t>(i)] += x[i] * x[i];
      }
    };
  });
  const DnnDesign& d = *law->design();
  auto& rows = ctx.report.rows;
  std::string residual;
  for (Eigen::Index i = 0; i < d.residual_rms.size(); ++i) residual += (i ? ", " : "") + fmt(d.residual_rms(i));
  rows.push_back({"nominal weights W1*, W2*: RMS of dx/dt − DNN model on the training record",
                  "— (trained off line, values not given)", "[" + residual + "]",
                  "least squares (23)–(24) over 0.05 s windows of an open-loop record with full state"});
  {
    // The integral-sliding-mode identifier (26)–(30) on the same record, for comparison.
    DnnDesignOptions o = e.design;
    o.training = DnnTraining::integral_sliding_mode;
    DnnModel m = o.structure;
    const double deriv = train_integral_sliding_mode(m, e.record, o.ism);
    const Eigen::VectorXd res = model_residual_rms(m, e.record);
    std::string rs;
    for (Eigen::Index i = 0; i < res.size(); ++i) rs += (i ? ", " : "") + fmt(res(i));
    rows.push_back({"ISM identifier: RMS of v_av − dx/dt; model residual with its weights", "— (τ ≈ 0.01 s)",
                    fmt(deriv) + "; [" + rs + "]",
                    "relay gain " + fmt(o.ism.gain) + ", τ = " + fmt(o.ism.tau) + " s; the run uses least squares"});
  }
  write_file_atomic(ctx.path("certificate_riccati.json"), riccati_spec(d, e.design).dump(2) + "\n");
  ctx.file("certificate_riccati.json");
  // The replayable matrix-equation certificate of the design's own data and enclosures, when both are
  // proved (not "*.cert.json": that suffix is the branch-and-bound certificates' of a problem file).
  std::string replay = "; re-check: sliver synth dnn-riccati certificate_riccati.json";
  if (d.proved) {
    std::vector<MatrixCertificateEquation> eqs;
    for (int j = 0; j < 2; ++j)
      eqs.push_back({"riccati_" + std::to_string(j + 1), d.riccati[j].enclosure, d.riccati[j].positive_definite,
                     d.riccati[j].stabilizing, Certainty::proved});
    write_matrix_certificate(ctx.path("certificate_riccati.replay.json"),
                             matrix_certificate("dnn-riccati", "observer", certificate_data(d.data), eqs, -1));
    ctx.file("certificate_riccati.replay.json");
    replay = "; replay: sliver check certificate_riccati.replay.json";
  }
  for (int j = 0; j < 2; ++j)
    rows.push_back({"certificate: Riccati condition (17), j = " + std::to_string(j + 1) +
                        (j == 0 ? " (A1 = A − K1 C)" : " (A2 = A)"),
                    "assumed solvable (Theorem 1)", riccati_verdict(d.riccati[j]),
                    "verified solver on the trained W*, every Λ = value·I (docs/runtime.md); Hamiltonian margin " +
                        fmt(d.riccati[j].margin) + replay});
  double mean_sq = kNaN, mean_norm = kNaN;
  if (b.n > 0) {
    UpwardRounding up;
    mean_sq = b.sum_sq / b.n;
    mean_norm = b.sum_norm / b.n;
  }
  ctx.report.extra["mean_error_sq_P1"] = mean_sq;
  ctx.report.extra["f0"] = b.f0;
  ctx.report.extra["v0"] = b.v0;
  DnnBoundInput in;
  in.f0 = widened(b.f0);
  in.v0 = widened(b.v0);
  const DnnBound bound = theorem1_bound(d, e.design, in);
  if (d.proved && std::isfinite(bound.mean_square)) {
    ctx.report.extra["bound_mean_sq"] = bound.mean_square;
    ctx.report.extra["bound_mean_norm"] = bound.mean_norm;
    const std::string up_sq = bound_text(bound.mean_square, 4, true), up_n = bound_text(bound.mean_norm, 4, true);
    rows.push_back({"Theorem 1: mean of ‖x − x̂‖²_P1 over the second half vs the bound χ/α_Q",
                    "bound (18) holds",
                    bound_text(mean_sq, 4, true) + " ≤ " + up_sq + " (" +
                        (mean_sq <= bound.mean_square ? "holds by a factor " + bound_text(bound.mean_square / mean_sq, 3, false)
                                                      : std::string("VIOLATED")) + ")",
                    "interval arithmetic from the verified enclosure of P1 (λmin ≥ " + bound_text(bound.lambda_min, 4, false) +
                        ", λmax ≤ " + bound_text(bound.lambda_max, 4, true) + "), outward rounded; χ ≤ " +
                        bound_text(bound.chi, 4, true) + " from f̃0 = max ‖f − f0‖²_Λf = " + fmt(b.f0) +
                        " and v0 = max u² = " + fmt(b.v0) + " measured on the run (taken as the known bounds), Υ1 = Υ2 = 0; α_Q ≥ " +
                        bound_text(bound.alpha_q, 4, false) + "; measured: the maximum over the enclosure"});
    rows.push_back({"Theorem 1: mean of ‖x − x̂‖_P1 vs √(χ/α_Q)", "—",
                    bound_text(mean_norm, 4, true) + " ≤ " + up_n +
                        (mean_norm <= bound.mean_norm ? " (holds by a factor " + bound_text(bound.mean_norm / mean_norm, 3, false) + ")"
                                                      : std::string(" (VIOLATED)")),
                    "the proof's β, by Jensen"});
  } else {
    rows.push_back({"Theorem 1: mean of ‖x − x̂‖²_P1 over the second half vs the bound", "bound (18) holds",
                    fmt(mean_sq) + "; bound not available (a Riccati condition or P1's eigenvalue bounds not proved)",
                    "P1 = I stands in for the learning law and the error norm"});
  }
  {
    // Observability of the estimation error from y through the linearisations at the end of the run:
    // the DNN's linear part A, the trained DNN model at x̂(T) and the plant at x(T), each in the
    // observed coordinates.
    const Eigen::Index m = d.nominal.A.rows();
    const Plant& plant = *r.scenario.plant;
    auto plant_rhs = [&](const Eigen::VectorXd& z) {
      std::vector<double> x = b.x_last, dx(static_cast<std::size_t>(n));
      for (Eigen::Index i = 0; i < m; ++i) x[static_cast<std::size_t>(s.observed[static_cast<std::size_t>(i)])] = z(i);
      plant.drift(b.t_last, x.data(), b.u_last, dx.data());
      Eigen::VectorXd out(m);
      for (Eigen::Index i = 0; i < m; ++i) out(i) = dx[static_cast<std::size_t>(s.observed[static_cast<std::size_t>(i)])];
      return out;
    };
    Eigen::VectorXd z_last(m);
    for (Eigen::Index i = 0; i < m; ++i) z_last(i) = b.x_last[static_cast<std::size_t>(s.observed[static_cast<std::size_t>(i)])];
    const Eigen::MatrixXd J_plant = jacobian(plant_rhs, z_last);
    const Eigen::MatrixXd J_dnn =
        jacobian([&](const Eigen::VectorXd& z) { return d.nominal.rhs(z, b.u_last); }, law->observer().estimate());
    rows.push_back({"observability from y of [C; CJ; …; CJⁿ⁻¹]: J = A; the DNN model at x̂(T); the plant at x(T)",
                    "(A, C) observable (assumed)",
                    observability_text(d.nominal.A, e.design.C) + "; " + observability_text(J_dnn, e.design.C) + "; " +
                        observability_text(J_plant, e.design.C),
                    "float SVD of the linearisations (central differences) at the end of the run, in the observed "
                    "coordinates; a small σmin/σmax: a direction the output sees only weakly"});
  }
  const bool constant_neurons = d.l_sigma == 0 && sigmoid_lipschitz(d.nominal.phi) == 0;
  if (b.n > 0 && constant_neurons) {
    // With state-independent neurons and W = W* the error e = z − ẑ obeys exactly
    // ė = A e + r − K1 Ce − K2 sign(Ce), r = (f − f_DNN)(x, u) at the true state (σ, φ constant, so
    // f_DNN(x) − f_DNN(x̂) = A e): the modelling error drives e like an input, and a row the output
    // hardly corrects settles near −r̄_i / A_ii.
    const Eigen::Index m = d.nominal.A.rows();
    const Eigen::VectorXd rbar = b.residual / b.n, ebar = b.error / b.n;
    Eigen::VectorXd open_loop(m);
    for (Eigen::Index i = 0; i < m; ++i) open_loop(i) = d.nominal.A(i, i) != 0 ? -rbar(i) / d.nominal.A(i, i) : kNaN;
    auto vec = [](const Eigen::VectorXd& v) {
      std::string t;
      for (Eigen::Index i = 0; i < v.size(); ++i) t += (i ? ", " : "") + fmt(v(i));
      return "[" + t + "]";
    };
    rows.push_back({"modelling error along the run: mean of r = f − f_DNN at the true state; −r̄_i/A_ii; measured "
                    "mean of x − x̂",
                    "—", vec(rbar) + "; " + vec(open_loop) + "; " + vec(ebar),
                    "second half of the run; with bias neurons and W = W* (W − W* from the learning law adds to r), ė = A e + r "
                    "− K1 Ce − K2 sign(Ce): r drives the error, and a row the output hardly corrects settles near "
                    "−r̄_i/A_ii (docs/runtime.md)"});
    ctx.report.extra["mean_model_error"] = std::vector<double>(rbar.data(), rbar.data() + m);
    ctx.report.extra["open_loop_offset"] = std::vector<double>(open_loop.data(), open_loop.data() + m);
    ctx.report.extra["mean_estimation_error"] = std::vector<double>(ebar.data(), ebar.data() + m);
  }
  json rms = json::array();
  for (Eigen::Index i = 0; i < n; ++i) {
    const auto k = static_cast<std::size_t>(i);
    const double err = std::sqrt(b.sq[k] / b.n);
    rms.push_back(err);
    rows.push_back({"estimation RMS after the transient, " + s.names[k] + " (" + s.units[k] + ")",
                    "estimates converge (figure)",
                    fmt(err) + (err > 0.1 * std::sqrt(b.state[k] / b.n)
                                    ? std::string(" (not converged: above 10% of the state's RMS; weakly observable from y, "
                                                  "see the observability row") +
                                          (constant_neurons ? " and the modelling-error row)" : ")")
                                    : ""),
                    "second half of the run (t ≥ " + fmt(s.horizon / 2) + " s); RMS of the state itself " +
                        fmt(std::sqrt(b.state[k] / b.n))});
  }
  ctx.report.extra["estimation_rms"] = rms;
  const Metrics& m = r.result.metrics;
  rows.push_back({"tracking: RMS of cᵀ(x − x*) over the run", "tracks the reference (figure)",
                  fmt(m.rms_tracking_error), "signed S = cᵀ(x̂ − x*) (the paper's ½‖x* − x̂‖² has no sign)"});
  rows.push_back({"reaching time of |S| ≤ band (s)", "—", fmt(m.reaching_time), "band " + fmt(e.law.band)});
  rows.push_back({"super-twisting gains W, λ", s.paper_gains, fmt(e.law.W) + ", " + fmt(e.law.lambda),
                  "u = −(W ∫ sign S + λ |S|^½ sign S), the integral kept within the input range"});
  rows.push_back({"max |u| applied, chattering TV(u)/s", "—", fmt(m.max_abs_input) + ", " + fmt(m.chattering_index), ""});

  const std::string f = "hosm_neuro.csv";
  Figure states{"fig_states_estimates.png", {}, static_cast<int>(n), 1, 1000, 250 * static_cast<int>(n)};
  const std::vector<std::string> plant_cols = r.scenario.plant->state_names();
  for (Eigen::Index i = 0; i < n; ++i) {
    const std::string k = std::to_string(i + 1);
    states.panels.push_back(panel(s.names[static_cast<std::size_t>(i)], s.units[static_cast<std::size_t>(i)],
                                  {line(f, "t", plant_cols[static_cast<std::size_t>(i)], "plant"),
                                   line(f, "t", "xhat" + k, "DNN estimate"), line(f, "t", "xref" + k, "reference")}));
  }
  Figure control{"fig_control.png", {}, 3, 1, 1000, 800};
  control.panels = {panel("sliding variable S = c'(xhat - xref)", "", {line(f, "t", "S", "S")}),
                    panel("control", "", {line(f, "t", "u", "applied u")}),
                    panel("weights", "Frobenius norm", {line(f, "t", "W1_norm", "|W1|"), line(f, "t", "W2_norm", "|W2|")})};
  figures(ctx, {states, control});
}

}  // namespace

void reproduce_dnn_furuta(ReproduceContext& ctx) {
  run_dnn(ctx, {"furuta", 1e-3, 20.0, {0, 1, 3}, {"pendulum angle alpha", "pendulum rate", "arm angle theta", "arm rate"},
                {"rad", "rad/s", "rad", "rad/s"}, "5, 2"});
}

void reproduce_dnn_ozonation(ReproduceContext& ctx) {
  run_dnn(ctx, {"ozonation", 0.01, 600.0, {0, 1, 2, 3},
                {"gas ozone x1", "dissolved ozone x2", "contaminant x3", "contaminant x4"},
                {"0.1 mmol/l", "umol", "10 umol/l", "10 umol/l"}, "0.5, 0.3"});
}

}  // namespace sliver::runtime
