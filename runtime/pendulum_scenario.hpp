// Scenario entries of the paper-002 pendulum: plant "inverted-pendulum" and laws "tsm", "ftsm",
// "smc-dd" (keys and defaults in docs/runtime.md). Each reads its JSON object strictly (unknown keys,
// non-numbers, out-of-range values) and throws ScenarioError with a one-line message.
#pragma once

#include <memory>
#include <nlohmann/json.hpp>
#include <string>

#include "runtime/law_pendulum_smc.hpp"
#include "runtime/pendulum_plant.hpp"

namespace sliver::runtime {

PendulumPlantOptions pendulum_plant_options(const nlohmann::json& params);
std::unique_ptr<Plant> pendulum_plant_from_json(const nlohmann::json& params);
// `plant` must be the scenario's PendulumPlant: the law takes its reference from it, and its true Θ
// as the default Θ̂.
PendulumSmcParams pendulum_law_params(const std::string& law, const nlohmann::json& params, const Plant* plant);
std::unique_ptr<Controller> pendulum_law_from_json(const std::string& law, const nlohmann::json& params,
                                                   const Plant* plant);

}  // namespace sliver::runtime
