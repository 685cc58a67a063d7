// The JSON spec of `sliver verify` / `sliver pave`, read into an ItoProblem and written from one.
//
// Spec keys: states (required), exclude, params, constants, drift (required),
// diffusion, V or P (exactly one), q, constraints, min_width; also "name" and "description" (ignored).
// Bounds and numbers: JSON numbers mean their decimal text (enclosed outward); strings may be decimal,
// hex float, "inf", "-inf". Every problem is reported as std::invalid_argument with a one-line message.
#pragma once

#include <set>
#include <string>

#include "numerics/json_input.hpp"

#include "verify/ito_problem.hpp"

namespace sliver::verify {

// A variable, parameter or constant name: an identifier ([A-Za-z_][A-Za-z0-9_]*), not a function or
// constant of the expression language (pi, sin, ...), not already in `seen` (it is added there).
// Throws std::invalid_argument naming the problem.
void check_variable_name(const std::string& name, std::set<std::string>& seen);

// [lo, hi] bounds: outer = enclosure of the written range, inner = doubles surely inside it.
VariableRange read_range(const std::string& name, const Json& value);

ItoProblem problem_from_json(const Json& spec);

// The spec of a problem, keys in the order above; "states", "params" and "exclude" keep the problem's
// order (the state order). Bounds are written exactly: as the shortest decimal when that decimal is
// the double itself (0.5, 30), else as a hex-float string. Ranges are written from their outer
// bounds and the exclude box from its interior, so problem_from_json of the result covers at least
// the region of `problem` (the same region when every bound is a double, as for generated problems).
Json problem_to_json(const ItoProblem& problem);


}  // namespace sliver::verify
