// hosm-controllers: Levant's r-th order controllers (r = 1..4) on S^(r) = d(t) + u fed by the
// differentiator of order r − 1 (both discretisations), and super-twisting on Ṡ = u + d(t): finite-time
// convergence and the accuracy |S^(i)| ∝ τ^{r−i} (fitted slopes beside the theory), then the verified
// super-twisting certificates (quadratic and quartic forms in ζ) for Levant's setting, a certified pair
// and an unstable pair, the gain pavings with both families, and the necessary and sufficient
// boundary beside the smallest k1 each certificate reaches.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include "numerics/decimal.hpp"
#include "numerics/json_decimal.hpp"
#include "runtime/certificate.hpp"
#include "runtime/law_levant.hpp"
#include "runtime/law_super_twisting.hpp"
#include "runtime/plant_integrator_chain.hpp"
#include "runtime/output_set.hpp"
#include "runtime/reproduce_hosm.hpp"
#include "runtime/super_twisting_boundary.hpp"
#include "runtime/super_twisting_paving.hpp"
#include "runtime/super_twisting_certificate.hpp"
#include "verify/certificate_bundle.hpp"
#include "verify/certificate_json.hpp"
#include "verify/paver.hpp"
#include "verify/spec_json.hpp"

namespace sliver::runtime {
namespace {

// v to `digits` significant digits, rounded up (an upper bound printed as one): the table shows a
// short bound that is the same in every build; summary.json keeps the exact double. The last bits
// of the factor depend on the build (the sanitizer build's bound is one ulp wider), both upper bounds.
std::string upper_bound_text(double v, int digits) {
  if (!std::isfinite(v)) return format_double(v);
  const double step = std::pow(10.0, std::floor(std::log10(std::abs(v))) - digits + 1);
  double w = v;
  for (int k = 0; k < 4; ++k, w += 0.5 * step) {
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.*g", digits, w);
    if (decimal_lower(buf) >= v) return buf;
  }
  return format_double(v);
}

using namespace repro;
using nlohmann::json;

constexpr double kHorizon = 20.0, kFrom = 15.0;  // accuracy measured over [15, 20] s
// α for r = 1..4 (|d| ≤ 0.5): large enough that the r-sliding mode is reached from S(0) = 1 and
// kept (α = 4 at r = 3 settles on a slow oscillation instead), and the largest sampling step of each
// sweep, below which the errors follow their asymptotic orders.
constexpr std::array<double, 4> kAlpha = {1.0, 2.0, 20.0, 20.0};
constexpr std::array<double, 4> kTauMax = {0.01, 0.01, 0.004, 0.002};
constexpr double kTauMaxSt = 0.004;
std::vector<double> tau_grid(double tau_max) {
  return {tau_max, tau_max / 2, tau_max / 4, tau_max / 8};
}
std::string grid_text(const std::vector<double>& t) { return "tau = " + format_double(t.front()) + " … " + format_double(t.back()) + " s"; }

json chain_scenario(int r, const json& law, double ts, double amplitude) {
  json x0 = json::array();
  for (int i = 0; i < r; ++i) x0.push_back(i == 0 ? 1.0 : 0.0);
  return {{"plant", {{"name", "integrator-chain"}, {"order", r}, {"amplitude", amplitude}, {"frequency", 1.0}, {"x0", x0}}},
          {"law", law},
          {"Ts", ts},
          {"horizon", kHorizon},
          {"substeps", 4},
          {"record_interval", 0.01}};
}

json levant_law(int r, const std::string& scheme) {
  return {{"name", "levant"}, {"alpha", kAlpha[static_cast<std::size_t>(r - 1)]}, {"differentiator", scheme}};
}

json st_law(double k1, double k2) { return {{"name", "super-twisting"}, {"W", k2}, {"lambda", k1}, {"reach_band", 1e-3}}; }

struct Accuracy {
  std::array<double, 5> sup{};  // sup |S^(i)| over [kFrom, kHorizon], i = 0..r (i = r: Ṡ for r = 1 only)
  double reaching = std::nan("");
  bool diverged = false;
};

// Runs a scenario and measures the true S^(i) (plant states; for r = 1 also Ṡ = d + u).
Accuracy measure(const json& scenario, int r, double band) {
  Scenario sc = build_scenario(scenario);
  const auto& plant = dynamic_cast<const IntegratorChainPlant&>(*sc.plant);
  Accuracy a;
  sc.options.keep_rows = false;
  sc.options.on_sample = [&a, &plant, r, band](double t, const double* x, double applied) {
    if (std::isnan(a.reaching) && std::abs(x[0]) <= band) a.reaching = t;
    if (t < kFrom) return;
    for (int i = 0; i < r; ++i) a.sup[static_cast<std::size_t>(i)] = std::max(a.sup[static_cast<std::size_t>(i)], std::abs(x[i]));
    if (r == 1) a.sup[1] = std::max(a.sup[1], std::abs(plant.perturbation(t) + applied));
  };
  const SimResult res = simulate(*sc.plant, *sc.controller, {}, sc.options);
  a.diverged = res.diverged;
  return a;
}


std::string deviation_note(double fitted, double theory) {
  return std::abs(fitted - theory) <= 0.15 ? "" : "; off by more than 0.15";
}

// The smallest k1 on a 0.05 grid where the sampled quadratic-form search succeeds (a float estimate of
// the set the quadratic certificate can reach).
double quadratic_k1(double k2, double L) {
  for (double k1 = 0.05; k1 <= 10.0; k1 += 0.05)
    if (super_twisting_form({k1, k2, L}).sampled_worst < 0) return k1;
  return std::numeric_limits<double>::infinity();
}

void st_certificate_row(ReproduceContext& ctx, const std::string& file, const std::string& quantity,
                        const std::string& paper, const SuperTwistingGains& g, const std::string& note) {
  const SuperTwistingForm form = super_twisting_form(g);
  const Eigen::Vector2d q = super_twisting_rates(form);
  const LoopProblem loop = super_twisting_problem(g, form.P, q);
  write_file_atomic(ctx.path(file), certificate_file_text(loop));
  ctx.file(file);
  ctx.note("verifying " + file);
  CertificateOptions o;
  o.max_boxes = ctx.options.certify_boxes;
  const std::string replay = replay_file_name(file);
  o.replay_file = ctx.path(replay);
  const Certificate c = certify_loop(loop, o);
  ctx.file(replay);
  json details = certificate_json(c);
  std::string verdict = verdict_text(c);
  if (c.certified()) {
    const double factor = super_twisting_time_factor(form.P, q);
    details["reaching_time_factor"] = factor;
    verdict += "; reaching time T ≤ " + upper_bound_text(factor, 6) + "·V(0)^(1/2)";
  } else if (c.result.status == verify::CertificateStatus::refuted) {
    verdict += " (refutes this V only)";
  }
  ctx.report.extra[file] = details;
  const std::string pv = "P = [[" + format_double(form.P(0, 0)) + ", " + format_double(form.P(0, 1)) + "], [" +
                         format_double(form.P(1, 0)) + ", 1]], q = " + format_double(q(0));
  ctx.report.rows.push_back({quantity, paper, verdict,
                             "k1 = " + format_double(g.k1) + ", k2 = " + format_double(g.k2) + ", L = " + format_double(g.L) +
                                 "; V = zeta^T P zeta / 2 on 1/2 ≤ |zeta|_inf ≤ 1, " + pv + "; " + note + "; file " + file +
                                 "; replay: sliver check " + replay});
}

// The quartic certificate (runtime/super_twisting_certificate.hpp): positivity and decrease, two
// verifier problems, two files; the row is proved only when both are.
struct QuarticOutcome {
  bool proved = false;
  std::string verdict;
};

QuarticOutcome st_quartic_certificate(ReproduceContext& ctx, const std::string& stem, const SuperTwistingGains& g,
                                      std::string* v_text = nullptr) {
  const SuperTwistingQuartic form = super_twisting_quartic(g);
  const double q = super_twisting_quartic_rate(form);
  if (v_text) *v_text = super_twisting_quartic_text(form) + ", q = " + format_double(q);
  const LoopProblem pos = super_twisting_quartic_positivity(form, super_twisting_quartic_positivity_rate(form)), dec = super_twisting_quartic_problem(g, form, q);
  // An empty stem: only the verdict (the reach checks of the boundary rows keep no files).
  const std::string pos_file = stem + "_positive.json", dec_file = stem.empty() ? "" : stem + ".json";
  if (!stem.empty()) {
    write_file_atomic(ctx.path(pos_file), certificate_file_text(pos));
    write_file_atomic(ctx.path(dec_file), certificate_file_text(dec));
    ctx.file(pos_file);
    ctx.file(dec_file);
    ctx.note("verifying " + dec_file);
  }
  CertificateOptions o;
  o.max_boxes = ctx.options.certify_boxes;
  CertificateOptions op = o, od = o;
  if (!stem.empty()) {
    op.replay_file = ctx.path(replay_file_name(pos_file));
    od.replay_file = ctx.path(replay_file_name(dec_file));
  }
  const Certificate cp = certify_loop(pos, op), cd = certify_loop(dec, od);
  if (!stem.empty()) {
    ctx.file(replay_file_name(pos_file));
    ctx.file(replay_file_name(dec_file));
  }
  using verify::CertificateStatus;
  json details = certificate_json(cd);
  details["positivity"] = certificate_json(cp);
  details["sampled_margin"] = form.sampled_margin;
  QuarticOutcome out;
  out.proved = cp.result.status == CertificateStatus::proved && cd.result.status == CertificateStatus::proved;
  if (out.proved) {
    const double factor = super_twisting_quartic_time_factor(form, q);
    details["reaching_time_factor"] = factor;
    out.verdict = "proved (W > 0: sup (−W + q|zeta|_1) = " + format_double(cp.result.margin) + " < 0, " +
                  std::to_string(cp.result.boxes.proved) + " boxes; decrease: sup F = " + format_double(cd.result.margin) +
                  " < 0, " + std::to_string(cd.result.boxes.proved) + " boxes); reaching time T ≤ " +
                  upper_bound_text(factor, 6) + "·W(0)^(1/4)";
  } else if (cd.result.status == CertificateStatus::refuted || cp.result.status == CertificateStatus::refuted) {
    const Certificate& c = cd.result.status == CertificateStatus::refuted ? cd : cp;
    out.verdict = verdict_text(c) + (&c == &cp ? " (W not positive)" : "") + " (refutes this V only)";
  } else {
    out.verdict = "unknown (decrease: " + verdict_text(cd) + "; W > 0: " + verdict_text(cp) + ")";
  }
  details["status"] = out.proved ? "proved" : cd.result.status == CertificateStatus::refuted ? "refuted" : "unknown";
  if (!stem.empty()) ctx.report.extra[dec_file] = details;
  return out;
}

void st_quartic_row(ReproduceContext& ctx, const std::string& stem, const std::string& quantity, const std::string& paper,
                    const SuperTwistingGains& g) {
  std::string v;
  const QuarticOutcome o = st_quartic_certificate(ctx, stem, g, &v);
  ctx.report.rows.push_back({quantity, paper, o.verdict,
                             "k1 = " + format_double(g.k1) + ", k2 = " + format_double(g.k2) + ", L = " + format_double(g.L) +
                                 "; W = " + v + " on 3/4 ≤ |zeta|_inf ≤ 1 (positivity and decrease, files " + stem +
                                 "_positive.json and " + stem + ".json; replay: sliver check " + stem +
                                 "_positive.cert.json and " + stem + ".cert.json)"});
}

// The smallest k1 (on a 0.01 grid) where the quartic form's sampled margin is positive, by bisection
// between the stability boundary (below it no V exists) and `hi` (assumed to have a positive margin).
double quartic_k1(double k2, double L, double lo, double hi) {
  lo = std::floor(lo * 100) / 100, hi = std::ceil(hi * 100) / 100;
  if (!(super_twisting_quartic({hi, k2, L}).sampled_margin > 0)) return std::numeric_limits<double>::infinity();
  while (hi - lo > 0.015) {
    const double mid = std::round((lo + hi) * 50) / 100;  // a multiple of 0.01 strictly between
    (super_twisting_quartic({mid, k2, L}).sampled_margin > 0 ? hi : lo) = mid;
  }
  return hi;
}

// Paves (k1, k2) ∈ [0.25, 4]² for L = 1 with the Moreno–Osorio form: the certified gain region.
void st_gain_paving(ReproduceContext& ctx) {
  const std::string file = "certificate_st_gain_paving.json";
  const verify::ItoProblem problem = super_twisting_gain_problem(1.0, 0.25, 4.0, 0.25, 4.0);
  const std::string spec_text = dump_json(verify::problem_to_json(problem), 2) + "\n";
  write_file_atomic(ctx.path(file), spec_text);
  ctx.file(file);
  ctx.note("paving the super-twisting gains");
  const verify::CompiledCondition condition = verify::compile_condition(problem);
  verify::PaveOptions o;
  o.paved = {2, 3};  // k1, k2 (after the two states)
  o.tolerance = 0.06;
  o.min_width = problem.min_width;
  o.threads = 1;  // the box counts do not depend on scheduling
  o.quiet = true;
  verify::CertificateTree tree;
  o.tree = &tree;
  const verify::PaveResult r = verify::pave_parameters(problem, condition, o);
  const std::string replay = replay_file_name(file);
  {
    verify::CertificateInfo info;
    info.command = "pave";
    info.paved = {"k1", "k2"};
    info.claim = Json{{"certified", r.certified}, {"refuted", r.refuted}, {"undecided", r.undecided},
                      {"vacuous", r.vacuous}};
    info.seconds = r.seconds;
    verify::write_file_atomically(
        ctx.path(replay),
        dump_json(verify::certificate_json(parse_json_keeping_decimals(spec_text), problem, tree, info), 1) + "\n");
    ctx.file(replay);
  }
  auto class_at = [&r](double k1, double k2) {
    for (const auto& b : r.boxes)
      if (contains(b.box[0], k1) && contains(b.box[1], k2)) return verify::to_string(b.cls);
    return std::string("outside");
  };
  const std::string levant = class_at(1.5, 1.1), certified = class_at(2.0, 1.5);
  // Box corners for the figure, one closed outline per box (gnuplot draws lines, blank line between).
  std::string cert_csv = "k1,k2\n", ref_csv = "k1,k2\n";
  for (const auto& b : r.boxes) {
    if (b.cls != verify::PaveClass::certified && b.cls != verify::PaveClass::refuted) continue;
    std::string& out = b.cls == verify::PaveClass::certified ? cert_csv : ref_csv;
    const double x0 = b.box[0].lower(), x1 = b.box[0].upper(), y0 = b.box[1].lower(), y1 = b.box[1].upper();
    const double xs[5] = {x0, x1, x1, x0, x0}, ys[5] = {y0, y0, y1, y1, y0};
    for (int i = 0; i < 5; ++i) out += format_double(xs[i]) + "," + format_double(ys[i]) + "\n";
    out += "\n";
  }
  write_file_atomic(ctx.path("st_gains_certified.csv"), cert_csv);
  write_file_atomic(ctx.path("st_gains_refuted.csv"), ref_csv);
  ctx.file("st_gains_certified.csv");
  ctx.file("st_gains_refuted.csv");
  ctx.report.extra["gain_paving"] = {{"certified", r.volume_certified}, {"refuted", r.volume_refuted},
                                     {"undecided", r.volume_undecided}, {"boxes", r.boxes.size()},
                                     {"levant_setting", levant}, {"k1_2_k2_1.5", certified}};
  const std::string fractions = percent(r.volume_certified) + " of the gain box (" +
                                std::to_string(r.certified) + " boxes), refuted " + percent(r.volume_refuted) +
                                ", undecided " + percent(r.volume_undecided);
  ctx.report.rows.push_back(
      {"certificate: super-twisting gain region, (k1, k2) in [0.25, 4]², L = 1, Moreno–Osorio V",
       "Levant's (1.5, 1.1) stable (Seeber & Horn 2017)",
       (r.undecided > 0 ? "unknown: proved on " : "proved on ") + fractions + "; box of (1.5, 1.1): " + levant +
           ", of (2, 1.5): " + certified,
       "V = ((4 k2 + k1²) zeta1² − 2 k1 zeta1 zeta2 + 2 zeta2²)/2, q = 0, sides down to 0.06; a refuted box refutes this V "
       "only; `sliver pave " + file + " --over k1,k2` draws the region; file " + file + "; replay: sliver check " +
           replay});
}

// Paves the same gain box with one quartic form per box (runtime/super_twisting_paving.hpp).
void st_quartic_paving(ReproduceContext& ctx) {
  ctx.note("paving the super-twisting gains with quartic forms");
  QuarticPavingOptions o;
  o.record_certificates = true;
  const QuarticPaving p = super_twisting_quartic_paving(o);
  // The paving's setup as the problem file; the bundle of its certified boxes' certificates beside it.
  const std::string file = "certificate_st_quartic_paving.json", replay = replay_file_name(file);
  {
    const Json setup{{"description", "super-twisting gains paved with one quartic W per box (positivity and decrease "
                                     "certificates of each certified box in " + replay + ")"},
                     {"L", format_double(o.L)},
                     {"k1", Json::array({format_double(o.k1_lo), format_double(o.k1_hi)})},
                     {"k2", Json::array({format_double(o.k2_lo), format_double(o.k2_hi)})},
                     {"initial_grid", o.initial},
                     {"min_side", format_double(o.min_side)},
                     {"max_boxes", o.max_boxes}};
    write_file_atomic(ctx.path(file), dump_json(setup, 2) + "\n");
    ctx.file(file);
    const verify::CertificateBundle bundle = quartic_paving_bundle(p, o, setup.at("description").get<std::string>());
    verify::write_file_atomically(ctx.path(replay), dump_json(verify::certificate_bundle_json(bundle), 1) + "\n");
    ctx.file(replay);
  }
  std::string csv = "k1,k2\n";
  std::size_t certified = 0;
  double smallest = 1e300;
  for (const auto& b : p.boxes) {
    smallest = std::min(smallest, b.k1_hi - b.k1_lo);
    if (b.cls != QuarticBoxClass::certified) continue;
    ++certified;
    const double xs[5] = {b.k1_lo, b.k1_hi, b.k1_hi, b.k1_lo, b.k1_lo}, ys[5] = {b.k2_lo, b.k2_lo, b.k2_hi, b.k2_hi, b.k2_lo};
    for (int i = 0; i < 5; ++i) csv += format_double(xs[i]) + "," + format_double(ys[i]) + "\n";
    csv += "\n";
  }
  write_file_atomic(ctx.path("st_gains_quartic.csv"), csv);
  ctx.file("st_gains_quartic.csv");
  ctx.report.extra["quartic_paving"] = {{"certified", p.fraction_certified}, {"skipped_unstable", p.fraction_skipped},
                                        {"boxes", p.boxes.size()}, {"verifier_calls", p.verifier_calls}};
  ctx.report.rows.push_back(
      {"certificate: super-twisting gain region, (k1, k2) in [0.25, 4]², L = 1, one quartic V per gain box",
       "stable right of the boundary k1*(k2), k2 > L",
       "unknown: proved on " + percent(p.fraction_certified) + " of the gain box (" + std::to_string(certified) +
           " boxes); not searched (k2 ≤ L or left of the computed boundary) " + percent(p.fraction_skipped) + ", the rest not certified",
       "quadtree from a 4 × 4 grid down to sides of " + fmt(smallest, 3) + " (" + std::to_string(p.verifier_calls) +
           " verifier calls); per box W fitted at its corners, W > 0 and the decrease with k1, k2 as parameters proved; "
           "the Moreno–Osorio row above proves a different part (fig_st_gains.png); file " + file +
           "; replay: sliver check " + replay + " (a bundle of the certified boxes' certificates)"});
}

}  // namespace

void reproduce_hosm_controllers(ReproduceContext& ctx) {
  auto& rows = ctx.report.rows;
  const std::string plant_text = "S^(r) = d + u, d = 0.5 sin t, S(0) = 1, alpha = 1, 2, 20, 20 for r = 1..4, L = alpha + 0.5, "
                                 "sup over [15, 20] s";
  for (int r = 1; r <= 4; ++r) {
    const std::vector<double> taus = tau_grid(kTauMax[static_cast<std::size_t>(r - 1)]);
    for (const std::string scheme : {"taylor", "euler"}) {
      if (r == 1 && scheme == "euler") continue;  // no differentiator for r = 1
      ctx.note("r = " + std::to_string(r) + ", " + scheme);
      std::vector<std::array<double, 5>> sup;
      double reaching = 0;
      bool diverged = false;
      for (double ts : taus) {
        const Accuracy a = measure(chain_scenario(r, levant_law(r, scheme), ts, 0.5), r, 1e-2);
        sup.push_back(a.sup);
        ctx.report.extra["sup"][std::to_string(r) + scheme].push_back(a.sup);
        diverged = diverged || a.diverged || std::isnan(a.reaching);
        reaching = std::max(reaching, a.reaching);
      }
      const std::string tag = " r=" + std::to_string(r) + (r == 1 ? "" : " (" + scheme + ")");
      rows.push_back({"finite-time convergence |S| ≤ 0.01," + tag + " (s)", "finite time",
                      diverged ? "not reached" : "reached by " + fmt(reaching), r == 1 && scheme == "taylor" ? plant_text : ""});
      for (int i = 0; i < r; ++i) {
        std::vector<double> y;
        for (const auto& s : sup) y.push_back(s[static_cast<std::size_t>(i)]);
        const double fitted = log_log_slope(taus, y);
        ctx.report.extra["slopes"][tag].push_back(fitted);
        rows.push_back({"exponent tau S^(" + std::to_string(i) + ")" + tag, std::to_string(r - i), fmt(fitted, 3),
                        grid_text(taus) + deviation_note(fitted, r - i) +
                            (scheme == "euler" && !deviation_note(fitted, r - i).empty()
                                 ? ": the Euler differentiator's estimates of S^(i), i ≥ 1, are only O(tau) accurate "
                                   "(hosm-differentiator), so Levant's order is not guaranteed with it; the Taylor row holds it"
                                 : "")});
      }
    }
  }
  // Super-twisting on Ṡ = u + d, d = sin t (|ḋ| ≤ L = 1), Levant's setting λ = 1.5√L, W = 1.1 L.
  {
    ctx.note("super-twisting");
    const std::vector<double> taus = tau_grid(kTauMaxSt);
    std::vector<double> s0, s1, reach;
    for (double ts : taus) {
      const Accuracy a = measure(chain_scenario(1, st_law(1.5, 1.1), ts, 1.0), 1, 1e-3);
      ctx.report.extra["sup"]["st"].push_back(a.sup);
      s0.push_back(a.sup[0]);
      s1.push_back(a.sup[1]);
      reach.push_back(a.reaching);
    }
    std::string times;
    for (double t : reach) times += (times.empty() ? "" : " / ") + fmt(t);
    rows.push_back({"super-twisting convergence time |S| ≤ 1e-3, " + grid_text(taus) + ", each (s)", "finite time",
                    times, "S' = u + sin t, S(0) = 1, lambda = 1.5, W = 1.1 (L = 1), reduced form"});
    const double a0 = log_log_slope(taus, s0), a1 = log_log_slope(taus, s1);
    rows.push_back({"exponent tau S super-twisting", "2", fmt(a0, 3), grid_text(taus) + deviation_note(a0, 2)});
    rows.push_back({"exponent tau S' super-twisting", "1", fmt(a1, 3), "S' = d + u at the samples" + deviation_note(a1, 1)});
  }
  // Trajectories for the figures.
  for (int r = 1; r <= 4; ++r)
    run(ctx, "levant_r" + std::to_string(r), chain_scenario(r, levant_law(r, "taylor"), 1e-3, 0.5));
  run(ctx, "super_twisting", chain_scenario(1, st_law(1.5, 1.1), 1e-3, 1.0));

  // Certificates of the super-twisting loop.
  st_certificate_row(ctx, "certificate_st_levant.json",
                     "certificate: super-twisting, Levant's setting k1 = 1.5 √L, k2 = 1.1 L (L = 1)",
                     "stable (Seeber & Horn 2017)", {1.5, 1.1, 1.0},
                     "no quadratic form in zeta with a negative sampled margin was found for this setting");
  st_certificate_row(ctx, "certificate_st_certified.json", "certificate: super-twisting, k1 = 2, k2 = 1.5 (L = 1)",
                     "stable (inside the Seeber & Horn region)", {2.0, 1.5, 1.0}, "");
  st_certificate_row(ctx, "certificate_st_unstable.json", "certificate: super-twisting, k2 < L: k1 = 1.5, k2 = 0.9 (L = 1)",
                     "unstable (k2 < L: rho = L sign x1 defeats the integral term)", {1.5, 0.9, 1.0}, "");
  st_gain_paving(ctx);
  st_quartic_paving(ctx);
  st_quartic_row(ctx, "certificate_st_levant_quartic",
                 "certificate: super-twisting, Levant's setting k1 = 1.5 √L, k2 = 1.1 L (L = 1), quartic V in zeta",
                 "stable (Seeber & Horn 2017)", {1.5, 1.1, 1.0});
  st_quartic_row(ctx, "certificate_st_unstable_quartic",
                 "certificate: super-twisting, k2 < L: k1 = 1.5, k2 = 0.9 (L = 1), quartic V in zeta",
                 "unstable (k2 < L)", {1.5, 0.9, 1.0});
  // The necessary and sufficient boundary (worst-case half revolution, runtime/super_twisting_boundary.hpp)
  // beside the smallest k1 each certificate reaches.
  std::string reach_csv = "k1,k2\n";
  for (double k2 : {1.1, 1.5, 2.0, 3.0}) {
    ctx.note("stability boundary at k2 = " + format_double(k2));
    const double exact = super_twisting_k1_boundary(k2, 1.0);
    const double quad = quadratic_k1(k2, 1.0);
    const double quart = quartic_k1(k2, 1.0, exact, quad);
    std::string proof = "not checked";
    if (std::isfinite(quart)) {
      const QuarticOutcome o = st_quartic_certificate(ctx, "", {quart, k2, 1.0});
      proof = o.proved ? "proved there" : "not proved there (" + o.verdict + ")";
      if (o.proved) reach_csv += format_double(quart) + "," + format_double(k2) + "\n";
    }
    ctx.report.extra["boundary"].push_back({{"k2", k2}, {"k1_necessary_sufficient", exact}, {"k1_quadratic", quad}, {"k1_quartic", quart}});
    rows.push_back({"stability boundary: smallest stable k1 at k2 = " + format_double(k2) + ", L = 1",
                    "k1 > k1*(k2), the worst-case criterion of Seeber & Horn (2017), computed here", fmt(exact, 5),
                    "k1* where the worst-case half revolution (rho = L sign x1') stops contracting (float bisection); "
                    "the certificates reach less: quadratic V from k1 = " + fmt(quad) + " (0.05 grid, sampled), " +
                        (std::isfinite(quart) ? "quartic V from k1 = " + fmt(quart) + " (0.01 grid, sampled; verifier: " + proof +
                                                    "), so the certified set is smaller than the stable set for k1 in (" +
                                                    fmt(exact, 4) + ", " + fmt(quart) + ")"
                                              : "quartic V: no positive sampled margin up to that k1")});
  }
  // The boundary curve k2 ↦ k1*(k2) for the gain figure.
  {
    std::string csv = "k1,k2\n";
    for (int i = 0; i <= 40; ++i) {
      const double k2 = 1.0 + 0.01 * std::pow(300.0, i / 40.0);  // dense near k2 = L, up to 4
      csv += format_double(super_twisting_k1_boundary(k2, 1.0)) + "," + format_double(k2) + "\n";
    }
    write_file_atomic(ctx.path("st_boundary.csv"), csv);
    ctx.file("st_boundary.csv");
    write_file_atomic(ctx.path("st_levant.csv"), "k1,k2\n1.5,1.1\n");
    ctx.file("st_levant.csv");
    write_file_atomic(ctx.path("st_quartic_reach.csv"), reach_csv);
    ctx.file("st_quartic_reach.csv");
  }

  const auto fig = [](const std::string& png, const std::string& csv, int r) {
    Figure f{png, {}, 2, 1, 1000, 700};
    PlotPanel s = panel("sliding variable", "", {line(csv, "t", "s", "S")});
    for (int i = 1; i < r; ++i) s.series.push_back(line(csv, "t", "s" + std::to_string(i), "S^(" + std::to_string(i) + ")"));
    f.panels = {s, panel("control", "u", {line(csv, "t", "u", "u")})};
    return f;
  };
  figures(ctx, {fig("fig_levant_r1.png", "levant_r1.csv", 1), fig("fig_levant_r2.png", "levant_r2.csv", 2),
                fig("fig_levant_r3.png", "levant_r3.csv", 3), fig("fig_levant_r4.png", "levant_r4.csv", 4),
                fig("fig_super_twisting.png", "super_twisting.csv", 1)});
  {
    Figure f{"fig_st_gains.png", {}, 1, 2, 1600, 760};
    const PlotSeries boundary{"st_boundary.csv", "k1", "k2", "stability boundary k1*(k2) (worst case, Seeber and Horn)",
                              "lines lw 3 lc rgb 'black'"};
    const PlotSeries levant{"st_levant.csv", "k1", "k2", "Levant (1.5, 1.1): proved with the quartic V", "points pt 7 ps 2 lc rgb 'blue'"};
    PlotPanel p{"Moreno–Osorio quadratic V (gain-dependent), L = 1", "k1", "k2", {}};
    p.series = {PlotSeries{"st_gains_certified.csv", "k1", "k2", "certified boxes", "lines lc rgb 'forest-green'"},
                PlotSeries{"st_gains_refuted.csv", "k1", "k2", "refuted boxes (this V only)", "lines lc rgb 'red'"}, boundary,
                PlotSeries{"st_quartic_reach.csv", "k1", "k2", "smallest k1 proved with the quartic V (0.01 grid)", "points pt 5 ps 1.5 lc rgb 'purple'"},
                levant};
    p.x_range = std::make_pair(0.0, 4.0);
    p.y_range = std::make_pair(0.0, 4.0);
    PlotPanel p2{"one quartic V per gain box, L = 1", "k1", "k2", {}};
    p2.series = {PlotSeries{"st_gains_quartic.csv", "k1", "k2", "certified boxes", "lines lc rgb 'forest-green'"}, boundary, levant};
    p2.x_range = p.x_range;
    p2.y_range = p.y_range;
    f.panels = {p, p2};
    figures(ctx, {f});
  }
}

}  // namespace sliver::runtime
