// `sliver simulate SCENARIO.json --out DIR [--quiet] [--certify-boxes N]`: runs one closed-loop
// scenario (format in docs/runtime.md) and writes trajectory.csv, summary.json, certify_spec.json
// (ISMC and state feedback) and PNG plots into DIR, staged and renamed into place at the end. For
// those loops the verifier runs in process with a budget of N boxes (default 20000, 0: skip) and
// summary.json gets "certified" (true only if the decrease is proved and V is proved positive
// definite) and "certification" (verify/result_json). Exit codes: 0 ok, 2 bad scenario (one-line error), 3 the run diverged (stopped; what it produced so far is written),
// 1 output could not be written.
#include <filesystem>
#include <iostream>
#include <memory>

#include "app/option_checks.hpp"
#include "app/subcommands.hpp"
#include "runtime/output_set.hpp"
#include "runtime/simulate_run.hpp"

namespace sliver::app {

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
    // Staged: an interrupted run never leaves new files beside old ones.
    runtime::OutputSet set(o.out);
    auto outcome = runtime::simulate_to_directory(scenario, set.staging().string(), !o.quiet, o.certify_boxes, o.allow_long);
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
      ->default_val(20000)
      ->check(integer_in(0, kMaxBoxes));
  cmd->add_flag("--allow-long", options->allow_long,
                "Run scenarios of more than 1e8 samples or 1e9 integration steps (refused without it)");
  cmd->callback([&action, options] { action = [options] { return run_simulate(*options); }; });
}

}  // namespace sliver::app
