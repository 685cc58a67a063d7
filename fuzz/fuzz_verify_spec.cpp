// libFuzzer target: the spec reader of `sliver verify` and `sliver pave` (strict JSON, then the
// problem, then the compiled condition, which parses and differentiates every expression).
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "numerics/json_input.hpp"
#include "verify/ito_problem.hpp"
#include "verify/spec_json.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace sliver;
  try {
    const verify::ItoProblem problem =
        verify::problem_from_json(parse_json_keeping_decimals({reinterpret_cast<const char*>(data), size}));
    (void)verify::compile_condition(problem);
  } catch (const std::exception&) {
  }
  return 0;
}
