// `sliver reproduce ftsmc-pendulum`: paper 002 (fast terminal SMC with differential evolution and an
// integral chain differentiator) on the inverted pendulum. Identification of Θ by DE/rand/1/bin and by
// least squares on the same closed-loop record, FTSMC against the linear-surface SMC-DD with the
// identified model, the sliding-phase times (8) and (32) against simulation, and the certified
// reaching condition with its reaching-time bound.
#include "runtime/reproduce_ftsmc_pendulum.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "numerics/decimal.hpp"
#include "plants/inverted_pendulum.hpp"
#include "runtime/certificate.hpp"
#include "runtime/output_set.hpp"
#include "runtime/pendulum_certificates.hpp"
#include "runtime/pendulum_identification.hpp"
#include "runtime/pendulum_scenario.hpp"
#include "runtime/reproduce_context.hpp"

namespace sliver::runtime {
namespace {

using nlohmann::json;
using namespace repro;

constexpr double kTs = 1e-3;

json pendulum_scenario(const std::string& law, double horizon, const std::array<double, 3>& theta_hat,
                       double disturbance, std::array<double, 2> x0, bool differentiator = true,
                       double amplitude = 0.1) {
  json plant = {{"name", "inverted-pendulum"}, {"x0", {x0[0], x0[1]}}, {"disturbance_amplitude", disturbance},
                {"reference_amplitude", amplitude}};
  json l = {{"name", law}, {"theta_hat", {theta_hat[0], theta_hat[1], theta_hat[2]}}, {"differentiator", differentiator}};
  return {{"plant", plant}, {"law", l}, {"Ts", kTs}, {"horizon", horizon}, {"substeps", 4}, {"record_interval", kTs}};
}

std::size_t column(const SimResult& r, const std::string& name) {
  return static_cast<std::size_t>(std::find(r.columns.begin(), r.columns.end(), name) - r.columns.begin());
}

// The first recorded t after which |column| ≤ band for the rest of the run (NaN if the last row is
// outside the band).
double settle_time(const SimResult& r, const std::string& name, double band) {
  const std::size_t c = column(r, name), ct = column(r, "t"), w = r.columns.size();
  double t_in = kNaN;
  for (std::size_t k = 0; k < r.row_count(); ++k) {
    const double v = r.rows[k * w + c];
    if (std::abs(v) > band)
      t_in = kNaN;
    else if (std::isnan(t_in))
      t_in = r.rows[k * w + ct];
  }
  return t_in;
}

// Total variation Σ |u_k − u_{k−1}| of the applied input over the run.
double total_variation(const SimResult& r) {
  const std::size_t c = column(r, "u"), w = r.columns.size();
  double tv = 0;
  for (std::size_t k = 1; k < r.row_count(); ++k) tv += std::abs(r.rows[k * w + c] - r.rows[(k - 1) * w + c]);
  return tv;
}

// The sliding-phase ODE ė1 = −α e1 − β ⌈e1⌋^r from e1(0) until e1 first reaches 0 (RK4, step h; the
// crossing interpolated linearly within the last step).
double sliding_phase_time(double alpha, double beta, double r, double e10, double h) {
  // e1 > 0 decreasing: the step shrinks with e1 (at most 5 % of e1 per step) so that RK4 follows the
  // finite-time arrival; below 1e-80 the time left, p/(β(p−q)) e1^{1−r} at most, is below 1e-17 s.
  auto f = [&](double e) { return -alpha * e - beta * std::pow(std::abs(e), r); };
  double e = e10, t = 0;
  while (e > 1e-80 && t < 100) {
    const double step = std::min(h, 0.05 * e / std::abs(f(e)));
    const double k1 = f(e), k2 = f(e + 0.5 * step * k1), k3 = f(e + 0.5 * step * k2), k4 = f(e + step * k3);
    e += step / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
    t += step;
  }
  return e > 1e-80 ? kNaN : t;
}

std::string theta_text(const Eigen::Vector3d& t) { return fmt(t(0), 5) + ", " + fmt(t(1), 6) + ", " + fmt(t(2), 4); }

}  // namespace

void reproduce_ftsmc_pendulum(ReproduceContext& ctx) {
  auto& rows = ctx.report.rows;
  const plants::PendulumParams truth;
  const auto theta_true = plants::pendulum_theta(truth);
  const PendulumSmcParams design;  // p 9, q 7, α 0.5, β 2, L_d 0.3, δ 3

  // 1. Identification record: FTSMC with the centre of the search box as its model, no disturbance,
  // tracking y_d = 0.1 sin t from x1(0) = 1 rad (the reaching transient excites the cos² x1 term that
  // separates Θ1 from Θ3).
  const Eigen::Vector3d lower(0.5, 5.0, 0.05), upper(5.0, 50.0, 1.0);
  const Eigen::Vector3d centre = 0.5 * (lower + upper);
  const double id_horizon = 10.0;
  Run id = run(ctx, "identification",
               pendulum_scenario("ftsm", id_horizon, {centre(0), centre(1), centre(2)}, 0.0, {1.0, 0.0}));
  RegressionOptions ro;
  const PendulumRegression reg = pendulum_regression(id.result, kTs, ro);
  const Eigen::Vector3d theta_ls = least_squares_theta(reg);
  synthesis::DifferentialEvolutionOptions deo;  // NP 90, G 200, F 0.6, CR 0.5, seed 1
  ctx.note("differential evolution (NP 90, G 200)");
  const IdentificationResult de = identify_theta_de(reg, lower, upper, deo);
  {
    std::ostringstream csv;
    csv << "generation,best_J\n";
    for (std::size_t g = 0; g < de.de.convergence.size(); ++g) csv << g << "," << format_double(de.de.convergence[g]) << "\n";
    write_file_atomic(ctx.path("de_convergence.csv"), csv.str());
    ctx.file("de_convergence.csv");
  }
  ctx.note("Theta DE " + theta_text(de.theta) + " (J " + fmt(de.criterion) + "), least squares " + theta_text(theta_ls));
  const Eigen::Vector3d tt(theta_true[0], theta_true[1], theta_true[2]);
  const Eigen::Vector3d rel_de = ((de.theta - tt).array() / tt.array()).abs();
  const Eigen::Vector3d rel_ls = ((theta_ls - tt).array() / tt.array()).abs();
  const auto phys = plants::pendulum_params_from_theta({de.theta(0), de.theta(1), de.theta(2)});
  const std::string id_note = "closed-loop record: FTSMC with the box centre as model, d = 0, y_d = 0.1 sin t, x1(0) = 1, " +
                              fmt(id_horizon) + " s, " + std::to_string(reg.Y.rows()) + " rows (every 10 ms after 0.2 s)";
  rows.push_back({"Θ̂ by DE (Θ1, Θ2, Θ3); true 1.52, 18.62, 0.24", "1.5191, 18.6116, 0.2414", theta_text(de.theta),
                  "DE/rand/1/bin F 0.6, CR 0.5, NP 90, G 200, seed 1, box [0.5, 5] × [5, 50] × [0.05, 1]; " + id_note});
  rows.push_back({"largest relative error of Θ̂ (DE)", "0.6 % (Θ3)", percent(rel_de.maxCoeff()), "against the true Θ"});
  rows.push_back({"m̂c, m̂, l̂ from Θ̂ (DE)", "1.4968, 0.4024, 0.5999",
                  fmt(phys.cart_mass, 5) + ", " + fmt(phys.pole_mass, 4) + ", " + fmt(phys.half_length, 4),
                  "l = 3 Θ1 g / (4 Θ2), m = Θ3 / l, mc = Θ2 / g − m; true 1.5, 0.4, 0.6"});
  rows.push_back({"best J of DE", "1.34e-2", fmt(de.criterion, 3),
                  "J = Σ ½ (τ − YΘ)² over this record's rows (the paper's record and N are not given)"});
  rows.push_back({"Θ̂ by least squares on the same rows", "—", theta_text(theta_ls),
                  "J = " + fmt(reg.criterion(theta_ls), 6) + "; largest relative error " + percent(rel_ls.maxCoeff()) +
                      "; DE − LS max |ΔΘ_i| = " + fmt((de.theta - theta_ls).cwiseAbs().maxCoeff(), 2)});

  // 2. Tracking with the identified model, FTSMC against SMC-DD (the same ICD, Θ̂ and switching gain).
  const std::array<double, 3> th{de.theta(0), de.theta(1), de.theta(2)};
  const double horizon = 20.0;
  Run ft = run(ctx, "ftsmc", pendulum_scenario("ftsm", horizon, th, 0.3, {0.5, 0.0}));
  Run dd = run(ctx, "smc_dd", pendulum_scenario("smc-dd", horizon, th, 0.3, {0.5, 0.0}));
  const double band = 5e-3;
  const std::string track = "y_d = 0.1 sin t, d = 0.3 sin t, x(0) = (0.5, 0), Ts = 1 ms, ICD estimates, Θ̂ by DE, " +
                            fmt(horizon) + " s";
  rows.push_back({"RMS tracking error, FTSMC / SMC-DD (rad)", "FTSMC tracks more precisely (figs. 3–6)",
                  fmt(ft.result.metrics.rms_tracking_error) + " / " + fmt(dd.result.metrics.rms_tracking_error), track});
  rows.push_back({"convergence time |x1 − y_d| ≤ 0.005 rad for good, FTSMC / SMC-DD (s)", "FTSMC faster (fig. 3)",
                  fmt(settle_time(ft.result, "error", band)) + " / " + fmt(settle_time(dd.result, "error", band)), track});
  rows.push_back({"chattering: total variation of u, FTSMC / SMC-DD (N)", "FTSMC without chattering (figs. 4–5)",
                  fmt(total_variation(ft.result)) + " / " + fmt(total_variation(dd.result)),
                  track + "; not reproduced: both laws as written switch K/ĝ ≈ ±5 N (sign σ̂ with the ICD's 15 ms lag, "
                          "|σ| ≈ 0.05), the terminal term does not remove that; the paper's smooth FTSMC input "
                          "(fig. 5) needs something the paper does not state (a boundary layer, a filtered input)"});

  for (const auto& e : ft.result.metrics.estimation)
    if (e.monitor == "controller" && e.rms.size() == 2)
      rows.push_back({"ICD estimate error RMS (max) of x1, x2, FTSMC run (rad, rad/s)", "accurate estimate (figs. 7–8)",
                      fmt(e.rms[0], 3) + " (" + fmt(e.max_abs[0], 3) + "), " + fmt(e.rms[1], 3) + " (" + fmt(e.max_abs[1], 3) + ")",
                      "ω = 0.01, γ = (10, 15, 15), RK4 with 4 substeps per 1 ms sample; over the whole run, the reaching "
                      "transient included; the 15 ms lag and the chattering dominate"});

  // 3. Sliding-phase times: formulas (8), (32) against the sliding-phase ODE and a closed loop started
  // on the surface with the exact state.
  const double r = design.q / design.p, e10 = 0.5;
  const double ts_tsm = tsm_settling_time(design.p, design.q, design.beta, e10);
  const double ts_ftsm = ftsm_settling_time(design.p, design.q, design.alpha, design.beta, e10);
  rows.push_back({"sliding-phase time TSM (8), e1(0) = 0.5 (s)", "1.929", fmt(ts_tsm),
                  "sliding-phase ODE ė1 = −β⌈e1⌋^(q/p) (RK4, step ≤ 1e-4 s and ≤ 5 % of e1, to e1 < 1e-80): " + fmt(sliding_phase_time(0, design.beta, r, e10, 1e-4))});
  rows.push_back({"sliding-phase time FTSM (32), e1(0) = 0.5 (s)", "1.748", fmt(ts_ftsm),
                  "sliding-phase ODE ė1 = −α e1 − β⌈e1⌋^(q/p): " +
                      fmt(sliding_phase_time(design.alpha, design.beta, r, e10, 1e-4))});
  for (const std::string law : {"tsm", "ftsm"}) {
    const double alpha = law == "tsm" ? 0.0 : design.alpha;
    const double e20 = -alpha * e10 - design.beta * std::pow(e10, r);  // σ(0) = 0
    Run s = run(ctx, law + "_on_surface", pendulum_scenario(law, 4.0, th, 0.3, {e10, e20 + 0.1}, false));
    const double eps = 1e-3;
    const double formula_band = law == "tsm" ? ts_tsm - tsm_settling_time(design.p, design.q, design.beta, eps)
                                             : ts_ftsm - ftsm_settling_time(design.p, design.q, design.alpha, design.beta, eps);
    rows.push_back({"time to |e1| ≤ 0.001 from the surface, " + std::string(law == "tsm" ? "TSM" : "FTSM") + " (s)",
                    "formula matches simulation", fmt(settle_time(s.result, "error", eps)),
                    "closed loop with the exact state, Θ̂, d = 0.3 sin t, σ(0) = 0; the formula's time to the same band: " +
                        fmt(formula_band)});
  }

  // 4. Certified reaching phase: σσ̇ ≤ −η|σ| over the region, the true Θ within ±2 % of Θ̂, |d| ≤ L_d.
  const auto& ft_law = dynamic_cast<const PendulumSmcLaw&>(*ft.scenario.controller);
  ReachingCertificateOptions rco;
  const double sigma0 = terminal_sliding_variable(ft_law.params().constants(), 0.5, 0.0 - 0.1);
  auto reaching_row = [&](const std::string& name, const std::string& quantity, const PendulumSmcParams& lp,
                          bool bound) {
    std::vector<ReachingCertificate> sides;
    for (int side : {1, -1}) {
      const std::string file = "certificate_" + name + (side > 0 ? "_positive.json" : "_negative.json");
      const LoopProblem loop = pendulum_reaching_problem(lp, rco, side);
      write_file_atomic(ctx.path(file), certificate_file_text(loop));
      ctx.file(file);
      ctx.note("verifying " + file);
      sides.push_back(certify_reaching(loop, ctx.options.certify_boxes, 0, ctx.path(replay_file_name(file))));
      ctx.file(replay_file_name(file));
      ctx.report.extra[file] = verify_result_json(sides.back());
    }
    const bool proved = sides[0].result.status == verify::CertificateStatus::proved &&
                        sides[1].result.status == verify::CertificateStatus::proved;
    std::string note = "states e1, σ; V = σ²/2, q = (0, η = " + fmt(rco.eta) + "), so F = σσ̇ + η|σ|; region " +
                       fmt(lp.singular_floor) + " ≤ |e1| ≤ " + fmt(rco.e1_half_width) + " (two files, one per sign of e1), " +
                       fmt(rco.sigma_min) + " ≤ |σ| ≤ " + fmt(rco.sigma_half_width) + ", t over one period, |d| ≤ " +
                       fmt(lp.disturbance_bound) + ", true Θ within ±" + percent(rco.theta_spread) + " of Θ̂ = " +
                       theta_text(de.theta) + ", K = L_d + δ = " + fmt(lp.disturbance_bound + lp.delta) +
                       ", exact state; files certificate_" + name + "_{positive,negative}.json; replay: sliver check certificate_" +
                       name + "_positive.cert.json and certificate_" + name + "_negative.cert.json";
    if (bound)
      note += proved ? "; certified reaching-time bound (|σ(0)| − σ_min)/η = " + fmt((std::abs(sigma0) - rco.sigma_min) / rco.eta) +
                           " s from σ(0) = " + fmt(sigma0) + " (x(0) = (0.5, 0)) while the state stays in the region"
                     : "; no reaching-time bound without the proof";
    rows.push_back({quantity, "σσ̇ ≤ −δ|σ| argued by Lyapunov (nominal model)", reaching_verdict(sides[0], sides[1]), note});
  };
  reaching_row("ftsm_reaching", "certificate: FTSMC reaching condition σσ̇ ≤ −η|σ|", ft_law.params(), true);
  {
    Run reach = run(ctx, "ftsm_reaching", pendulum_scenario("ftsm", 2.0, th, 0.3, {0.5, 0.0}, false));
    rows.push_back({"reaching time |σ| ≤ 0.01, FTSMC with the exact state (s)", "—", fmt(reach.result.metrics.reaching_time),
                    "x(0) = (0.5, 0), d = 0.3 sin t, Θ̂; against the certified bound above"});
  }
  PendulumSmcParams weak = ft_law.params();
  weak.delta = -0.1;  // K = 0.2 < L_d = 0.3, asked with a small η: only the disturbance can break it
  rco.eta = 0.05;
  reaching_row("ftsm_weak_gain", "certificate: FTSMC reaching condition with K = 0.2 < L_d", weak, false);

  ctx.report.extra["theta_de"] = vec_json(de.theta);
  ctx.report.extra["theta_ls"] = vec_json(theta_ls);
  ctx.report.extra["best_J"] = de.criterion;
  ctx.report.extra["de_evaluations"] = de.de.evaluations;

  Figure tracking{"fig_tracking.png", {}, 2, 2, 1100, 700};
  tracking.panels = {panel("FTSMC: position", "rad", {line("ftsmc.csv", "t", "y_d", "y_d"), line("ftsmc.csv", "t", "x1", "x1")}),
                     panel("SMC-DD: position", "rad", {line("smc_dd.csv", "t", "y_d", "y_d"), line("smc_dd.csv", "t", "x1", "x1")}),
                     panel("FTSMC: speed and ICD estimate", "rad/s",
                           {line("ftsmc.csv", "t", "x2", "x2"), line("ftsmc.csv", "t", "x2_hat", "x2 (ICD)")}),
                     panel("tracking error", "rad",
                           {line("ftsmc.csv", "t", "error", "FTSMC"), line("smc_dd.csv", "t", "error", "SMC-DD")})};
  Figure control{"fig_control.png", {}, 2, 2, 1100, 700};
  control.panels = {panel("SMC-DD: control input", "N", {line("smc_dd.csv", "t", "u", "u")}),
                    panel("FTSMC: control input", "N", {line("ftsmc.csv", "t", "u", "u")}),
                    panel("sliding variable", "",
                          {line("ftsmc.csv", "t", "sigma", "FTSMC"), line("smc_dd.csv", "t", "sigma", "SMC-DD")}),
                    panel("FTSMC: f and its estimate", "rad/s^2", {line("ftsmc.csv", "t", "f_hat", "f(theta^, x^)")})};
  Figure conv{"fig_de_convergence.png", {}, 1, 1, 800, 500};
  PlotPanel cp = panel("DE: best identification criterion J", "J", {line("de_convergence.csv", "generation", "best_J", "best J")});
  cp.xlabel = "generation";
  cp.log_y = true;
  conv.panels = {cp};
  figures(ctx, {tracking, control, conv});
}

}  // namespace sliver::runtime
