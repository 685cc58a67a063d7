// CLI11 validators for sliver's numeric options. They read the option's text before CLI11 converts
// it, so "-5" given to an unsigned option is refused instead of wrapping around to 2^64 - 5, and
// "nan", "inf" and "1e999" are refused where a finite number is meant. A refused value makes CLI11
// fail with "--NAME: REASON" (one line, exit 2).
#pragma once

#include <CLI/CLI.hpp>

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <string>

#include "numerics/decimal.hpp"
#include "numerics/rounding.hpp"

namespace sliver::app {

// Limits shared by the commands: more threads than this is a typo, not a machine; a box budget
// above this would not fit in memory.
constexpr double kMaxThreads = 1024;
constexpr double kMaxBoxes = 1e9;

namespace option_detail {
// The value of `text` if it is one finite decimal number (the whole text), else NaN.
inline double finite_number(const std::string& text) {
  if (text.empty()) return std::nan("");
  NearestRounding nearest;  // strtod rounds in the current mode
  char* end = nullptr;
  errno = 0;
  const double v = std::strtod(text.c_str(), &end);
  if (end != text.c_str() + text.size() || errno == ERANGE || !std::isfinite(v)) return std::nan("");
  return v;
}
}  // namespace option_detail

// An integer in [lo, hi].
inline CLI::Validator integer_in(double lo, double hi) {
  return CLI::Validator(
      [lo, hi](std::string& text) -> std::string {
        const double v = option_detail::finite_number(text);
        if (!(v >= lo && v <= hi && v == std::floor(v)))
          return "must be an integer in [" + format_double(lo) + ", " + format_double(hi) + "], got '" + text + "'";
        return "";
      },
      "INT in [" + format_double(lo) + ", " + format_double(hi) + "]");
}

// A finite number > 0.
inline CLI::Validator positive_finite() {
  return CLI::Validator(
      [](std::string& text) -> std::string {
        const double v = option_detail::finite_number(text);
        if (!(v > 0)) return "must be a finite number > 0, got '" + text + "'";
        return "";
      },
      "FLOAT > 0");
}

}  // namespace sliver::app
