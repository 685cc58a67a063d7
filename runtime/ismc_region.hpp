// The "by construction" half of the ISMC certificate of paper 000 as an executable interval check.
//
// The law (runtime/law_ismc.hpp) evaluates the three-case rule at the point estimate x̂ with the
// true-state enclosure x ∈ x̂ + [Δx_c]. On the rig B = [0, β], so M_j = β·s_j·(P x̃)_2 with s_j the
// definite sign of [x̃_j]: every computed [M_j] is exactly 0 or has the sign of (P[x̃])_2 ("all or
// nothing"). Where some [M_j] is definite, the rule gives Σ_j η_j m_j ≤ c − ε Σ|m_j| at every point of
// the enclosure, hence L V ≤ −qᵀ|x̃| − ε Σ|m_j| < −qᵀ|x̃| for every α, β, T_S of the box (the law's
// guarantee), as long as the applied torque is the commanded one (no saturation).
//
// This check paves the estimate's tracking error ê = x̂ − x_d(t) (2) × t ∈ [0, period] and classifies
// every box, calling the law's own interval code (ismc_amplitudes with enclosures of the inputs over
// the box, widened by 1e-9 to cover the rounding of the point law's double arithmetic for |φ| ≤ 1e5):
//   switching   some [M_j] definite at every point (so the guarantee holds), and the torque
//               |u_FF − kᵀx̂ + u_S + T_S,nom sign ω_d| ≤ torque limit over the box (no saturation);
//   strip       at every point (P[x̃])_2 contains 0 strictly (the law sets u_S = 0), torque within the
//               limit: handed to the branch and bound of ismc_problem (motor_certificates.hpp), which
//               covers every x̃ with |(P x̃)_2| ≤ 2 w, w = |p21| δ1 + |p22| δ2;
//   near_zero   every [x̃_j] contains 0 (u_S = 0): x̃ lies in the box |x̃_j| < 2 δ_j, inside the excluded box;
//   saturated   the commanded torque exceeds the limit at every point: outside the certified region;
//   undecided   the smallest box is still mixed: outside the certified region.
// Volumes are fractions of the whole ê × t box.
#pragma once

#include <Eigen/Dense>
#include <array>
#include <cstddef>
#include <string>

#include "runtime/law_ismc.hpp"
#include "runtime/motor_design.hpp"

namespace sliver::runtime {

struct IsmcRegionOptions {
  Eigen::Vector2d error_half_width{0.5, 5.0};  // |ê_i| ≤ (rad, rad/s)
  double torque_limit = 3.0;                   // N·m
  int max_depth = 21;                          // bisections per box at most (7 per variable on average)
  std::size_t max_boxes = 3000000;             // boxes examined at most (the rest counts undecided)
};

struct IsmcRegion {
  double switching = 0, strip = 0, near_zero = 0, saturated = 0, undecided = 0;  // volume fractions
  std::size_t boxes = 0;  // boxes examined
  double certified() const { return switching + strip; }
};

// ê1, ê2, t.
using IsmcBox = std::array<Interval, 3>;
enum class IsmcBoxKind { switching, strip, near_zero, saturated, split };
// The class of one box (split: mixed, bisect it).
IsmcBoxKind classify_ismc_box(const MotorDesign& design, const IsmcParams& params, const IsmcRegionOptions& options,
                              const IsmcBox& box);

// Throws std::invalid_argument when the premises of the argument are not those of the rig (P not
// exactly symmetric, S_1 ≠ k1: the φ_d terms must cancel for the loop to be periodic in t).
IsmcRegion pave_ismc_region(const MotorDesign& design, const IsmcParams& params, const IsmcRegionOptions& options);

}  // namespace sliver::runtime
