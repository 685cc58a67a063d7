// Verify problems of sliver's built-in specs (`builtin:NAME`) and tuning specs, generated from the
// models (plants/, runtime/law_*.hpp) instead of typed as expression strings:
//   ito-scalar:  dx = −x dt + p x dw, V = x²/2, x in [−10, 10] minus (−0.01, 0.01), p in [p_lo, p_hi];
//   motor-rig:   the friction-compensated rig model ẋ = A(α)x + B(β)u under u = −(k1 x1 + k2 x2), for
//                α, β in a box, V = ½ xᵀPx, with the gains either constants or parameters (for paving).
// Ranges are decimal text (enclosed outward, as in a spec file).
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "verify/ito_problem.hpp"

namespace sliver::runtime {

verify::ItoProblem ito_scalar_problem(const std::string& p_lo, const std::string& p_hi);

struct MotorRigRegulationSpec {
  std::pair<std::string, std::string> alpha{"-1.5", "4.5"}, beta{"30", "90"};
  // Gains: fixed values (constants k1, k2) or ranges (parameters k1, k2).
  std::pair<std::string, std::string> k1{"1", "1"}, k2{"1", "1"};
  bool gains_are_parameters = false;
  std::vector<std::vector<std::string>> P = {{"1.01372", "0.0125"}, {"0.0125", "0.013312"}};
  std::vector<std::string> q = {"0.005", "0.005"};
  std::pair<std::string, std::string> x1{"-1", "1"}, x2{"-2", "2"};
  std::pair<std::string, std::string> names{"x1", "x2"};  // angle, rate: the state order
  double exclude_half_width = 0.05;
};

verify::ItoProblem motor_rig_regulation_problem(const MotorRigRegulationSpec& spec);

}  // namespace sliver::runtime
