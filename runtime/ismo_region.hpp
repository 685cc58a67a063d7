// Volume fractions of the ISMO's observer box (e_m, ω̂, α̂, β̂, u) by case of its certificate
// (runtime/ismo_certificate.hpp): switching (the h_s rule gives the condition by construction),
// strip (h_s = 0, handed to the branch and bound), clipped (h_s clipped: the argument does not apply)
// and undecided. Unlike the ISMC region, clipped and undecided boxes leave the claim open.
#pragma once

#include <cstddef>

namespace sliver::runtime {

struct IsmoRegion {
  double switching = 0, strip = 0, clipped = 0, undecided = 0;
  std::size_t boxes = 0;  // boxes examined
  double covered() const { return switching + strip; }
  bool whole() const { return clipped == 0 && undecided == 0; }  // every box covered by a case
};

}  // namespace sliver::runtime
