// libFuzzer target: the spec reader of `sliver tune` (strict JSON, then tune_spec_from_json; an
// inline simulation scenario is built once, not run).
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "app/tune_spec.hpp"
#include "numerics/json_input.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace sliver;
  try {
    (void)app::tune_spec_from_json(parse_json_keeping_decimals({reinterpret_cast<const char*>(data), size}), "");
  } catch (const std::exception&) {
  }
  return 0;
}
