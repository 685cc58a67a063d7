#include "runtime/simulate_run.hpp"

#include <algorithm>
#include <filesystem>
#include <iostream>

#include "runtime/certificate.hpp"
#include "runtime/output.hpp"

namespace sliver::runtime {

namespace fs = std::filesystem;

std::vector<Figure> default_figures(const SimResult& r, const std::string& csv, const std::string& prefix) {
  std::vector<Figure> figures;
  auto has = [&](const std::string& c) { return std::find(r.columns.begin(), r.columns.end(), c) != r.columns.end(); };
  // States (one panel each), with the reference where the plant logs one.
  Figure states;
  states.png = prefix + "states.png";
  std::vector<std::string> names(r.columns.begin() + 1, r.columns.begin() + 1 + static_cast<long>(r.final_state.size()));
  states.rows = static_cast<int>(names.size());
  states.height = 260 * states.rows;
  for (const auto& n : names) {
    PlotPanel p{n, "t (s)", n, {{csv, "t", n, n}}};
    const std::string ref = n + "_d";
    if (has(ref)) p.series.push_back({csv, "t", ref, ref});
    for (const auto& c : r.columns)
      if (c.ends_with(n + "_hat"))
        p.series.push_back({csv, "t", c, c});
    states.panels.push_back(p);
  }
  figures.push_back(states);
  Figure input;
  input.png = prefix + "input_error.png";
  input.rows = 2;
  input.panels.push_back({"input", "t (s)", "u", {{csv, "t", "u_cmd", "command"}, {csv, "t", "u", "applied"}}});
  input.panels.push_back({"tracking error", "t (s)", "error", {{csv, "t", "error", "error"}}});
  figures.push_back(input);
  std::vector<PlotSeries> law;
  for (const char* c : {"K", "eta1", "eta2", "u_s", "sigma", "s", "epsilon"})
    if (has(c)) law.push_back({csv, "t", c, c});
  if (!law.empty()) {
    Figure f;
    f.png = prefix + "law.png";
    f.panels.push_back({"law signals", "t (s)", "", law});
    figures.push_back(f);
  }
  return figures;
}

SimulateOutcome simulate_to_directory(const nlohmann::json& scenario_json, const std::string& dir, bool progress,
                                      std::size_t certify_boxes, bool allow_long) {
  Scenario sc = build_scenario(scenario_json, allow_long);
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec || !fs::is_directory(dir)) throw std::runtime_error("cannot create output directory " + dir);
  if (progress)
    sc.options.progress = [](double f) { std::cerr << "simulate: " << static_cast<int>(100 * f) << " %\n"; };
  SimResult result = simulate(*sc.plant, *sc.controller, sc.monitor_pointers(), sc.options);

  SimulateOutcome out;
  out.diverged = result.diverged;
  out.message = result.divergence_message;
  const auto path = [&](const std::string& name) { return (fs::path(dir) / name).string(); };
  write_file_atomic(path("scenario.json"), scenario_json.dump(2) + "\n");
  out.files.push_back("scenario.json");
  write_csv(path("trajectory.csv"), result);
  out.files.push_back("trajectory.csv");
  nlohmann::json summary;
  summary["plant"] = sc.plant_name;
  summary["law"] = sc.law_name;
  summary["seed"] = sc.options.seed;
  summary["Ts"] = sc.options.sample_time;
  summary["horizon"] = sc.options.horizon;
  summary["steps"] = result.steps;
  summary["final_time"] = result.final_time;
  summary["diverged"] = result.diverged;
  if (result.diverged) summary["message"] = result.divergence_message;
  summary["metrics"] = metrics_json(result.metrics);
  if (sc.has_certificate()) {
    try {
      const LoopProblem loop = sc.certificate();
      write_file_atomic(path("certify_spec.json"), certificate_file_text(loop));
      out.files.push_back("certify_spec.json");
      summary["certify_spec"] = {{"file", "certify_spec.json"}, {"covers", loop.covers}};
      if (certify_boxes > 0) {
        const Certificate c = certify_loop(loop, {certify_boxes, 0, {}});
        summary["certified"] = c.certified();
        summary["certification"] = certificate_json(c);
      }
    } catch (const std::invalid_argument& e) {
      if (certify_boxes > 0) summary["certified"] = false;
      summary["certification"] = {{"error", e.what()}};
      out.warnings.push_back(std::string("no certificate: ") + e.what());
    }
  }
  const auto pngs = render_figures(dir, default_figures(result, "trajectory.csv", ""), out.warnings);
  out.files.insert(out.files.end(), pngs.begin(), pngs.end());
  out.files.push_back("summary.json");
  summary["files"] = out.files;
  if (!out.warnings.empty()) summary["warnings"] = out.warnings;
  write_file_atomic(path("summary.json"), summary.dump(2) + "\n");
  out.summary = summary;
  return out;
}

nlohmann::json simulate_metrics(const nlohmann::json& scenario_json) {
  Scenario sc = build_scenario(scenario_json);
  sc.options.keep_rows = false;
  const SimResult result = simulate(*sc.plant, *sc.controller, sc.monitor_pointers(), sc.options);
  nlohmann::json metrics = metrics_json(result.metrics);
  metrics["diverged"] = result.diverged;
  return metrics;
}

}  // namespace sliver::runtime
