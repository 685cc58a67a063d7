// `sliver simulate` without the command line: build the scenario, run it, and write into a directory
// trajectory.csv, summary.json (metrics), certify_spec.json (the verify problem of the loop, for the
// laws that have one), scenario.json (the input, for the record) and PNG plots. Every file is written
// once, atomically. With a box budget, the verifier runs in process on the loop's problem and
// summary.json gets "certified" (true only if proved) and "certification" (runtime/certificate.hpp).
// A diverging run stops, and what it produced up to the divergence is still written.
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "runtime/output.hpp"
#include "runtime/scenario.hpp"

namespace sliver::runtime {

struct SimulateOutcome {
  bool diverged = false;
  std::string message;  // the divergence message
  std::vector<std::string> files;
  std::vector<std::string> warnings;
  nlohmann::json summary;
};

// Throws ScenarioError for bad input, std::runtime_error for I/O failures.
// certify_boxes = 0: the problem is written, the verifier is not run. allow_long: see build_scenario.
SimulateOutcome simulate_to_directory(const nlohmann::json& scenario, const std::string& directory, bool progress,
                                      std::size_t certify_boxes = 0, bool allow_long = false);

// Runs the scenario in memory (no rows kept, no files) and returns its metrics (metrics_json) with
// "diverged" (bool) added. Throws ScenarioError for bad input. Used by gain tuning's simulation cost.
nlohmann::json simulate_metrics(const nlohmann::json& scenario);

// The generic figures of one run (states, input and error, law signals).
std::vector<Figure> default_figures(const SimResult& result, const std::string& csv, const std::string& prefix);

}  // namespace sliver::runtime
