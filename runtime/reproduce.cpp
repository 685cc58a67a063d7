#include "runtime/reproduce.hpp"

#include "runtime/reproduce_boundary_layer_cart.hpp"
#include "runtime/reproduce_context.hpp"
#include "runtime/reproduce_dnn.hpp"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <numbers>
#include <sstream>

#include "numerics/decimal.hpp"
#include "plants/adaptive_tutorial.hpp"
#include "runtime/adaptive_smc.hpp"
#include "runtime/builtin_problems.hpp"
#include "runtime/certificate.hpp"
#include "runtime/ismc_region.hpp"
#include "runtime/ismo_certificate.hpp"
#include "runtime/law_classical_smc.hpp"
#include "runtime/linear_tools.hpp"
#include "runtime/monte_carlo.hpp"
#include "runtime/observer_ismo.hpp"
#include "runtime/observer_least_squares.hpp"
#include "runtime/output.hpp"
#include "runtime/plant_adapters.hpp"
#include "runtime/reproduce_ftsmc_pendulum.hpp"
#include "runtime/reproduce_hosm.hpp"
#include "runtime/scenario.hpp"
#include "verify/paver.hpp"

namespace sliver::runtime {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

using Context = ReproduceContext;
using namespace repro;

// ---------------------------------------------------------------------------------------------
// 000: ISMC on the motor rig against state feedback and classical SMC.

json motor_base(double horizon) {
  return {{"plant", {{"name", "motor-rig"}}}, {"Ts", 1e-3}, {"horizon", horizon}, {"seed", 1},
          {"substeps", 4}, {"record_interval", 0.004}};
}

struct MotorGains {
  Eigen::Vector2d k;
  json Q = json::array({json::array({100.0, 0.0}), json::array({0.0, 1.0})});
  json q = json::array({0.1, 0.1});
};

MotorGains motor_gains() {
  MotorDesign d;
  MotorGains g;
  g.k = place_motor_feedback(d.alpha_nominal, d.beta_nominal, -15.0, -15.0);
  return g;
}

std::string vector_text(const std::vector<std::string>& v) {
  std::string out;
  for (const auto& x : v) out += (out.empty() ? "" : ", ") + format_double(decimal_nearest(x));
  return "[" + out + "]";
}

// Writes the loop's certificate file (its verify spec), runs the verifier in process on the same
// problem and adds the row "certificate: ..." with the verdict.
void certificate_row(Context& ctx, const std::string& file, const std::string& quantity, const LoopProblem& loop,
                     const std::string& region) {
  write_file_atomic(ctx.path(file), certificate_file_text(loop));
  ctx.file(file);
  ctx.note("verifying " + file);
  CertificateOptions o;
  o.max_boxes = ctx.options.certify_boxes;
  const std::string replay = replay_file_name(file);
  o.replay_file = ctx.path(replay);
  const Certificate c = certify_loop(loop, o);
  ctx.file(replay);
  ctx.report.extra[file] = certificate_json(c);
  ctx.report.rows.push_back({quantity, "— (the slides argue the design condition by construction)", verdict_text(c),
                             "region: " + region + "; q = " + vector_text(loop.problem.rates) + "; file " + file + "; replay: sliver check " + replay});
}

std::string state_feedback_region(const Scenario& sc) {
  const auto& plant = static_cast<const MotorRigPlant&>(*sc.plant).params();
  const MotorCertificateOptions o;
  return "|x1| ≤ " + format_double(o.state_half_width(0)) + " rad, |x2| ≤ " + format_double(o.state_half_width(1)) +
         " rad/s minus |x1| < " + format_double(o.exclude_half_width(0)) + ", |x2| < " +
         format_double(o.exclude_half_width(1)) + ", restricted to |kᵀx| ≤ " + format_double(plant.torque_limit) +
         " N·m (saturation: only states where the commanded torque is within the limit), all alpha, beta and "
         "friction T_S in [0, 2 T_S,nom]";
}

// The ISMC certificate: the region paving (the three-case rule by construction, the strip handed to the
// branch and bound, saturated boxes outside) and the branch and bound over the strip.
void ismc_certificate_row(Context& ctx, const Scenario& sc) {
  const auto& law = dynamic_cast<const IsmcLaw&>(*sc.controller);
  const std::string file = "certificate_ismc.json";
  const LoopProblem loop = sc.certificate();
  write_file_atomic(ctx.path(file), certificate_file_text(loop));
  ctx.file(file);
  ctx.note("verifying " + file + " and paving the region");
  CertificateOptions o;
  o.max_boxes = ctx.options.certify_boxes;
  const std::string replay = replay_file_name(file);
  o.replay_file = ctx.path(replay);
  const Certificate c = certify_loop(loop, o);
  ctx.file(replay);
  ctx.report.extra[file] = certificate_json(c);
  const IsmcRegion& region = *c.region;
  const IsmcRegionOptions ro;
  // The claim is on R (the commanded torque within the limit), which the three cases cover at every
  // point: proved once the strip is; the paving only measures R (an interval when boxes stay mixed).
  const bool proved = c.result.status == verify::CertificateStatus::proved && c.result.lyapunov;
  const std::string measure = "R = " + percent(region.in_region_lower()) +
                              (region.undetermined > 0 ? " to " + percent(region.in_region_upper()) : std::string()) +
                              " of the ê × t box (by construction " + percent(region.switching) + ", strip " +
                              percent(region.strip) + ", near 0 " + percent(region.near_zero) + "; saturated " +
                              percent(region.saturated) + ", membership undetermined " + percent(region.undetermined) +
                              ")";
  const std::string verdict =
      proved ? "proved on R, the states where the commanded torque is within ±3 N·m: " + measure +
                   "; strip by branch and bound: " + verdict_text(c)
             : verdict_text(c) + " for the strip; " + measure;
  const MotorCertificateOptions mo;
  const auto& ip = law.params();
  const std::string region_text =
      "R: estimate's tracking error |ê1| ≤ " + format_double(ro.error_half_width(0)) + " rad, |ê2| ≤ " +
      format_double(ro.error_half_width(1)) + " rad/s, t over one cycle, with |u_FF − kᵀx̂ + u_S + T_S,nom sign ω_d| ≤ 3 " +
      "N·m (saturation: only states where the commanded torque is within the limit); every true state x ∈ x̂ + [Δx_c] " +
      "(δ = " + format_double(ip.delta_xc(0)) + ", " + format_double(ip.delta_xc(1)) +
      "), all alpha, beta, friction T_S in [0, 2 T_S,nom]; where the rule is active by construction (up to x̃ = 0), " +
      "where it is off (u_S = 0, |(P x̃)_2| ≤ 2w) by branch and bound outside |x̃1| < " +
      format_double(mo.ismc_exclude_half_width(0)) + ", |x̃2| < " + format_double(mo.ismc_exclude_half_width(1)) +
      "; continuous-time law (the simulation samples it every Ts)";
  ctx.report.rows.push_back({"certificate: ISMC as it runs (three-case rule, [Δx_c], friction mismatch, torque limit)",
                             "— (the slides argue the design condition by construction)", verdict,
                             "region: " + region_text + "; q = " + vector_text(loop.problem.rates) + "; file " + file + "; replay: sliver check " + replay});
}

void ismc_motor(Context& ctx) {
  const MotorGains g = motor_gains();
  const MotorDesign design;
  const double lambda = 10.0;
  const double eta_worst = ClassicalSmcLaw::worst_case_gain(design, lambda, 0.0);
  json sf = motor_base(40.0), ismc = ismc_motor_scenario(), smc = motor_base(40.0);
  sf["law"] = {{"name", "state-feedback"}, {"k", vec_json(g.k)}, {"q", g.q}};
  smc["law"] = {{"name", "classical-smc"}, {"lambda", lambda}, {"eta", eta_worst}};
  Run r_sf = run(ctx, "state_feedback", sf);
  Run r_ismc = run(ctx, "ismc", ismc);
  Run r_smc = run(ctx, "classical_smc", smc);
  const Metrics& a = r_sf.result.metrics;
  const Metrics& b = r_ismc.result.metrics;
  const Metrics& c = r_smc.result.metrics;
  const double improvement = 1.0 - b.rms_tracking_error / a.rms_tracking_error;
  auto& rows = ctx.report.rows;
  const std::string sim = "simulated rig (J, d, T_S, noise in docs/runtime.md), 5 driving cycles, seed 1";
  rows.push_back({"angle RMS error, state feedback u = S·w − kᵀx̂ (rad)", "—", fmt(a.rms_tracking_error), sim});
  rows.push_back({"angle RMS error, ISMC (rad)", "—", fmt(b.rms_tracking_error), sim});
  rows.push_back({"angle-error improvement, ISMC vs state feedback", "55 %", percent(improvement),
                  "paper: experiment on the rig; sliver: simulation, nominal model 20 % (α) / 10 % (β) off; "
                  "the gap depends on that mismatch and on the unmodelled rig effects"});
  rows.push_back({"angle RMS error, classical SMC with a worst-case fixed η (rad)", "—", fmt(c.rms_tracking_error),
                  "s = 10·x̃1 + x̃2, η = " + fmt(eta_worst) + " N·m sized for the whole box (> torque limit 3 N·m)"});
  rows.push_back({"samples at the torque limit, ISMC / classical SMC",
                  "ISMC respects input limits better (qualitative)",
                  percent(b.saturated_fraction) + " / " + percent(c.saturated_fraction),
                  "one η_i per state, recomputed each sample, stays small where the state allows"});
  rows.push_back({"chattering TV(u)/s, ISMC / classical SMC (N·m/s)", "— (qualitative)",
                  fmt(b.chattering_index) + " / " + fmt(c.chattering_index), "total variation of the applied torque per second"});
  rows.push_back({"max |u| commanded, ISMC / classical SMC (N·m)", "—",
                  fmt(b.max_abs_command) + " / " + fmt(c.max_abs_command),
                  "ISMC's η ∝ 1/[M] grows without bound at the boundary layer edge; the torque is saturated at ±3"});
  certificate_row(ctx, "certificate_state_feedback.json", "certificate: state feedback u = −kᵀx with the robust P",
                  r_sf.scenario.certificate(), state_feedback_region(r_sf.scenario));
  ismc_certificate_row(ctx, r_ismc.scenario);
  ctx.report.extra["eta_classical"] = eta_worst;
  ctx.report.extra["k"] = vec_json(g.k);

  const std::string s = "state_feedback.csv", i = "ismc.csv", m = "classical_smc.csv";
  Figure angle{"fig_angle_smc_vs_ismc.png", {}, 2, 2, 1100, 700};
  angle.panels = {panel("common SMC: angle", "rad", {line(m, "t", "phi_d", "desired"), line(m, "t", "phi", "measured")}),
                  panel("interval SMC: angle", "rad", {line(i, "t", "phi_d", "desired"), line(i, "t", "phi", "measured")}),
                  panel("common SMC: angle error", "rad", {line(m, "t", "error", "phi - phi_d")}),
                  panel("interval SMC: angle error", "rad", {line(i, "t", "error", "phi - phi_d")})};
  Figure velocity{"fig_velocity_smc_vs_ismc.png", {}, 2, 2, 1100, 700};
  velocity.panels = {
      panel("common SMC: angular velocity", "rad/s",
            {line(m, "t", "omega_d", "desired"), line(m, "t", "omega_hat", "estimated"), line(m, "t", "omega", "true")}),
      panel("interval SMC: angular velocity", "rad/s",
            {line(i, "t", "omega_d", "desired"), line(i, "t", "omega_hat", "estimated"), line(i, "t", "omega", "true")}),
      panel("common SMC: velocity error", "rad/s", {line(m, "t", diff("omega", "omega_d"), "omega - omega_d")}),
      panel("interval SMC: velocity error", "rad/s", {line(i, "t", diff("omega", "omega_d"), "omega - omega_d")})};
  Figure experiment{"fig_ismc_vs_state_feedback.png", {}, 1, 2, 1100, 420};
  experiment.panels = {
      panel("ISMC: desired and measured angle", "rad", {line(i, "t", "phi_d", "desired"), line(i, "t", "phi", "measured")}),
      panel("angle deviation", "rad", {line(s, "t", "error", "state feedback"), line(i, "t", "error", "ISMC")})};
  Figure input{"fig_input.png", {}, 4, 1, 1000, 1000};
  input.panels = {panel("classical SMC: applied torque", "N m", {line(m, "t", "u", "classical SMC")}),
                  panel("ISMC: applied torque", "N m", {line(i, "t", "u", "ISMC"), line(s, "t", "u", "state feedback")}),
                  panel("ISMC switching amplitudes (clipped view)", "N m",
                        {line(i, "t", "eta1", "eta 1"), line(i, "t", "eta2", "eta 2")}),
                  panel("ISMC switching input (clipped view)", "N m", {line(i, "t", "u_s", "u S")})};
  input.panels[2].y_range = std::make_pair(-10.0, 10.0);
  input.panels[3].y_range = std::make_pair(-10.0, 10.0);
  figures(ctx, {angle, velocity, experiment, input});
}

}  // namespace

