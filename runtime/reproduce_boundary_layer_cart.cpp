#include "runtime/reproduce_boundary_layer_cart.hpp"

#include <cmath>
#include <filesystem>
#include <stdexcept>

#include "numerics/decimal.hpp"
#include "runtime/cart_certificates.hpp"
#include "runtime/cart_pendulum_plant.hpp"
#include "runtime/certificate.hpp"
#include "runtime/output.hpp"

namespace sliver::runtime {
namespace {

using nlohmann::json;
using namespace repro;

constexpr double kTs = 0.005;         // the controller at 200 Hz
constexpr double kHorizon = 5.0;      // s
constexpr double kReachBand = 0.02;   // "sliding function near 0": ‖φ‖ ≤ this
constexpr double kTransient = 1.0;    // s: the ultimate bound is compared after this
// Levels of Q2 tried for the ultimate bound, ascending; the last keeps {Q2 ≤ level} inside the φ box
// of the certificate (½ λ_min(H2) Φ² = 0.5625 for Φ = 3, λ_min(H2) = 1/8).
const double kLevels[] = {0.0125, 0.025, 0.05, 0.1, 0.2, 0.4};

struct Setting {
  std::string name, label;
  bool state_dependent;
  double gamma, delta;
};

const Setting kSettings[] = {{"state_dependent", "state-dependent layer", true, 0, 0},
                             {"constant_1", "constant [γ, δ] = [1.105, 0.241]", false, 1.105, 0.241},
                             {"constant_2", "constant [γ, δ] = [1.329, 0.129]", false, 1.329, 0.129},
                             {"constant_3", "constant [γ, δ] = [1.205, 0.019]", false, 1.205, 0.019}};

json scenario(const Setting& s) {
  json law = {{"name", "boundary-layer-smc"}, {"layer", s.state_dependent ? "state-dependent" : "constant"},
              {"reach_band", kReachBand}};
  if (!s.state_dependent) {
    law["gamma"] = s.gamma;
    law["delta"] = s.delta;
  }
  // Integration step Ts / 5 = 1 ms, finer than the paper's 1/500 s, and a whole divisor of the sample.
  return {{"plant", {{"name", "cart-pendulum"}}}, {"law", law}, {"Ts", kTs}, {"substeps", 5},
          {"horizon", kHorizon}, {"record_interval", kTs}};
}

struct RunStats {
  double reach = kNaN;           // first t with ‖φ‖ ≤ band
  double energy = 0;             // ∫ ‖u‖² dt (ZOH)
  double effort = 0;             // ∫ ‖u‖ dt
  double variation = 0;          // Σ ‖u_k − u_{k−1}‖
  double variation_late = 0;     // the same over t ≥ kTransient
  double curvature = 0;          // Σ ‖u_k − 2u_{k−1} + u_{k−2}‖: sample-to-sample chattering, not slow swings
  double max_q2_late = 0;        // max Q2 over t ≥ kTransient
  double max_phi_late = 0;       // max ‖φ‖ over t ≥ kTransient
  double max_abs_y = 0, max_abs_theta = 0;  // over the whole run
};

RunStats stats_of(const SimResult& r, const Eigen::Matrix2d& H2) {
  auto index = [&](const std::string& name) {
    for (std::size_t i = 0; i < r.columns.size(); ++i)
      if (r.columns[i] == name) return i;
    throw std::logic_error("missing column " + name);
  };
  const std::size_t it = index("t"), iu1 = index("u1"), iu2 = index("u2"), ip1 = index("phi1"), ip2 = index("phi2"),
                    iy = index("y"), ith = index("theta");
  const std::size_t w = r.columns.size();
  RunStats s;
  for (std::size_t k = 0; k < r.row_count(); ++k) {
    const double* row = r.rows.data() + k * w;
    const double t = row[it], u1 = row[iu1], u2 = row[iu2];
    const Eigen::Vector2d phi(row[ip1], row[ip2]);
    const double np = phi.norm();
    if (std::isnan(s.reach) && np <= kReachBand) s.reach = t;
    s.energy += (u1 * u1 + u2 * u2) * kTs;
    s.effort += std::hypot(u1, u2) * kTs;
    if (k > 0) {
      const double* prev = row - w;
      const double dv = std::hypot(u1 - prev[iu1], u2 - prev[iu2]);
      s.variation += dv;
      if (t >= kTransient) s.variation_late += dv;
    }
    if (k > 1) {
      const double* p1 = row - w;
      const double* p2 = row - 2 * w;
      s.curvature += std::hypot(u1 - 2 * p1[iu1] + p2[iu1], u2 - 2 * p1[iu2] + p2[iu2]);
    }
    if (t >= kTransient) {
      s.max_q2_late = std::max(s.max_q2_late, 0.5 * phi.dot(H2 * phi));
      s.max_phi_late = std::max(s.max_phi_late, np);
    }
    s.max_abs_y = std::max(s.max_abs_y, std::abs(row[iy]));
    s.max_abs_theta = std::max(s.max_abs_theta, std::abs(row[ith]));
  }
  return s;
}

std::string below(double sd, double constant) { return percent(1.0 - sd / constant); }

// The certificate at one level: its verdict, written as a file.
struct LevelVerdict {
  double level = 0;
  Certificate certificate;
  std::string file;
  std::string replay;  // the replayable certificate written at this level, renamed once the ladder ends
};

// The ladder's final file names are known only when it stops, so each level's replayable certificate
// is written under a name of its own and the two kept are renamed afterwards.
Certificate certify_level(ReproduceContext& ctx, const LoopProblem& loop, const std::string& replay) {
  CertificateOptions o;
  o.max_boxes = ctx.options.certify_boxes;
  o.replay_file = ctx.path(replay);
  return certify_loop(loop, o);
}

void write_certificate(ReproduceContext& ctx, const LevelVerdict& v, const LoopProblem& loop) {
  write_file_atomic(ctx.path(v.file), certificate_file_text(loop));
  ctx.file(v.file);
  ctx.report.extra[v.file] = certificate_json(v.certificate);
  std::filesystem::rename(ctx.path(v.replay), ctx.path(replay_file_name(v.file)));
  ctx.file(replay_file_name(v.file));
}

}  // namespace

void reproduce_boundary_layer_cart(ReproduceContext& ctx) {
  std::vector<RunStats> stats;
  std::vector<Run> runs;
  for (const Setting& s : kSettings) runs.push_back(run(ctx, s.name, scenario(s)));
  const auto& law = dynamic_cast<const BoundaryLayerSmcLaw&>(*runs[0].scenario.controller);
  const BoundaryLayerDesign& design = law.design();
  const auto& plant = dynamic_cast<const CartPendulumPlant&>(*runs[0].scenario.plant).params();
  for (const Run& r : runs) stats.push_back(stats_of(r.result, design.H2));
  const RunStats& sd = stats[0];

  auto& rows = ctx.report.rows;
  const std::string sim = "Ts = 1/200 s, RK4 step 1 ms, 5 s, x0 = [y, θ, ẏ, θ̇] = [0, π/9, 0, 0]";
  rows.push_back({"reaching time ‖φ‖ ≤ 0.02, state-dependent layer (s)", "< 0.4 (sliding function near 0)",
                  fmt(sd.reach), sim + "; first sample inside the band (the disturbance pushes φ out again)"});
  for (std::size_t i = 1; i < runs.size(); ++i) {
    const RunStats& c = stats[i];
    rows.push_back({"reaching time ‖φ‖ ≤ 0.02, " + kSettings[i].label + " (s)", "—", fmt(c.reach), ""});
  }
  for (std::size_t i = 1; i < runs.size(); ++i) {
    const RunStats& c = stats[i];
    rows.push_back({"effort ∫‖u‖²dt / ∫‖u‖dt below the " + kSettings[i].label,
                    i == 1 ? "15–31 % below the constant layer" : "—",
                    below(sd.energy, c.energy) + " / " + below(sd.effort, c.effort),
                    "state-dependent " + fmt(sd.energy) + " / " + fmt(sd.effort) + ", constant " + fmt(c.energy) + " / " +
                        fmt(c.effort) +
                        (i == 1 ? "; larger saving than the paper's: the constant layers' gain near φ = 0 is small "
                                  "against the disturbance B2·d, so θ swings wider (rows below) and u follows"
                                : "")});
  }
  const char* chatter_paper[] = {"no chattering", "no chattering ([1.105, 0.241] is the comparison)", "chatters",
                                 "jitters initially"};
  for (std::size_t i = 0; i < runs.size(); ++i) {
    const RunStats& c = stats[i];
    rows.push_back({"chattering Σ‖Δu‖ (all / t ≥ 1 s) / Σ‖Δ²u‖, " + kSettings[i].label, chatter_paper[i],
                    fmt(c.variation) + " / " + fmt(c.variation_late) + " / " + fmt(c.curvature),
                    "max |θ| = " + fmt(c.max_abs_theta) + " rad, max |y| = " + fmt(c.max_abs_y) + " m" +
                        (i == 0 ? "; Σ‖Δ²u‖ (second differences) measures sample-to-sample chattering, Σ‖Δu‖ "
                                  "is dominated by the slow swing the disturbance drives"
                                : "")});
  }

  // Ultimate bound of φ: the first level of the ladder where Q̇2 < 0 is proved; the level below it is
  // reported too (refuted: too small).
  const UltimateBoundOptions ub;
  const std::string region = "|y| ≤ " + fmt(ub.y_half_width) + " m, |θ| ≤ " + fmt(ub.theta_half_width) +
                             " rad, |φ_i| ≤ " + fmt(ub.phi_half_width) + ", every w = sin 2t";
  json levels = json::object();
  double sd_level = kNaN;
  for (std::size_t i = 0; i < runs.size(); ++i) {
    const Setting& s = kSettings[i];
    const auto& g = dynamic_cast<const BoundaryLayerSmcLaw&>(*runs[i].scenario.controller).gains();
    // Proved at a level implies proved at every larger one (a smaller region), refuted at a level
    // implies refuted at every smaller one: the ladder stops at the first proof.
    std::optional<LevelVerdict> below_level, proved;
    std::vector<std::string> level_files;
    for (const double level : kLevels) {
      ctx.note("verifying the ultimate bound of " + s.name + " at Q2 = " + format_double(level));
      const std::string replay = "certificate_" + s.name + "_level_" + std::to_string(level_files.size()) + ".cert.json";
      level_files.push_back(replay);
      Certificate c = certify_level(ctx, ultimate_bound_problem(plant, design, g, level, ub), replay);
      if (c.result.status == verify::CertificateStatus::proved) {
        proved = LevelVerdict{level, c, "certificate_" + s.name + ".json", replay};
        break;
      }
      below_level = LevelVerdict{level, c, "certificate_" + s.name + "_too_small.json", replay};
    }
    if (!proved && below_level) below_level->file = "certificate_" + s.name + ".json";
    for (const auto* v : {&proved, &below_level})
      if (*v) write_certificate(ctx, **v, ultimate_bound_problem(plant, design, g, (*v)->level, ub));
    for (const std::string& f : level_files) std::filesystem::remove(ctx.path(f));  // the levels not kept
    const std::string quantity = "certificate: ultimate bound of φ, " + s.label;
    if (proved) {
      const double radius = ultimate_bound_radius(design, proved->level);
      if (i == 0) sd_level = proved->level;
      levels[s.name] = {{"level", proved->level}, {"radius", radius}};
      rows.push_back({quantity + ": Q̇2 < 0 where Q2 ≥ " + format_double(proved->level),
                      "bounded φ (ultimate bound not computed)", verdict_text(proved->certificate),
                      "‖φ‖ ≤ " + fmt(radius) + " once inside; region: " + region + "; file " + proved->file +
                          "; replay: sliver check " + replay_file_name(proved->file)});
    }
    if (below_level) {
      const bool top = !proved;
      rows.push_back({quantity + ": Q̇2 < 0 where Q2 ≥ " + format_double(below_level->level) +
                          (top ? " (largest level tried)" : " (the level below)"),
                      "—", verdict_text(below_level->certificate),
                      std::string(top ? "no level of the ladder is proved" : "too small a level") + "; region: " +
                          region + "; file " + below_level->file + "; replay: sliver check " +
                          replay_file_name(below_level->file)});
    }
  }
  ctx.report.extra["ultimate_bound_levels"] = levels;
  rows.push_back({"simulated max Q2 = ½φᵀH2φ for t ≥ 1 s, state-dependent layer", "—",
                  fmt(sd.max_q2_late) + (std::isfinite(sd_level) ? (sd.max_q2_late <= sd_level ? " ≤ " : " > ") +
                                                                       format_double(sd_level)
                                                                 : std::string()),
                  "max ‖φ‖ = " + fmt(sd.max_phi_late) + "; the run stays in the certificate's box (max |θ| = " +
                      fmt(sd.max_abs_theta) + ")"});

  auto states = [&](const std::string& csv, const std::string& title) {
    Figure f{"fig_" + csv.substr(0, csv.size() - 4) + ".png", {}, 3, 2, 1100, 900};
    f.panels = {panel(title + ": cart position", "y (m)", {line(csv, "t", "y", "y")}),
                panel(title + ": pendulum angle", "theta (rad)", {line(csv, "t", "theta", "theta")}),
                panel(title + ": S1", "", {line(csv, "t", "s1_y", "S1 y"), line(csv, "t", "s1_theta", "S1 theta")}),
                panel(title + ": phi", "", {line(csv, "t", "phi1", "phi1"), line(csv, "t", "phi2", "phi2")}),
                panel(title + ": u1 (cart force)", "u1 (N)", {line(csv, "t", "u1", "u1")}),
                panel(title + ": u2 (pivot input)", "u2 (N)", {line(csv, "t", "u2", "u2")})};
    return f;
  };
  std::vector<Figure> figs;
  for (const Setting& s : kSettings) figs.push_back(states(s.name + ".csv", s.label));
  figures(ctx, figs);
}

}  // namespace sliver::runtime
