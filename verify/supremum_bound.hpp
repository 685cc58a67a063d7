// bound_supremum: rigorous two-sided bounds on the maximum of a compiled expression over a box, by
// best-first interval branch-and-bound.
//
// Invariants of the result (for the points of the box where e is defined, IEEE 1788 set semantics):
//   lower <= sup e <= upper, in exact real arithmetic (not just up to rounding);
//   `lower` is the lower endpoint of an interval enclosure of e at the point `argmax` (a double inside
//   the box), so e(argmax) >= lower; `upper` bounds e at every point of the box. Neither is ever NaN.
// If e is defined nowhere on the box (every enclosure empty), sup is -inf: lower = upper = -inf,
// argmax is empty and converged is true. An enclosure with an infinite upper bound keeps upper = +inf.
#pragma once

#include <cstddef>
#include <vector>

#include "numerics/tape.hpp"
#include "verify/box.hpp"

namespace sliver::verify {

struct SupremumOptions {
  double relative_tolerance = 1e-6;  // stop when upper - lower <= tol * max(1, |upper|)
  // Boxes whose every side is at most this wide are not split (0: split until the tolerance or budget).
  double min_width = 0;
  std::size_t max_boxes = 20'000;    // processed boxes; then the current bounds are returned
};

struct SupremumBound {
  // Rigorous: some point of the box has value >= lower (a point value's enclosure lower bound).
  double lower = -kInf;
  double upper = kInf;         // rigorous: every point of the box has value <= upper
  std::vector<double> argmax;  // the point that gave `lower` (inside the box); empty if none did
  std::size_t boxes = 0;       // boxes processed (enclosed); at most max(1, max_boxes)
  bool converged = false;      // the tolerance was met
};

// Bounds sup_{v in box} e(v) for output 0 of `tape` (any number of outputs; only output 0 is used).
// With `absolute_value` true, bounds sup |e(v)| instead. Sound in any caller rounding mode (opens its
// own UpwardRounding scope); sides may be unbounded or degenerate (degenerate sides are never split).
// Throws std::invalid_argument if box.size() != tape.num_variables(), a side is empty, the tape has no
// output, or an option is negative or NaN.
SupremumBound bound_supremum(const expr::Tape& tape, const Box& box, bool absolute_value,
                             const SupremumOptions& options = {});

}  // namespace sliver::verify