json ismc_motor_scenario() {
  const MotorGains g = motor_gains();
  json ismc = motor_base(40.0);
  ismc["law"] = {{"name", "ismc"},  {"k", vec_json(g.k)}, {"q", g.q}, {"Q", g.Q},
                 {"epsilon", 0.01}, {"delta_xc", json::array({1e-3, 0.05})}};
  return ismc;
}

namespace {

// ---------------------------------------------------------------------------------------------
// 000: ISMO against the least-squares baseline.

// The ISMO certificate: the region paving of the observer's variables (the three-case rule by
// construction where h_s is unclipped, the strip where h_s = 0 handed to the branch and bound) and the
// branch and bound over the strip; "proved" only when both halves cover the whole stated region.
void ismo_certificate_row(Context& ctx, const Scenario& sc, const IsmoMonitor& ismo) {
  const std::string file = "certificate_ismo.json";
  const auto& plant = static_cast<const MotorRigPlant&>(*sc.plant).params();
  const IsmoCertificateOptions io;
  const double ts = sc.options.sample_time;
  const LoopProblem loop = ismo_problem(ismo.design(), plant, ismo.params(), ismo.gains(), ts, io);
  write_file_atomic(ctx.path(file), certificate_file_text(loop));
  ctx.file(file);
  ctx.note("verifying " + file + " and paving the region");
  CertificateOptions o;
  o.max_boxes = ctx.options.certify_boxes;
  const std::string replay = replay_file_name(file);
  o.replay_file = ctx.path(replay);
  const Certificate c = certify_loop(loop, o);
  ctx.file(replay);
  nlohmann::json j = certificate_json(c);
  j["H_p"] = vec_json(ismo.Hp());
  j["observer_margin"] = ismo.gains().margin;
  ctx.report.extra[file] = j;
  const IsmoRegion& region = *c.ismo_region;
  const auto status = c.result.status;
  const std::string parts = "rule by construction " + percent(region.switching) + ", strip (h_s = 0) by branch and bound " +
                            percent(region.strip) + ": " + verdict_text(c) + "; h_s clipped " +
                            percent(region.clipped) + ", undecided " + percent(region.undecided);
  std::string verdict;
  if (status == verify::CertificateStatus::refuted)
    verdict = "refuted: the condition fails in the strip where the rule sets h_s = 0 (" + parts + ")";
  else if (status == verify::CertificateStatus::proved && c.result.lyapunov && region.whole())
    verdict = "proved on the whole stated region (" + parts + ")";
  else
    verdict = "unknown: covered " + percent(region.covered()) + " of the observer box (" + parts + ")";
  const auto& p = ismo.params();
  const IsmoBox box = ismo_region_box(ismo.design(), plant, io);
  const std::string region_text =
      "observer variables |e_m| ≤ " + format_double(io.output_error_half_width) + " rad, ω̂ ∈ [" +
      format_double(io.omega_hat_range(0)) + ", " + format_double(io.omega_hat_range(1)) + "] rad/s, α̂, β̂ in the box, u ∈ [" +
      format_double(box[4].lower()) + ", " + format_double(box[4].upper()) +
      "] N·m (the observer is fed the applied torque: saturation is inside), sign ω_d ∈ [0, 1]; true errors e1 ∈ e_m ± " +
      format_double(p.delta_y) + ", |e2| ≤ " + format_double(p.delta_e2) +
      "; all alpha, beta, friction T_S in [0, 2 T_S,nom]; robust H_p = [" + format_double(ismo.Hp()(0)) + ", " +
      format_double(ismo.Hp()(1)) + "]; strip problem outside |e1| < 2 δ_y, |e2| < " + format_double(io.strip_exclude_e2) +
      "; continuous-time condition L V < −q|e1| (the simulation samples the law every Ts)";
  ctx.report.rows.push_back({"certificate: ISMO as it runs (robust H_p, three-case rule for h_s with its clipping, "
                             "[Δy_m], [Δx_e,2], friction mismatch, G = [G_p, −H_p G_m])",
                             "— (the slides argue the design condition by construction)", verdict,
                             "region: " + region_text + "; q = " + vector_text(loop.problem.rates) + "; file " + file + "; replay: sliver check " + replay});
}

void ismo_motor(Context& ctx) {
  const MotorGains g = motor_gains();
  json sc = motor_base(40.0);
  sc["law"] = {{"name", "state-feedback"}, {"k", vec_json(g.k)}, {"q", g.q}};
  sc["monitors"] = json::array({json{{"name", "ismo"}}, json{{"name", "least-squares"}}});
  double active = 0, alpha_sum = 0, beta_sum = 0, last_n = 0;
  IsmoMonitor* ismo = nullptr;
  Run r = run(ctx, "ismo", sc, [&](Scenario& s) {
    ismo = dynamic_cast<IsmoMonitor*>(s.monitors.at(0).get());
    s.options.on_sample = [&, period = 8.0, horizon = 40.0](double t, const double*, double) {
      if (ismo->last_h_s() > 0) active += 1;
      if (t >= horizon - period) {
        alpha_sum += ismo->alpha_hat();
        beta_sum += ismo->beta_hat();
        last_n += 1;
      }
    };
  });
  const auto* lsq = dynamic_cast<LeastSquaresMonitor*>(r.scenario.monitors.at(1).get());
  const EstimationError* e_ismo = nullptr;
  const EstimationError* e_lsq = nullptr;
  for (const auto& e : r.result.metrics.estimation) {
    if (e.monitor == "ismo") e_ismo = &e;
    if (e.monitor == "lsq") e_lsq = &e;
  }
  auto& rows = ctx.report.rows;
  const std::string units = "paper: rig experiment, units of the table not stated; sliver: rad, rad/s (simulation)";
  rows.push_back({"RMS error x1 (angle), least squares once per cycle", "2730", fmt(e_lsq->rms[0]), units});
  rows.push_back({"RMS error x1 (angle), ISMO", "261.36", fmt(e_ismo->rms[0]), units});
  rows.push_back({"x1 improvement, ISMO vs least squares", "90.43 %", percent(1.0 - e_ismo->rms[0] / e_lsq->rms[0]),
                  "same data, both start from the nominal model (α, β) = (−0.8, 55)"});
  rows.push_back({"RMS error x2 (velocity), least squares", "4.79", fmt(e_lsq->rms[1]), units});
  rows.push_back({"RMS error x2 (velocity), ISMO", "4.51", fmt(e_ismo->rms[1]), units});
  rows.push_back({"x2 improvement, ISMO vs least squares", "5.85 %", percent(1.0 - e_ismo->rms[1] / e_lsq->rms[1]), ""});
  rows.push_back({"α estimate (true −1): ISMO mean over the last cycle / least squares",
                  "converges inside [α] = [−1.5, 4.5] (figure)", fmt(alpha_sum / last_n) + " / " + fmt(lsq->alpha_hat()),
                  "ISMO appends α, β as states (normalised gradient on the equivalent injection)"});
  rows.push_back({"β estimate (true 50): ISMO / least squares", "converges inside [β] = [30, 90] (figure)",
                  fmt(beta_sum / last_n) + " / " + fmt(lsq->beta_hat()), ""});
  rows.push_back({"samples with h_s > 0 (sliding injection active)", "—",
                  percent(active / static_cast<double>(r.result.steps)),
                  "h_s = 0 while [e_m] = e_m ± 3σ contains 0 (three-case rule)"});
  certificate_row(ctx, "certificate_state_feedback.json", "certificate: state feedback u = −kᵀx with the robust P",
                  r.scenario.certificate(), state_feedback_region(r.scenario));
  ismo_certificate_row(ctx, r.scenario, *ismo);
  const std::string f = "ismo.csv";
  Figure states{"fig_state_estimation.png", {}, 2, 1, 1000, 700};
  states.panels = {
      panel("angle estimation error", "rad",
            {line(f, "t", diff("phi", "lsq.phi_hat"), "least squares"), line(f, "t", diff("phi", "ismo.phi_hat"), "ISMO")}),
      panel("velocity estimation error", "rad/s",
            {line(f, "t", diff("omega", "lsq.omega_hat"), "least squares"),
             line(f, "t", diff("omega", "ismo.omega_hat"), "ISMO")})};
  Figure params{"fig_parameter_estimation.png", {}, 2, 1, 1000, 700};
  params.panels = {panel("alpha estimate, [alpha] = [-1.5, 4.5]", "1/s",
                         {line(f, "t", "ismo.alpha_hat", "ISMO"), line(f, "t", "lsq.alpha_hat", "least squares"),
                          line(f, "t", "(-1.0)", "true")}),
                   panel("beta estimate, [beta] = [30, 90]", "1/(kg m^2)",
                         {line(f, "t", "ismo.beta_hat", "ISMO"), line(f, "t", "lsq.beta_hat", "least squares"),
                          line(f, "t", "(50.0)", "true")})};
  figures(ctx, {states, params});
}

// ---------------------------------------------------------------------------------------------
// 000: the Itô scalar example.

struct PaverThreshold {
  double lo = 0, hi = 0;
  std::size_t boxes = 0;
};

// Paves p over [0, 2] for the model's problem (x in [−10, 10] minus (−0.01, 0.01), V = x²/2): lo is
// the end of the certified run from p = 0, hi the smallest p >= lo with a witness of failure.
PaverThreshold ito_threshold_by_paving(Context& ctx) {
  ctx.note("paving p");
  const verify::ItoProblem problem = ito_scalar_problem("0", "2");
  const verify::CompiledCondition condition = verify::compile_condition(problem);
  verify::PaveOptions o;
  o.paved = {problem.states.size()};  // p, the only parameter
  o.tolerance = 1e-3;
  o.min_width = problem.min_width;
  o.quiet = true;
  verify::PaveResult r = verify::pave_parameters(problem, condition, o);
  std::sort(r.boxes.begin(), r.boxes.end(),
            [](const verify::PavedBox& a, const verify::PavedBox& b) { return a.box[0].lower() < b.box[0].lower(); });
  PaverThreshold t;
  t.boxes = r.boxes.size();
  t.hi = 2.0;
  bool run = true;
  for (const auto& b : r.boxes) {
    if (run && b.cls == verify::PaveClass::certified && b.box[0].lower() <= t.lo) t.lo = b.box[0].upper();
    else run = false;
    // A refuted box holds a witness at one point (or, flagged, at all of its points).
    if (b.cls == verify::PaveClass::refuted && b.witness) {
      const double p = b.witness_for_whole_box ? b.box[0].lower() : b.witness->point[o.paved[0]];
      if (p >= t.lo) t.hi = std::min(t.hi, p);
    }
  }
  return t;
}

void ito_scalar(Context& ctx) {
  const std::vector<double> ps = {1.0, 1.2, 1.3, 1.4, 1.45, 1.5, 1.6, 1.8};
  const std::size_t paths = 100000;
  SimOptions o;
  o.sample_time = 1e-3;
  o.horizon = 0.25;
  o.substeps = 1;
  o.seed = 1;
  std::vector<MeanSquareResult> results;
  std::vector<double> rates, errors;
  for (double p : ps) {
    ctx.note("Monte Carlo p = " + fmt(p));
    ItoScalarPlant plant(plants::ItoScalarParams{p, 1.0});
    results.push_back(monte_carlo_mean_square(plant, [] { return std::make_unique<ZeroController>(); }, o, paths));
    const auto& r = results.back();
    rates.push_back(mean_square_growth_rate(r, 0.0, o.horizon));
    errors.push_back(r.std_error.back() / r.mean_square.back() / r.t.back());
  }
  // CSVs: E[x²](t) per p, and the rates.
  std::ostringstream ms;
  ms << "t";
  for (double p : ps) ms << ",p" << format_double(p);
  ms << "\n";
  for (std::size_t k = 0; k < results[0].t.size(); ++k) {
    ms << format_double(results[0].t[k]);
    for (const auto& r : results) ms << "," << format_double(r.mean_square[k]);
    ms << "\n";
  }
  write_file_atomic(ctx.path("ito_mean_square.csv"), ms.str());
  ctx.file("ito_mean_square.csv");
  const double h = o.sample_time;
  const double rk4 = 1.0 - h + h * h / 2.0 - h * h * h / 6.0 + h * h * h * h / 24.0;
  std::ostringstream rs;
  rs << "p,mc_rate,mc_stderr,analytic_rate,discrete_rate\n";
  for (std::size_t i = 0; i < ps.size(); ++i) {
    const double discrete = std::log(rk4 * rk4 + ps[i] * ps[i] * h) / h;
    rs << format_double(ps[i]) << "," << format_double(rates[i]) << "," << format_double(errors[i]) << ","
       << format_double(ps[i] * ps[i] - 2.0) << "," << format_double(discrete) << "\n";
  }
  write_file_atomic(ctx.path("ito_rates.csv"), rs.str());
  ctx.file("ito_rates.csv");
  // Zero crossing of the Monte-Carlo rate.
  double threshold = std::nan("");
  for (std::size_t i = 0; i + 1 < ps.size(); ++i)
    if (rates[i] < 0 && rates[i + 1] >= 0)
      threshold = ps[i] + (ps[i + 1] - ps[i]) * (-rates[i]) / (rates[i + 1] - rates[i]);
  auto& rows = ctx.report.rows;
  const std::string mc = std::to_string(paths) + " paths, Euler–Maruyama (RK4 drift), h = 1e-3 s, t ≤ 0.25 s, seed 1";
  rows.push_back({"threshold |p| from the Monte-Carlo rate (zero crossing)", "√2 = 1.41421", fmt(threshold, 4), mc});
  for (std::size_t i = 0; i < ps.size(); ++i)
    rows.push_back({"d ln E[x²]/dt at p = " + fmt(ps[i]), fmt(ps[i] * ps[i] - 2.0, 4) + (ps[i] * ps[i] < 2 ? " (stable)" : " (unstable)"),
                    fmt(rates[i], 4) + " ± " + fmt(2.0 * errors[i], 2),
                    i == 0 ? "paper column: p² − 2 from L V; ± two standard errors" : ""});
  const PaverThreshold paved = ito_threshold_by_paving(ctx);
  rows.push_back({"threshold |p| from paving p over [0, 2] (verifier)", "√2 = 1.41421 (L V = −x²(1 − p²/2))",
                  "in [" + format_double(paved.lo) + ", " + format_double(paved.hi) + "]",
                  "[lo, hi]: certified for every p in [0, lo], a witness of failure at p = hi; tolerance 1e-3, " +
                      std::to_string(paved.boxes) + " parameter boxes"});
  ctx.report.extra["paved_threshold"] = {paved.lo, paved.hi};
  ctx.report.extra["paths"] = paths;
  ctx.report.extra["mc_threshold"] = number_or_null(threshold);
  Figure fig{"fig_mean_square.png", {}, 1, 2, 1100, 450};
  PlotPanel left = panel("E[x^2](t), Monte Carlo", "E[x^2]", {});
  left.log_y = true;
  for (double p : ps) left.series.push_back(line("ito_mean_square.csv", "t", "p" + format_double(p), "p = " + fmt(p)));
  PlotPanel right;
  right.title = "mean-square growth rate";
  right.xlabel = "p";
  right.ylabel = "d ln E[x^2]/dt";
  right.series = {PlotSeries{"ito_rates.csv", "p", "mc_rate", "Monte Carlo", "linespoints"},
                  PlotSeries{"ito_rates.csv", "p", "analytic_rate", "p^2 - 2", "lines"},
                  PlotSeries{"ito_rates.csv", "p", "(0)", "", "lines"}};
  fig.panels = {left, right};
  figures(ctx, {fig});
}

// ---------------------------------------------------------------------------------------------
// 004: tutorial σ̇ = Ψ(t) + u.

// The gain-versus-perturbation ratios are taken once the initial reaching transient is over.
constexpr double kSteadyFrom = 10.0;

struct AdaptiveStats {
  bool reached = false;
  double reach_time = std::nan("");
  double max_sigma = 0, max_sigma_over_eps = 0, max_eps = 0;
  double int_k = 0, int_psi = 0, max_over = -1e300;
  double k_at_100 = std::nan(""), k_end = 0;
};

json tutorial_scenario(const json& law) {
  return {{"plant", {{"name", "adaptive-tutorial"}}}, {"law", law}, {"Ts", 1e-4}, {"horizon", 300.0},
          {"substeps", 1}, {"seed", 1}, {"record_interval", 0.01}};
}

Run run_adaptive(Context& ctx, const std::string& name, const json& scenario, AdaptiveStats& st,
                 const std::function<double(double)>& psi) {
  return run(ctx, name, scenario, [&st, psi](Scenario& s) {
    auto* law = dynamic_cast<AdaptiveSmcController*>(s.controller.get());
    const double ts = s.options.sample_time;
    s.options.on_sample = [&st, law, ts, psi](double t, const double*, double) {
      const double sigma = std::abs(law->sliding_variable()), eps = law->epsilon(), k = law->gain();
      if (!st.reached && sigma <= eps) {
        st.reached = true;
        st.reach_time = t;
      }
      if (std::isnan(st.k_at_100) && t >= 100.0) st.k_at_100 = k;
      st.k_end = k;
      if (!st.reached) return;
      st.max_sigma = std::max(st.max_sigma, sigma);
      if (eps > 0) st.max_sigma_over_eps = std::max(st.max_sigma_over_eps, sigma / eps);
      st.max_eps = std::max(st.max_eps, eps);
      if (psi && t >= kSteadyFrom) {
        const double a = std::abs(psi(t));
        st.int_k += k * ts;
        st.int_psi += a * ts;
        st.max_over = std::max(st.max_over, k - a);
      }
    };
  });
}

void adaptive_tutorial(Context& ctx) {
  const plants::AdaptiveTutorialParams tp;
  auto psi = [tp](double t) { return plants::tutorial_psi(tp, t); };
  AdaptiveStats s1, s2, sh, sl;
  const double k_bar = 1000.0, mu = 0.1;
  run_adaptive(ctx, "algorithm1",
               tutorial_scenario({{"name", "plestan-1"}, {"K0", 10}, {"Kbar1", 1000}, {"Kbar3", 1}, {"Tf", 0.1}}), s1, psi);
  run_adaptive(ctx, "algorithm2", tutorial_scenario({{"name", "plestan-2"}, {"K0", 10}, {"Kbar", k_bar}, {"mu", mu}}),
               s2, psi);
  run_adaptive(ctx, "huang", tutorial_scenario({{"name", "huang"}, {"K0", 10}, {"Kbar", k_bar}}), sh, psi);
  run_adaptive(ctx, "lee_utkin", tutorial_scenario({{"name", "lee-utkin"}, {"Kbar", 400}, {"K1", 1}, {"lambda", 0.1}}),
               sl, psi);
  const double psi_max = tp.psi_bound();
  const double delta = std::sqrt(s2.max_eps * s2.max_eps + psi_max * psi_max / (k_bar * tp.gamma));
  const double huang_rate = std::log(sh.k_end / sh.k_at_100) / 200.0;
  auto& rows = ctx.report.rows;
  const std::string sim = "Te = 1e-4 s, 300 s, Ψ(t) = 100 + 150 sin(2πt/100) + 50 sin(2πt/20) (Ψ_M = 300)";
  rows.push_back({"reaching time |σ| ≤ ε, Alg. 1 / Alg. 2 (s)", "— (σ(0) = 10, fast in figs. 2–3)",
                  fmt(s1.reach_time) + " / " + fmt(s2.reach_time), sim});
  rows.push_back({"over-estimation ∫K dt / ∫|Ψ| dt over 10–300 s, Alg. 1", "≈ 1: K follows |Ψ| (fig. 2)",
                  fmt(s1.int_k / s1.int_psi), "paper figures are simulations of the same tutorial with their Ψ"});
  rows.push_back({"over-estimation ∫K dt / ∫|Ψ| dt over 10–300 s, Alg. 2", "≈ 1: K follows |Ψ| (fig. 3)",
                  fmt(s2.int_k / s2.int_psi), ""});
  rows.push_back({"max (K − |Ψ|) over 10–300 s, Alg. 1 / Alg. 2", "—", fmt(s1.max_over) + " / " + fmt(s2.max_over),
                  "largest gain excess over the perturbation"});
  rows.push_back({"Alg. 2 accuracy: max |σ| after reaching vs δ = √(ε² + Ψ_M²/(K̄Γ_m))", "|σ| ≤ δ (real sliding)",
                  fmt(s2.max_sigma) + " ≤ " + fmt(delta), "δ uses the largest ε(t) = 2K(t)Te after reaching"});
  rows.push_back({"Alg. 2: max |σ| / ε(t) after reaching", "fig. 3 zoom: σ within ±ε(t), |ε| ≤ 0.06",
                  fmt(s2.max_sigma_over_eps) + " (max ε = " + fmt(s2.max_eps) + ")", ""});
  rows.push_back({"Huang K(300 s) vs Alg. 2 K(300 s)", "Huang's gain grows forever in real sliding",
                  fmt(sh.k_end) + " vs " + fmt(s2.k_end),
                  "K̇ = K̄|σ| with |σ| ~ K·Te in discrete time: exponential growth"});
  rows.push_back({"Huang d ln K/dt over 100–300 s (1/s)", "> 0 (no decrease possible)", fmt(huang_rate), ""});
  rows.push_back({"over-estimation ∫K/∫|Ψ| over 10–300 s, Lee & Utkin (K̄ = 400 > Ψ_M)", "needs the bound of Ψ",
                  fmt(sl.int_k / sl.int_psi), "K = K̄|τ| + K1, λ = 0.1 s"});
  ctx.report.extra["delta"] = delta;
  auto fig = [&](const std::string& png, const std::string& csv, const std::string& title) {
    Figure f{png, {}, 2, 2, 1100, 750};
    PlotPanel zoom = panel(title + ": zoom on sigma and +-epsilon", "",
                           {line(csv, "t", "sigma", "sigma"), line(csv, "t", "epsilon", "epsilon"),
                            line(csv, "t", "(-" + col("epsilon") + ")", "-epsilon")});
    zoom.y_range = std::make_pair(-0.08, 0.08);
    f.panels = {panel(title + ": sliding variable", "sigma", {line(csv, "t", "sigma", "sigma")}), zoom,
                panel(title + ": control input", "u", {line(csv, "t", "u", "u")}),
                panel(title + ": gain and perturbation", "",
                      {line(csv, "t", "K", "K(t)"), line(csv, "t", "psi", "Psi(t)")})};
    return f;
  };
  Figure cmp{"fig_gain_huang_vs_plestan.png", {}, 1, 1, 1000, 500};
  PlotPanel p = panel("adaptive gains against |Psi(t)|", "K",
                      {line("huang.csv", "t", "K", "Huang et al. 2008"), line("lee_utkin.csv", "t", "K", "Lee & Utkin 2007"),
                       line("algorithm1.csv", "t", "K", "Algorithm 1"), line("algorithm2.csv", "t", "K", "Algorithm 2"),
                       line("algorithm2.csv", "t", "(abs(" + col("psi") + "))", "|Psi|")});
  p.log_y = true;
  cmp.panels = {p};
  figures(ctx, {fig("fig2_algorithm1.png", "algorithm1.csv", "Algorithm 1"),
                fig("fig3_algorithm2.png", "algorithm2.csv", "Algorithm 2"), cmp});
}

// ---------------------------------------------------------------------------------------------
// 004: electropneumatic actuator.

void adaptive_pneumatic(Context& ctx) {
  auto scenario = [](const json& law) {
    return json{{"plant", {{"name", "electropneumatic"}}}, {"law", law}, {"Ts", 1e-3}, {"horizon", 6.0},
                {"substeps", 20}, {"seed", 1}, {"record_interval", 0.001}};
  };
  AdaptiveStats s1, s2;
  const Run r1 = run_adaptive(ctx, "algorithm1",
                              scenario({{"name", "plestan-1"}, {"K0", 1}, {"Kbar1", 50}, {"Kbar3", 1}, {"Tf", 0.1},
                                        {"surface_lambda", 33}, {"epsilon_factor", 4}}),
                              s1, {});
  const Run r2 = run_adaptive(ctx, "algorithm2",
                              scenario({{"name", "plestan-2"}, {"K0", 1}, {"Kbar", 250}, {"mu", 0.1},
                                        {"surface_lambda", 33}, {"epsilon_factor", 4}}),
                              s2, {});
  auto max_col = [](const SimResult& r, const std::string& name) {
    const auto it = std::find(r.columns.begin(), r.columns.end(), name);
    const std::size_t c = static_cast<std::size_t>(it - r.columns.begin()), w = r.columns.size();
    double m = 0;
    for (std::size_t i = 0; i < r.row_count(); ++i) m = std::max(m, std::abs(r.rows[i * w + c]));
    return m;
  };
  const Metrics& a = r1.result.metrics;
  const Metrics& b = r2.result.metrics;
  auto& rows = ctx.report.rows;
  const std::string plant =
      "plant differs from the paper's: ISO 6358 orifice flows, 32 mm bore, load 47 kg vs nominal 17 kg, flows −15 %";
  rows.push_back({"position RMS error, Alg. 1 / Alg. 2 (m)", "— (figs. 6–7: tracking visually exact)",
                  fmt(a.rms_tracking_error) + " / " + fmt(b.rms_tracking_error), plant});
  rows.push_back({"max position error, Alg. 1 / Alg. 2 (m)", "—",
                  fmt(a.max_tracking_error) + " / " + fmt(b.max_tracking_error), "over the whole run, reaching included"});
  rows.push_back({"max gain K, Alg. 1 / Alg. 2", "≈ 400 / ≈ 1000 (fig. 6 / fig. 7 axis ranges)",
                  fmt(max_col(r1.result, "K")) + " / " + fmt(max_col(r2.result, "K")),
                  "paper: Alg. 2 rises higher and decays towards Alg. 1's level; absolute values plant-specific"});
  rows.push_back({"final gain K(6 s), Alg. 1 / Alg. 2", "similar levels at the end (fig. 6–7)",
                  fmt(s1.k_end) + " / " + fmt(s2.k_end), ""});
  rows.push_back({"max |u| (V), Alg. 1 / Alg. 2", "within ±10 V (figs. 6–7)",
                  fmt(a.max_abs_input) + " / " + fmt(b.max_abs_input), "servodistributor saturation ±10 V"});
  rows.push_back({"chattering TV(u)/s, Alg. 1 / Alg. 2 (V/s)", "—",
                  fmt(a.chattering_index) + " / " + fmt(b.chattering_index), ""});
  rows.push_back({"reaching time |σ| ≤ ε, Alg. 1 / Alg. 2 (s)", "—", fmt(s1.reach_time) + " / " + fmt(s2.reach_time),
                  "σ = λ²e + 2λė + ë, λ = 33, ε = 4K·Te"});
  auto fig = [](const std::string& png, const std::string& csv, const std::string& title) {
    Figure f{png, {}, 3, 1, 1000, 850};
    f.panels = {panel(title + ": position", "m", {line(csv, "t", "y", "current"), line(csv, "t", "y_d", "desired")}),
                panel(title + ": control input", "V", {line(csv, "t", "u", "u")}),
                panel(title + ": control gain", "K", {line(csv, "t", "K", "K")})};
    return f;
  };
  figures(ctx, {fig("fig6_algorithm1.png", "algorithm1.csv", "Algorithm 1"),
                fig("fig7_algorithm2.png", "algorithm2.csv", "Algorithm 2")});
}

}  // namespace

