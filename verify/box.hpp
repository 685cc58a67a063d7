// Boxes: products of closed intervals, one per variable (states first, then parameters).
// Invariant: a Box used by the verifier is nonempty in every coordinate.
#pragma once

#include <vector>

#include "numerics/interval.hpp"

namespace sliver::verify {

using Box = std::vector<Interval>;

// Product of the widths (an upper bound; infinite if any side is unbounded).
double box_volume(const Box& box);
// Midpoint of every side (finite), rounded to nearest.
std::vector<double> box_midpoint(const Box& box);
// Split side `dim` at its midpoint into a lower and an upper half.
std::pair<Box, Box> bisect_box(const Box& box, std::size_t dim);
// The same split in place: `box` becomes the lower half and the upper half is returned (one copy
// of the box instead of two).
Box split_off_upper_half(Box& box, std::size_t dim);
// Degenerate box at a point.
Box point_box(const std::vector<double>& point);

}  // namespace sliver::verify
