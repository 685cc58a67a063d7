// replay_bundle: the checker of a certificate bundle (format "sliver-certificate-bundle", kind
// "lyapunov-gain-paving", docs/verify.md "Certificate bundles"), behind `sliver check`.
//
// It confirms the bundle's claim from the file alone: every member's positivity and decrease
// certificates replay (replay_certificate) with status proved; the positivity certificate has the
// shape that makes its proof mean W > 0 for every x != 0 (W a homogeneous polynomial of degree d in
// the states, drift exactly -x_i/d, no diffusion, parameters or constraints, q >= 0, the state box
// around 0); both certificates are about the same W (the same V text, the same constants, the same
// states and exclude box); the decrease certificate's paved parameters have exactly the member's box
// as written ranges; the member boxes lie in the paved box with disjoint interiors; the member count is
// the claim's. A failure names the first failing member.
#pragma once

#include <cstddef>
#include <string>

#include "check/replay.hpp"
#include "numerics/json_input.hpp"

namespace sliver::check {

struct BundleReport {
  bool confirmed = false;
  std::string failure;        // the first failing item, when not confirmed
  std::string kind;
  std::size_t members = 0;
  std::size_t certificates = 0;
  std::size_t leaves = 0;         // over all member certificates
  std::size_t checker_boxes = 0;  // boxes the checker evaluated, over all of them
  double covered_fraction = 0;    // the members' share of the paved box's volume (informative, rounded)
  double seconds = 0;
  double proof_seconds = 0;       // as recorded
};

// True for a document that says it is a certificate bundle (any version).
bool is_certificate_bundle(const Json& document);

// Throws MalformedCertificate for input that is not a bundle of this format.
BundleReport replay_bundle(const Json& bundle, const ReplayOptions& options = {});

}  // namespace sliver::check
