// Reading the JSON spec of `sliver verify` / `sliver pave` into a ItoProblem.
//
// Spec keys (issue contract): states (required), exclude, params, constants, drift (required),
// diffusion, V or P (exactly one), q, constraints, min_width; also "name" and "description" (ignored).
// Bounds and numbers: JSON numbers mean their decimal text (enclosed outward); strings may be decimal,
// hex float, "inf", "-inf". Every problem is reported as std::invalid_argument with a one-line message.
#pragma once

#include <string>

#include "numerics/json_input.hpp"

#include "verify/ito_problem.hpp"

namespace sliver::verify {


// [lo, hi] bounds: outer = enclosure of the written range, inner = doubles surely inside it.
VariableRange read_range(const std::string& name, const Json& value);

ItoProblem problem_from_json(const Json& spec);


}  // namespace sliver::verify
