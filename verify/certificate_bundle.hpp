// A certificate bundle: many replayable certificates (verify/certificate_json.hpp) that make one claim
// together, in one file. The one kind so far, "lyapunov-gain-paving": a parameter box is paved into
// member boxes, and each member holds two certificates about one function W of the states — a
// positivity certificate (W homogeneous of degree d, proved F = grad W . (-x/d) + q|x| < 0 on a box
// minus an exclude box around 0, hence W > 0 for every x != 0 by Euler's identity) and a decrease
// certificate (the decrease condition of W proved with the member's box as the ranges of the paved
// parameters). The bundle claims W positive definite and decreasing on each member box, for members
// whose boxes have disjoint interiors inside the paved box.
// Member certificates carry no proof time (the file is the same for any run); the bundle records the
// whole paving's. Format: docs/verify.md ("Certificate bundles"); `sliver check` replays it.
#pragma once

#include <array>
#include <string>
#include <vector>

#include "numerics/json_input.hpp"

namespace sliver::verify {

constexpr int kBundleVersion = 1;

struct BundleMember {
  std::vector<std::array<std::string, 2>> box;  // the paved parameters' ranges, as written, paved order
  Json positivity, decrease;                     // replayable certificates
};

struct CertificateBundle {
  std::string description;                                // what the paving is (informative)
  std::vector<std::string> paved;                         // the paved parameter names
  std::vector<std::array<std::string, 2>> parameter_box;  // the whole paved box, as written
  std::vector<BundleMember> members;
  double seconds = 0;                                     // proof time of the whole paving
};

// Members packed as zlib + base64 of their compact JSON array. Throws std::invalid_argument when a
// member's box does not have one range per paved parameter.
Json certificate_bundle_json(const CertificateBundle& bundle);

}  // namespace sliver::verify
