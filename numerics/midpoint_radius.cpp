#include "numerics/midpoint_radius.hpp"

#include <algorithm>

namespace sliver {

MidRad MidRad::from_interval(const Interval& x) {
  if (is_empty(x) || !is_bounded(x)) return MidRad(0.0, kInf);
  const double m = midpoint(x);  // inside x
  return MidRad(m, std::max(m - x.lower(), x.upper() - m));  // rounded upward: >= the distances
}

}  // namespace sliver
