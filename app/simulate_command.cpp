// `sliver simulate SCENARIO.json --out DIR [--quiet] [--certify-boxes N]`: runs one closed-loop
// scenario (format in docs/runtime.md) and writes trajectory.csv, summary.json, certify_spec.json
// (ISMC and state feedback) and PNG plots into DIR. When a spec is written, the verifier (issue 3)
// runs on it with a budget of N boxes (default 20000, 0: skip) and summary.json gets "certified"
// (true only if proved) and "certification" (status, box counts, witness). Exit codes: 0 ok, 2 bad
// scenario (one-line error), 3 the run diverged (stopped; what it produced so far is written),
// 1 output could not be written.
#include <filesystem>
#include <iostream>
#include <memory>

#include "app/option_checks.hpp"
#include "app/subcommands.hpp"
#include "verify/spec_json.hpp"
#include "runtime/output.hpp"
#include "runtime/simulate_run.hpp"
#include "verify/branch_and_bound.hpp"

namespace sliver::app {

// Runs the verifier on a spec file with a box budget; the result as JSON (status, boxes, volume
// fractions, witness). Deterministic (the verifier's answer does not depend on the thread count).
// Also used by `sliver reproduce`. Throws std::exception on a spec the verifier rejects.
nlohmann::json certify_spec_file(const std::string& path, std::size_t max_boxes) {
  const verify::ItoProblem problem = verify::problem_from_json(read_json_file(path));
  const verify::CompiledCondition condition = verify::compile_condition(problem);
  verify::CertifyOptions options;
  options.min_width = problem.min_width;
  options.max_boxes = max_boxes;
  options.quiet = true;
  const verify::CertifyResult r = verify::certify_ito_condition(problem, condition, options);
  nlohmann::json j;
  j["status"] = verify::to_string(r.status);
  j["max_boxes"] = max_boxes;
  j["boxes"] = {{"proved", r.boxes.proved}, {"refuted", r.boxes.refuted}, {"undecided", r.boxes.undecided},
                {"discarded", r.boxes.discarded}};
  j["volume_fraction"] = {{"proved", r.volume_proved}, {"undecided", r.volume_undecided}};
  if (r.witness) {
    nlohmann::json w;
    const auto names = problem.variable_names();
    for (std::size_t i = 0; i < names.size(); ++i) w[names[i]] = r.witness->point[i];
    w["value"] = r.witness->value_lower;
    j["witness"] = w;
  }
  return j;
}

namespace {

struct SimulateOptions {
  std::string scenario, out;
  bool quiet = false;
  bool allow_long = false;
  std::size_t certify_boxes = 20000;
};

constexpr int kExitDiverged = 3;
constexpr int kExitOutputFailed = 1;

int run_simulate(const SimulateOptions& o) {
  nlohmann::json scenario;
  try {
    scenario = runtime::read_scenario_file(o.scenario);
    auto outcome = runtime::simulate_to_directory(scenario, o.out, !o.quiet, o.allow_long);
    if (outcome.summary.contains("certify_spec") && o.certify_boxes > 0) {
      const std::string spec = (std::filesystem::path(o.out) / "certify_spec.json").string();
      try {
        const nlohmann::json cert = certify_spec_file(spec, o.certify_boxes);
        outcome.summary["certified"] = cert["status"] == "proved";
        outcome.summary["certification"] = cert;
      } catch (const std::exception& e) {
        outcome.warnings.push_back(std::string("verifier rejected certify_spec.json: ") + e.what());
        outcome.summary["certification"] = {{"error", e.what()}};
      }
      runtime::write_file_atomic((std::filesystem::path(o.out) / "summary.json").string(),
                                 outcome.summary.dump(2) + "\n");
    }
    if (!o.quiet)
      for (const auto& w : outcome.warnings) std::cerr << "sliver simulate: warning: " << w << "\n";
    if (outcome.diverged) {
      std::cerr << "sliver simulate: run diverged: " << outcome.message << " (partial results in " << o.out << ")\n";
      return kExitDiverged;
    }
    if (!o.quiet) std::cerr << "sliver simulate: wrote " << outcome.files.size() << " files to " << o.out << "\n";
    return kExitOk;
  } catch (const runtime::ScenarioError& e) {
    std::cerr << "sliver simulate: " << e.what() << "\n";
    return kExitBadInput;
  } catch (const std::invalid_argument& e) {
    std::cerr << "sliver simulate: " << e.what() << "\n";
    return kExitBadInput;
  } catch (const std::exception& e) {
    std::cerr << "sliver simulate: " << e.what() << "\n";
    return kExitOutputFailed;
  }
}

}  // namespace

void add_simulate_command(CLI::App& cli, Action& action) {
  auto options = std::make_shared<SimulateOptions>();
  CLI::App* cmd = cli.add_subcommand("simulate", "Simulate a closed-loop scenario (plant, law, noise, horizon)");
  cmd->add_option("scenario", options->scenario, "Scenario JSON file")->required();
  cmd->add_option("--out", options->out, "Output directory")->required();
  cmd->add_flag("--quiet", options->quiet, "No progress or notes on stderr");
  cmd->add_option("--certify-boxes", options->certify_boxes,
                  "Box budget of the verifier run on certify_spec.json (0: do not run it)")
      ->default_val(20000)
      ->check(integer_in(0, kMaxBoxes));
  cmd->add_flag("--allow-long", options->allow_long,
                "Run scenarios of more than 1e8 samples or 1e9 integration steps (refused without it)");
  cmd->callback([&action, options] { action = [options] { return run_simulate(*options); }; });
}

}  // namespace sliver::app
