// Matrices in sliver's JSON specs, and JSON output whose numbers are printed with format_double.
//
// Input: documents are parsed with parse_json_keeping_decimals (numerics/json_input.hpp), which keeps the
// decimal text of every non-integer JSON number, so an entry 0.1 is enclosed outward as the two
// doubles around 1/10; integers are exact; strings such as "0.1", "0x1p-3", "-inf" are
// accepted wherever a number is (json_enclosure). The readers here add the matrix shapes:
//   matrix  [[a, b], [c, d]]  (rows; all rows the same nonzero length), or a bare number (1 x 1);
//   vector  [a, b, c]          (or a bare number, length 1).
// Output: dump_json prints every floating-point number with format_double (the shortest text that
// parses back to the same double), so a printed bound is exactly the computed, outward-rounded bound;
// non-finite numbers are written as the strings "inf", "-inf", "nan" (JSON has no such numbers),
// as `sliver eval` does. Arrays holding only scalars or arrays of scalars go on one line.
// Everything here is safe to call in any rounding mode.
#pragma once

#include <Eigen/Core>
#include <string>

#include "numerics/json_input.hpp"
#include "numerics/eigen_interval.hpp"

namespace sliver {

// Throws std::invalid_argument naming `what` (e.g. "A", "A[1][0]") for a wrong shape or a non-number.
IntervalMatrix json_to_interval_matrix(const Json& value, const std::string& what);
IntervalVector json_to_interval_vector(const Json& value, const std::string& what);

// A double as JSON: the number, or "inf" / "-inf" / "nan"; -0 is written as 0.
Json json_from_double(double v);
// [lo, hi] with json_from_double bounds.
Json json_from_interval(const Interval& x);
Json json_from_matrix(const Eigen::MatrixXd& m);
Json json_from_interval_matrix(const IntervalMatrix& m);

// Serializes like nlohmann's dump(indent) (indent < 0: one line), numbers by format_double.
std::string dump_json(const Json& value, int indent = 2);

}  // namespace sliver
