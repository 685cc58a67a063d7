// Scenario files of `sliver simulate` (format in docs/runtime.md): which plant, which law, which
// monitors (observers that run beside the controller), sampling, horizon, noise seed, integrator,
// saturation. Plants, laws and monitors are looked up by name in registries (scenario_plant_names()
// etc. list them). build_scenario validates everything (unknown names or keys, missing gains, Ts ≤ 0,
// non-finite or non-numeric values) and throws ScenarioError with a one-line message.
#pragma once

#include <functional>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "runtime/motor_certificates.hpp"
#include "runtime/simulator.hpp"

namespace sliver::runtime {

struct ScenarioError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

struct Scenario {
  std::unique_ptr<Plant> plant;
  std::unique_ptr<Controller> controller;
  std::vector<std::unique_ptr<Monitor>> monitors;
  SimOptions options;
  std::string plant_name, law_name;
  // The verify problem of the closed loop, built from the same model and law, for the laws that
  // have one (state-feedback, ismc); built on demand (the robust P search costs milliseconds, which
  // runs that only simulate, e.g. gain tuning, do not pay). Empty for the other laws.
  std::function<LoopProblem()> certificate_builder;
  bool has_certificate() const { return static_cast<bool>(certificate_builder); }
  // Throws std::invalid_argument when the loop has none for these gains (no common P).
  LoopProblem certificate() const;
  std::vector<Monitor*> monitor_pointers() const;
};

Scenario build_scenario(const nlohmann::json& scenario);

// The registered names, sorted.
std::vector<std::string> scenario_plant_names();
std::vector<std::string> scenario_law_names();
std::vector<std::string> scenario_monitor_names();

// Reads and parses a scenario file (ScenarioError on I/O or JSON syntax errors).
nlohmann::json read_scenario_file(const std::string& path);

}  // namespace sliver::runtime
