// Scenario files of `sliver simulate` (format in docs/runtime.md): which plant, which law, which
// monitors (observers that run beside the controller), sampling, horizon, noise seed, integrator,
// saturation. Plants, laws and monitors are looked up by name in registries (scenario_plant_names()
// etc. list them). build_scenario validates everything (unknown names or keys, missing gains, Ts ≤ 0,
// non-finite or non-numeric values, dopri5 tolerances outside [1e-14, 1], too many samples) and throws
// ScenarioError with a one-line message.
#pragma once

#include <functional>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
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

// A run of more than kMaxSamples samples (horizon / Ts) or kMaxSteps integration steps (samples ×
// substeps) is refused unless allow_long is set (`simulate --allow-long`): a typo in Ts should not
// start a run of days. Even then kMaxSamplesAllowed bounds the count (it must fit the sample counter).
constexpr double kMaxSamples = 1e8, kMaxSteps = 1e9, kMaxSamplesAllowed = 1e15;
Scenario build_scenario(const nlohmann::json& scenario, bool allow_long = false);

// The registered names, sorted.
std::vector<std::string> scenario_plant_names();
std::vector<std::string> scenario_law_names();
std::vector<std::string> scenario_monitor_names();

// Reads and parses a scenario file with the strict JSON reader (ScenarioError on I/O or JSON errors,
// duplicate keys, NUL bytes, invalid UTF-8).
nlohmann::json read_scenario_file(const std::string& path);
// The same for scenario text already in memory (ScenarioError on JSON errors).
nlohmann::json parse_scenario_text(std::string_view text);

}  // namespace sliver::runtime
