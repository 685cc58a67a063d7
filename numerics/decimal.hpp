// Numbers in and out of sliver: decimal / hex-float text to enclosing intervals, doubles to text.
//
// Input: "0.1" is not a double; enclose_decimal("0.1") is [prev(1/10), next(1/10)], the tightest
// interval of doubles containing the exact decimal value. Hex floats ("0x1.8p+1") that fit in a double
// are exact; "inf", "-inf", "+inf" are accepted. Anything else (empty text, trailing junk, "nan")
// throws std::invalid_argument naming the text.
// Output: format_double gives the shortest text that parses back to the same double ("0.1", "1e-300",
// "inf", "-inf"), so a printed bound is exactly the computed bound: outward rounding is preserved.
// These functions are safe in any rounding mode (they switch to nearest internally where needed).
#pragma once

#include <string>
#include <string_view>

#include "numerics/interval.hpp"

namespace sliver {

// The tightest double interval containing the real number written in `text`.
Interval enclose_decimal(std::string_view text);
// Rounded down / up to a double (enclose_decimal(text).lower() / .upper()).
double decimal_lower(std::string_view text);
double decimal_upper(std::string_view text);
// The double nearest to a number text (ties to even). The text must be valid (is_number_text).
double decimal_nearest(std::string_view text);
// Is `text` a number sliver accepts (decimal, hex float, inf)?
bool is_number_text(std::string_view text);

// Shortest round-trip text of a double; "inf" / "-inf" / "nan" for the special values.
std::string format_double(double v);
// "[lo, hi]" with format_double bounds, "empty" for the empty set.
std::string format_interval(const Interval& x);

}  // namespace sliver
