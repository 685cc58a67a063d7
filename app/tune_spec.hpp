// The spec of `sliver tune` (docs/synthesis.md, "Tuning") read into the certified tuner's inputs,
// and the built-in tuning specs (`builtin:NAME`).
//
// {"problem": verify spec | "builtin:NAME" | "path.json",
//  "gains": {"k1": [lo, hi], ...},                      (parameters or constants of the problem)
//  "objective": {"kind": "amplitude", "expr": "..."}
//             | {"kind": "simulation", "scenario": {..} | "path", "bind": {"k1": "/law/k/0", ..}, "metric": "rms_tracking_error"}
//             | {"kind": "certified-box", "over": ["alpha", ..], "tolerance": w},
//  "search": {"global", "local", "evaluations", "local_evaluations", "population", "seed", "rounds",
//             "samples", "margin"},
//  "verify": {"max_boxes", "min_width"}}
// Every problem is reported as std::invalid_argument with a one-line message.
#pragma once

#include <string>
#include <vector>

#include "numerics/json_input.hpp"
#include "synthesis/certified_tuning.hpp"
#include "verify/ito_problem.hpp"

namespace sliver::app {

struct TuneSpec {
  verify::ItoProblem problem;  // the gains are parameters of it
  std::vector<synthesis::GainRange> gains;
  synthesis::TuningObjective objective;
  synthesis::TuningOptions options;
  std::string objective_kind;  // "amplitude", "simulation", "certified-box"
};

// `spec_dir`: where relative paths inside the spec (problem, scenario) are looked up first.
TuneSpec tune_spec_from_json(const Json& spec, const std::string& spec_dir);

// "builtin:NAME" -> a built-in tuning spec; anything else is read as a file. Also sets `spec_dir`.
Json load_tune_spec(const std::string& name_or_path, std::string& spec_dir);
std::string builtin_tune_spec_names();

}  // namespace sliver::app
