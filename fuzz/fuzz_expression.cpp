// libFuzzer target: the expression parser (any bytes as expression text over x, y, t), then, for a
// text that parses, compilation to a tape and one evaluation in interval and in double arithmetic.
// Parse errors are the expected outcome for most inputs; only crashes, sanitizer reports and hangs
// are findings.
#include <cstddef>
#include <cstdint>
#include <string_view>
#include <vector>

#include "numerics/expression.hpp"
#include "numerics/tape.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace sliver;
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  const std::vector<std::string> names = {"x", "y", "t"};
  try {
    const expr::Expr e = expr::parse_expression(text, names, {{"k", "0.1"}});
    const expr::Tape tape = expr::Tape::compile({e}, static_cast<int>(names.size()));
    (void)expr::evaluate_interval(tape, {Interval(-1.0, 2.0), Interval(0.0), Interval(0.5, 0.75)});
    (void)tape.evaluate(std::vector<double>{0.25, -3.0, 1.0});
  } catch (const std::exception&) {
  }
  return 0;
}
