// Built-in verify specs, usable as `builtin:NAME` wherever a spec file is expected, looked up in a
// {name -> factory} registry. The paper-000 ones (ito-scalar*, motor-rig*) are generated from the
// models (runtime/builtin_problems.hpp); docs/verify.md describes each.
#pragma once

#include <string>

#include "numerics/json_input.hpp"

namespace sliver::app {

// "builtin:NAME" -> the built-in spec; anything else is read as a file. Throws std::invalid_argument.
Json load_spec(const std::string& name_or_path);
// Comma-separated list of the built-in names.
std::string builtin_spec_names();
// The JSON text of a built-in spec (empty if unknown); decimal numbers are written as the shortest
// text of their nearest double (the same decimals for the short literals of the built-ins).
std::string builtin_spec_text(const std::string& name);

}  // namespace sliver::app
