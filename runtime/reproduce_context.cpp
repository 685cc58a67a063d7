#include "runtime/reproduce_context.hpp"

#include <cmath>
#include <cstdio>
#include <filesystem>

namespace sliver::runtime {

namespace fs = std::filesystem;
using nlohmann::json;

void ReproduceContext::note(const std::string& s) const {
  if (options.progress) options.progress(report.experiment + ": " + s);
}

std::string ReproduceContext::path(const std::string& name) const { return (fs::path(dir) / name).string(); }

namespace repro {

std::string fmt(double v, int digits) {
  if (!std::isfinite(v)) return std::isnan(v) ? "n/a" : (v > 0 ? "inf" : "-inf");
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*g", digits, v);
  return buf;
}

std::string percent(double fraction) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.1f %%", 100.0 * fraction);
  return buf;
}

json vec_json(const Eigen::VectorXd& v) {
  json a = json::array();
  for (Eigen::Index i = 0; i < v.size(); ++i) a.push_back(v(i));
  return a;
}

// Builds and runs one scenario; writes NAME.scenario.json and NAME.csv and records its metrics.
Run run(ReproduceContext& ctx, const std::string& name, const json& scenario,
        const std::function<void(Scenario&)>& prepare) {
  ctx.note("running " + name);
  Run r{build_scenario(scenario), {}};
  if (prepare) prepare(r.scenario);
  r.result = simulate(*r.scenario.plant, *r.scenario.controller, r.scenario.monitor_pointers(), r.scenario.options);
  write_file_atomic(ctx.path(name + ".scenario.json"), scenario.dump(2) + "\n");
  ctx.file(name + ".scenario.json");
  write_csv(ctx.path(name + ".csv"), r.result);
  ctx.file(name + ".csv");
  json m = metrics_json(r.result.metrics);
  m["steps"] = r.result.steps;
  m["diverged"] = r.result.diverged;
  if (r.result.diverged) {
    m["message"] = r.result.divergence_message;
    ctx.report.warnings.push_back(name + " diverged: " + r.result.divergence_message);
  }
  ctx.report.runs[name] = m;
  return r;
}

void figures(ReproduceContext& ctx, const std::vector<Figure>& figs) {
  if (!ctx.options.plots) return;
  ctx.note("plotting");
  const auto pngs = render_figures(ctx.dir, figs, ctx.report.warnings);
  for (const auto& p : pngs) {
    ctx.file(p);
    ctx.file(p + ".gp");
  }
}

PlotSeries line(const std::string& csv, const std::string& x, const std::string& y, const std::string& title) {
  return PlotSeries{csv, x, y, title, "lines"};
}

PlotPanel panel(const std::string& title, const std::string& ylabel, std::vector<PlotSeries> series) {
  PlotPanel p;
  p.title = title;
  p.xlabel = "t (s)";
  p.ylabel = ylabel;
  p.series = std::move(series);
  return p;
}

std::string col(const std::string& name) { return "column('" + name + "')"; }
std::string diff(const std::string& a, const std::string& b) { return "(" + col(a) + "-" + col(b) + ")"; }

}  // namespace repro
}  // namespace sliver::runtime
