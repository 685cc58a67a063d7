// Paper 000, ISMC on the motor rig: the design condition L V < −qᵀ|x̃| of the law that runs
// (`reproduce ismc-motor`'s loop: control-error box [Δx_c], friction mismatch, the three-case rule every
// sample, torque limit), over every α ∈ [α], β ∈ [β], T_S ∈ [T_S] and t over one driving cycle.
// Two halves: (1) the region paving (runtime/ismc_region.hpp) shows that on every box of ê × t either
// the three-case rule gives the condition by construction with the torque unsaturated, or the law sets
// u_S = 0 inside the strip, or the box is saturated / near 0 (reported, outside the certified region);
// (2) the branch and bound proves the condition in the strip with u_S = 0 (runtime/motor_certificates.hpp).
// Exit 0 when the branch and bound proves the strip and the certified region (switching + strip boxes)
// is at least 25 % of the ê × t box (measured: 28.6 %; the rest is saturated or undecided, where the
// bounds of the point law's η are not tight enough to decide the torque limit).
#include <cstdio>

#include "runtime/certificate.hpp"
#include "runtime/ismc_region.hpp"
#include "runtime/reproduce.hpp"
#include "runtime/scenario.hpp"

using namespace sliver;
using namespace sliver::runtime;

int main() {
  const Scenario sc = build_scenario(ismc_motor_scenario());
  CertificateOptions o;
  o.max_boxes = 400000;
  o.threads = 1;
  const Certificate c = certify_loop(sc.certificate(), o);  // the strip and the region paving
  const IsmcRegion& region = c.region.value();
  std::printf("region: switching %.4f, strip %.4f, near zero %.6f, saturated %.4f, undecided %.6f (%zu boxes)\n",
              region.switching, region.strip, region.near_zero, region.saturated, region.undecided, region.boxes);
  std::printf("strip: %s\n", verdict_text(c).c_str());
  const bool ok = c.result.status == verify::CertificateStatus::proved && region.certified() >= 0.25;
  std::printf("%s\n", ok ? "reproduced" : "NOT reproduced");
  return ok ? 0 : 1;
}