namespace {

using Experiment = void (*)(Context&);

// In the order `reproduce all` runs them.
const std::vector<std::pair<std::string, Experiment>>& experiments() {
  static const std::vector<std::pair<std::string, Experiment>> e = {
      {"ismc-motor", ismc_motor},
      {"ismo-motor", ismo_motor},
      {"ito-scalar", ito_scalar},
      {"adaptive-tutorial", adaptive_tutorial},
      {"adaptive-pneumatic", adaptive_pneumatic},
      {"boundary-layer-cart", reproduce_boundary_layer_cart},
      {"ftsmc-pendulum", reproduce_ftsmc_pendulum},
      {"hosm-differentiator", reproduce_hosm_differentiator},
      {"hosm-controllers", reproduce_hosm_controllers},
      {"dnn-furuta", reproduce_dnn_furuta},
      {"dnn-ozonation", reproduce_dnn_ozonation},
  };
  return e;
}

}  // namespace

const std::vector<std::string>& reproduce_names() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> n;
    for (const auto& [name, run] : experiments()) n.push_back(name);
    return n;
  }();
  return names;
}

bool is_reproduce_name(const std::string& name) {
  for (const auto& n : reproduce_names())
    if (n == name) return true;
  return false;
}

ReproduceReport reproduce(const std::string& name, const std::string& directory, const ReproduceOptions& options) {
  if (!is_reproduce_name(name)) throw ScenarioError("unknown experiment \"" + name + "\"");
  std::error_code ec;
  fs::create_directories(directory, ec);
  if (ec || !fs::is_directory(directory)) throw std::runtime_error("cannot create output directory " + directory);
  ReproduceReport report;
  report.experiment = name;
  Context ctx{directory, options, report};
  for (const auto& [n, experiment] : experiments())
    if (n == name) experiment(ctx);
  report.files.push_back("summary.json");
  write_file_atomic(ctx.path("summary.json"), report_json(report).dump(2) + "\n");
  return report;
}

std::string format_table(const ReproduceReport& r) {
  // Markdown: a '|' inside a cell (|σ|, |Ψ|) is escaped so the table keeps its four columns.
  auto cell = [](const std::string& s) {
    std::string out;
    for (char c : s) {
      if (c == '|') out += '\\';
      out += c;
    }
    return out;
  };
  std::ostringstream out;
  out << "## " << r.experiment << "\n\n| quantity | paper | sliver | note |\n|---|---|---|---|\n";
  for (const auto& row : r.rows)
    out << "| " << cell(row.quantity) << " | " << cell(row.paper) << " | " << cell(row.sliver) << " | "
        << cell(row.note) << " |\n";
  return out.str();
}

json report_json(const ReproduceReport& r) {
  json j;
  j["experiment"] = r.experiment;
  j["rows"] = json::array();
  for (const auto& row : r.rows)
    j["rows"].push_back({{"quantity", row.quantity}, {"paper", row.paper}, {"sliver", row.sliver}, {"note", row.note}});
  j["runs"] = r.runs;
  if (!r.extra.empty()) j["details"] = r.extra;
  j["files"] = r.files;
  if (!r.warnings.empty()) j["warnings"] = r.warnings;
  return j;
}

}  // namespace sliver::runtime
