#include "verify/box.hpp"

namespace sliver::verify {

double box_volume(const Box& box) {
  UpwardRounding up;
  double v = 1.0;
  for (const Interval& side : box) v *= side.upper() - side.lower();
  return v;
}

std::vector<double> box_midpoint(const Box& box) {
  std::vector<double> m(box.size());
  for (std::size_t i = 0; i < box.size(); ++i) m[i] = midpoint(box[i]);
  return m;
}

Box split_off_upper_half(Box& box, std::size_t dim) {
  Box upper = box;
  const double m = midpoint(box[dim]);
  box[dim] = Interval(box[dim].lower(), m, true);
  upper[dim] = Interval(m, upper[dim].upper(), true);
  return upper;
}

std::pair<Box, Box> bisect_box(const Box& box, std::size_t dim) {
  Box lower = box;
  Box upper = split_off_upper_half(lower, dim);
  return {std::move(lower), std::move(upper)};
}

Box point_box(const std::vector<double>& point) {
  Box b(point.size());
  for (std::size_t i = 0; i < point.size(); ++i) b[i] = Interval(point[i]);
  return b;
}

}  // namespace sliver::verify
