// libFuzzer target: the scenario reader of `sliver simulate` (strict JSON, then build_scenario, which
// checks every key and builds plant, law and monitors; nothing is simulated).
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "runtime/scenario.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace sliver;
  try {
    (void)runtime::build_scenario(runtime::parse_scenario_text({reinterpret_cast<const char*>(data), size}));
  } catch (const std::exception&) {
  }
  return 0;
}
