// libFuzzer target: what the `sliver synth` specs are read with: strict JSON, then every member
// read as an interval matrix (or a scalar enclosure), the two readers behind each synth field.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "numerics/json_decimal.hpp"
#include "numerics/json_input.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace sliver;
  try {
    const Json spec = parse_json_keeping_decimals({reinterpret_cast<const char*>(data), size});
    if (!spec.is_object()) return 0;
    for (const auto& [key, value] : spec.items()) {
      try {
        if (value.is_array())
          (void)json_to_interval_matrix(value, key);
        else
          (void)json_enclosure(value, key);
      } catch (const std::exception&) {
      }
    }
  } catch (const std::exception&) {
  }
  return 0;
}
