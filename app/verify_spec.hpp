// Reading the JSON spec of `sliver verify` / `sliver pave` into a verify::ItoProblem.
//
// Spec keys (issue contract): states (required), exclude, params, constants, drift (required),
// diffusion, V or P (exactly one), q, constraints, min_width; also "name" and "description" (ignored).
// Bounds and numbers: JSON numbers mean their decimal text (enclosed outward); strings may be decimal,
// hex float, "inf", "-inf". Every problem is reported as std::invalid_argument with a one-line message.
#pragma once

#include <string>

#include "app/json_input.hpp"

#include "verify/ito_problem.hpp"

namespace sliver::app {

// [lo, hi] bounds: outer = enclosure of the written range, inner = doubles surely inside it.
verify::VariableRange read_range(const std::string& name, const Json& value);

verify::ItoProblem problem_from_json(const Json& spec);

// Reads a spec file (decimal texts kept); throws std::invalid_argument on I/O or JSON errors.
Json read_spec_file(const std::string& path);

}  // namespace sliver::app
