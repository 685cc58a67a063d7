// `sliver simulate SCENARIO.json --out DIR [--quiet] [--certify-boxes N]`: runs one closed-loop
// scenario (format in docs/runtime.md) and writes trajectory.csv, summary.json, certify_spec.json
// (ISMC and state feedback) and PNG plots into DIR. When a spec is written, the verifier (issue 3)
// runs on it with a budget of N boxes (default 20000, 0: skip) and summary.json gets "certified"
// (true only if the decrease is proved and V is proved positive definite) and "certification" (the
// verifier's result, verify/result_json). Exit codes: 0 ok, 2 bad
// scenario (one-line error), 3 the run diverged (stopped; what it produced so far is written),
// 1 output could not be written.
#include <filesystem>
#include <iostream>
#include <memory>

#include "app/subcommands.hpp"
#include "verify/spec_json.hpp"
#include "runtime/output.hpp"
#include "runtime/output_set.hpp"
#include "runtime/simulate_run.hpp"
#include "numerics/json_decimal.hpp"
#include "verify/branch_and_bound.hpp"
#include "verify/result_json.hpp"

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
  nlohmann::json j = nlohmann::json::parse(dump_json(verify::certify_result_json(problem, r), -1));
  j["max_boxes"] = max_boxes;
  return j;
}

namespace {

struct SimulateOptions {
  std::string scenario, out;
  bool quiet = false;
  std::size_t certify_boxes = 20000;
};

constexpr int kExitDiverged = 3;
constexpr int kExitOutputFailed = 1;

int run_simulate(const SimulateOptions& o) {
  nlohmann::json scenario;
  try {
    scenario = runtime::read_scenario_file(o.scenario);
    // Staged: an interrupted run never leaves new files beside old ones.
    runtime::OutputSet set(o.out);
    auto outcome = runtime::simulate_to_directory(scenario, set.staging().string(), !o.quiet);
    if (outcome.summary.contains("certify_spec") && o.certify_boxes > 0) {
      const std::string spec = set.path("certify_spec.json").string();
      try {
        const nlohmann::json cert = certify_spec_file(spec, o.certify_boxes);
        // A loop is certified only by a Lyapunov certificate: decrease proved and V positive definite.
        outcome.summary["certified"] = cert["status"] == "proved" && cert["lyapunov"] == true;
        outcome.summary["certification"] = cert;
      } catch (const std::exception& e) {
        outcome.warnings.push_back(std::string("verifier rejected certify_spec.json: ") + e.what());
        outcome.summary["certification"] = {{"error", e.what()}};
      }
      set.write("summary.json", outcome.summary.dump(2) + "\n");
    }
    set.commit();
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
      ->default_val(20000);
  cmd->callback([&action, options] { action = [options] { return run_simulate(*options); }; });
}

}  // namespace sliver::app
