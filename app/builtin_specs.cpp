#include "app/builtin_specs.hpp"

#include <map>
#include <stdexcept>

#include "verify/spec_json.hpp"

namespace sliver::app {
namespace {

// Paper 000's Itô example: dx = -x dt + p x dw, V = x^2/2, L V = -x^2 (1 - p^2/2): mean-square
// stable iff |p| < sqrt(2). Proved for |p| <= 1.41; a box containing 1.42 is refuted.
const char* kItoScalar = R"json({
  "name": "ito-scalar",
  "states": {"x": [-10, 10]},
  "exclude": {"x": [-0.01, 0.01]},
  "params": {"p": [-1.41, 1.41]},
  "drift": ["-x"],
  "diffusion": [["p*x"]],
  "V": "0.5*x^2"
})json";

const char* kItoScalarWide = R"json({
  "name": "ito-scalar-wide",
  "states": {"x": [-10, 10]},
  "exclude": {"x": [-0.01, 0.01]},
  "params": {"p": [1.40, 1.43]},
  "drift": ["-x"],
  "diffusion": [["p*x"]],
  "V": "0.5*x^2"
})json";

// The same, with p over [-2, 2] for `sliver pave builtin:ito-scalar-pave --over p`.
const char* kItoScalarPave = R"json({
  "name": "ito-scalar-pave",
  "states": {"x": [-10, 10]},
  "exclude": {"x": [-0.01, 0.01]},
  "params": {"p": [-2, 2]},
  "drift": ["-x"],
  "diffusion": [["p*x"]],
  "V": "0.5*x^2"
})json";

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

// Motor test rig of paper 000 (x1 angle, x2 rate; x2' = alpha x2 + beta u) under state feedback
// u = -(k1 x1 + k2 x2), k = (1, 1), for every alpha in [-1.5, 4.5] and beta in [30, 90].
// P solves A0^T P + P A0 = -I at the design point alpha0 = 1.5, beta0 = 40 (docs/verify.md).
const char* kMotorRig = R"json({
  "name": "motor-rig",
  "states": {"x1": [-1, 1], "x2": [-2, 2]},
  "exclude": {"x1": [-0.05, 0.05], "x2": [-0.05, 0.05]},
  "params": {"alpha": [-1.5, 4.5], "beta": [30, 90]},
  "constants": {"k1": 1, "k2": 1},
  "drift": ["x2", "alpha*x2 - beta*(k1*x1 + k2*x2)"],
  "P": [[1.01372, 0.0125], [0.0125, 0.013312]],
  "q": [0.005, 0.005],
  "min_width": 1e-3
})json";

// The same rig with the gains as parameters, for `sliver pave builtin:motor-rig-gains --over k1,k2`.
const char* kMotorRigGains = R"json({
  "name": "motor-rig-gains",
  "states": {"x1": [-1, 1], "x2": [-2, 2]},
  "exclude": {"x1": [-0.05, 0.05], "x2": [-0.05, 0.05]},
  "params": {"alpha": [-1.5, 4.5], "beta": [30, 90], "k1": [0, 3], "k2": [0, 3]},
  "drift": ["x2", "alpha*x2 - beta*(k1*x1 + k2*x2)"],
  "P": [[1.01372, 0.0125], [0.0125, 0.013312]],
  "q": [0.005, 0.005],
  "min_width": 1e-3
})json";

const std::map<std::string, const char*>& specs() {
  static const std::map<std::string, const char*> m = {
      {"ito-scalar", kItoScalar},   {"ito-scalar-wide", kItoScalarWide}, {"ito-scalar-pave", kItoScalarPave},
      {"vanderpol", kVanDerPol},    {"motor-rig", kMotorRig},            {"motor-rig-gains", kMotorRigGains}};
  return m;
}

}  // namespace

std::string builtin_spec_text(const std::string& name) {
  const auto it = specs().find(name);
  return it == specs().end() ? std::string() : std::string(it->second);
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
    const std::string text = builtin_spec_text(name);
    if (text.empty()) throw std::invalid_argument("unknown built-in spec '" + name + "' (known: " + builtin_spec_names() + ")");
    return parse_json_keeping_decimals(text);
  }
  return read_json_file(name_or_path);
}

}  // namespace sliver::app
