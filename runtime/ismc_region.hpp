// The "by construction" half of the ISMC certificate of paper 000 and the measure of its region.
//
// The law (runtime/law_ismc.hpp) evaluates the three-case rule at the point estimate x̂ with the
// true-state enclosure x ∈ x̂ + [Δx_c]. On the rig B = [0, β], so M_j = β·s_j·(P x̃)_2 with s_j the
// definite sign of [x̃_j]: every computed [M_j] is exactly 0 or has the sign of (P[x̃])_2 ("all or
// nothing"). Every point (ê, t), ê = x̂ − x_d(t) the estimate's tracking error, falls in one of three
// cases (the partition, ismc_partition_premises below checks that it holds with the rounding widenings):
//   switching   some [M_j] definite: the rule gives Σ_j η_j m_j ≤ c − ε Σ|m_j| at every point of the
//               enclosure, hence L V ≤ −qᵀ|x̃| − ε Σ|m_j| < −qᵀ|x̃| for every α, β, T_S (the law's
//               guarantee), as long as the applied torque is the commanded one;
//   strip       no [M_j] definite but some [x̃_j] definite: (P[x̃])_2 ∋ 0 and the law sets u_S = 0; the
//               true error has |(P x̃)_2| ≤ 2 w (+ rounding), w = |p21| δ1 + |p22| δ2, which the branch and
//               bound of ismc_problem (motor_certificates.hpp) covers;
//   near_zero   every [x̃_j] ∋ 0: the true error lies in |x̃_j| ≤ 2 δ_j (+ rounding), inside the excluded box.
// So the condition holds at every point of R = {(ê, t): |commanded torque| ≤ limit} outside the
// excluded box once the branch and bound proves the strip: no paving is needed for that claim. The
// paving below measures R: it classifies boxes of ê × t ∈ [−h, h] × [0, period] by their case and by
// whether the commanded torque u_FF − kᵀx̂ + u_S + T_S,nom sign ω_d stays within the limit at all their
// points (in R), exceeds it at all (saturated) or neither is shown at the smallest box (undetermined:
// these points are covered by the claim where they are in R, only their membership is unknown). R's
// volume fraction lies in [switching + strip + near_zero, that + undetermined].
//
// The law's intervals at a point are functions of the point; over a box the paving encloses the
// *endpoints* of each of them (lower endpoint in one interval, upper in another), following the law's
// operations one by one with the rounding of each operation widened by two ulps, so the enclosure of
// η (and of the torque) shrinks to the point law's value as the box shrinks. Inputs are widened by
// 1e-9 for the point law's double arithmetic (reference, u_FF − kᵀx̂) for |φ| ≤ 1e5 rad.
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
  std::size_t max_boxes = 3000000;             // boxes examined at most (the rest counts undetermined)
};

// Volume fractions of the ê × t box. switching, strip and near_zero: boxes of that case wholly in R.
struct IsmcRegion {
  double switching = 0, strip = 0, near_zero = 0, saturated = 0, undetermined = 0;
  std::size_t boxes = 0;  // boxes examined
  double in_region_lower() const { return switching + strip + near_zero; }
  double in_region_upper() const { return switching + strip + near_zero + undetermined; }
};

// ê1, ê2, t.
using IsmcBox = std::array<Interval, 3>;
enum class IsmcBoxKind { switching, strip, near_zero, saturated, split };
// The class of one box (split: the torque or the case is mixed, bisect it).
IsmcBoxKind classify_ismc_box(const MotorDesign& design, const IsmcParams& params, const IsmcRegionOptions& options,
                              const IsmcBox& box);

// Enclosures over a box of the point law's switching amplitudes η_j and of its commanded torque
// (u_FF − kᵀx̂ + u_S + T_S,nom sign ω_d, before the rounding of the final double sum), for a box whose
// sign pattern of [x̃] and case are the same at all its points; `decided` false otherwise.
struct IsmcBoxBounds {
  bool decided = false;
  IsmcBoxKind kind = IsmcBoxKind::split;  // switching, strip or near_zero when decided
  std::array<Interval, 2> eta{Interval(0.0), Interval(0.0)};
  Interval torque{0.0};
};
IsmcBoxBounds ismc_box_bounds(const MotorDesign& design, const IsmcParams& params, const IsmcBox& box);

// Throws std::invalid_argument when the premises of the argument are not those of the rig (P not
// exactly symmetric, S_1 ≠ k1: the φ_d terms must cancel for the loop to be periodic in t).
IsmcRegion pave_ismc_region(const MotorDesign& design, const IsmcParams& params, const IsmcRegionOptions& options);

// The bounds the branch and bound of the strip must cover for the partition above to be complete,
// each rounded up: layer ≥ 2 w plus the rounding of the law's (P[x̃])_2 and of its reference;
// offset ≥ Σ|k_i| δ_i plus the 1e-9 of the law's double u_FF − kᵀx̂; near ≥ 2 δ_i plus rounding (the
// excluded box must contain it).
struct IsmcStripBounds {
  double layer = 0, offset = 0;
  std::array<double, 2> near{0, 0};
};
IsmcStripBounds ismc_strip_bounds(const IsmcParams& params);

}  // namespace sliver::runtime
