// The super-twisting gain region certified with quartic forms: (k1, k2) ∈ [k1_lo, k1_hi] × [k2_lo, k2_hi]
// for a given L is split as a quadtree; on each box one quartic W is fitted over the box's corners
// (super_twisting_quartic_box) and the verifier proves W > 0 and, with k1, k2 as parameters over the box,
// the decrease (super_twisting_quartic_gain_problem). A box is certified when both are proved; otherwise
// it is split down to `min_side`. Boxes with k2_hi ≤ L (unstable) and boxes left of the computed
// necessary and sufficient boundary (k1_hi below k1*(k2) on the box, runtime/super_twisting_boundary.hpp,
// with a 0.02 safety gap) are not searched: they are reported as not certified, never as proved.
// With record_certificates, each certified box keeps its two replayable certificates (positivity and
// decrease of its W), from which a certificate bundle is made (verify/certificate_bundle.hpp).
// Deterministic (one thread, fixed order).
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "numerics/json_input.hpp"
#include "verify/certificate_bundle.hpp"

namespace sliver::runtime {

struct QuarticPavingOptions {
  double L = 1.0;
  double k1_lo = 0.25, k1_hi = 4.0, k2_lo = 0.25, k2_hi = 4.0;
  int initial = 4;               // initial grid initial × initial
  double min_side = 0.1;         // boxes narrower than twice this are not split further
  std::size_t max_boxes = 3000;  // verifier budget per problem
  bool record_certificates = false;  // keep each certified box's two replayable certificates
};

enum class QuarticBoxClass { certified, not_certified, skipped_unstable };

struct QuarticPavedBox {
  double k1_lo, k1_hi, k2_lo, k2_hi;
  QuarticBoxClass cls;
};

// The replayable certificates of one certified box (boxes[box]).
struct QuarticBoxCertificates {
  std::size_t box = 0;
  Json positivity, decrease;
};

struct QuarticPaving {
  std::vector<QuarticPavedBox> boxes;
  std::vector<QuarticBoxCertificates> certificates;  // with record_certificates, in box order
  double fraction_certified = 0;  // of the whole gain box's area
  double fraction_skipped = 0;    // k2 ≤ L or left of the boundary
  std::size_t verifier_calls = 0;
  double seconds = 0;  // verifier time of all calls
};

QuarticPaving super_twisting_quartic_paving(const QuarticPavingOptions& options);

// The certificate bundle of a paving made with record_certificates: one member per certified box,
// the gain box and the members' boxes written in round-trip form (the decrease certificates' ranges).
verify::CertificateBundle quartic_paving_bundle(const QuarticPaving& paving, const QuarticPavingOptions& options,
                                                const std::string& description);

}  // namespace sliver::runtime
