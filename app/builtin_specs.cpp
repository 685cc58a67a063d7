#include "app/builtin_specs.hpp"

#include "numerics/json_decimal.hpp"

#include <functional>
#include <map>
#include <stdexcept>

#include "runtime/builtin_problems.hpp"
#include "verify/spec_json.hpp"

namespace sliver::app {
namespace {

// Reversed-time Van der Pol with V = x^T P x, A^T P + P A = -I for its linearisation
// A = [[0, -1], [1, -1]], on {V <= 2} minus [-0.05, 0.05]^2 (docs/verify.md).
const char* kVanDerPol = R"json({
  "name": "vanderpol",
  "states": {"x1": [-3, 3], "x2": [-3, 3]},
  "exclude": {"x1": [-0.05, 0.05], "x2": [-0.05, 0.05]},
  "drift": ["-x2", "x1 - (1 - x1^2)*x2"],
  "V": "1.5*x1^2 - x1*x2 + x2^2",
  "constraints": ["1.5*x1^2 - x1*x2 + x2^2 - 2"],
  "min_width": 1e-6
})json";

// A spec generated from a model (runtime/builtin_problems.hpp), with its name first.
Json generated(const std::string& name, const verify::ItoProblem& problem) {
  Json spec = Json::object();
  spec["name"] = name;
  const Json body = verify::problem_to_json(problem);
  for (const auto& [key, value] : body.items()) spec[key] = value;
  return spec;
}

// Paper 000's Itô example dx = -x dt + p x dw, V = x^2/2, L V = -x^2 (1 - p^2/2): mean-square stable
// iff |p| < sqrt(2): proved for |p| <= 1.41, refuted on [1.40, 1.43], paved over [-2, 2].
// The motor rig of paper 000 under state feedback u = -(k1 x1 + k2 x2), k = (1, 1), for every alpha in
// [-1.5, 4.5] and beta in [30, 90]; P solves A0^T P + P A0 = -I at the design point alpha0 = 1.5,
// beta0 = 40 (docs/verify.md). motor-rig-gains: the gains as parameters in [0, 3] for paving.
const std::map<std::string, std::function<Json()>>& specs() {
  static const std::map<std::string, std::function<Json()>> m = {
      {"ito-scalar", [] { return generated("ito-scalar", runtime::ito_scalar_problem("-1.41", "1.41")); }},
      {"ito-scalar-wide", [] { return generated("ito-scalar-wide", runtime::ito_scalar_problem("1.40", "1.43")); }},
      {"ito-scalar-pave", [] { return generated("ito-scalar-pave", runtime::ito_scalar_problem("-2", "2")); }},
      {"vanderpol", [] { return parse_json_keeping_decimals(kVanDerPol); }},
      {"motor-rig", [] { return generated("motor-rig", runtime::motor_rig_regulation_problem({})); }},
      {"motor-rig-gains",
       [] {
         runtime::MotorRigRegulationSpec s;
         s.gains_are_parameters = true;
         s.k1 = s.k2 = {"0", "3"};
         return generated("motor-rig-gains", runtime::motor_rig_regulation_problem(s));
       }},
  };
  return m;
}

}  // namespace

std::string builtin_spec_text(const std::string& name) {
  const auto it = specs().find(name);
  // Decimal numbers are written back as numbers (their shortest text parses to the same decimal for
  // the short literals of the built-ins), so the text reads back as the same spec.
  return it == specs().end() ? std::string() : dump_json(restore_numbers(it->second()), 2);
}

std::string builtin_spec_names() {
  std::string names;
  for (const auto& [name, text] : specs()) names += (names.empty() ? "" : ", ") + name;
  return names;
}

Json load_spec(const std::string& name_or_path) {
  const std::string prefix = "builtin:";
  if (name_or_path.rfind(prefix, 0) == 0) {
    const std::string name = name_or_path.substr(prefix.size());
    const auto it = specs().find(name);
    if (it == specs().end())
      throw std::invalid_argument("unknown built-in spec '" + name + "' (known: " + builtin_spec_names() + ")");
    return it->second();
  }
  return read_json_file(name_or_path);
}

}  // namespace sliver::app
