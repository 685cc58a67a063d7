// The parameters a paving splits, from their names: the checks and defaults shared by `sliver pave`
// and the Python module's sliver.pave (docs/verify.md). Each name must be a parameter of the problem
// (not a state), given once, whose range has a double strictly inside it.
#pragma once

#include <string>
#include <vector>

#include "verify/ito_problem.hpp"
#include "verify/paver.hpp"

namespace sliver::app {

// options.paved from `over`; options.tolerance = min_width, or 1/100 of the widest paved range when
// min_width <= 0; options.min_width = state_min_width, or the problem's min_width when <= 0. The
// other options keep their defaults. Throws std::invalid_argument ("--over: ...") for a bad name.
verify::PaveOptions pave_options_for(const verify::ItoProblem& problem, const std::vector<std::string>& over,
                                     double min_width, double state_min_width);

}  // namespace sliver::app
