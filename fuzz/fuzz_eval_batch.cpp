// libFuzzer target: one line of `sliver eval --batch` (evaluate_batch_line never throws; every input
// gives a result or an error object).
#include <cstddef>
#include <cstdint>
#include <string>

#include "app/eval_batch.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace sliver;
  app::TapeCache cache;  // fresh per input: a shared one would grow with the run
  (void)app::evaluate_batch_line(std::string(reinterpret_cast<const char*>(data), size), cache);
  return 0;
}
