// The certificate of the ISMO of paper 000 (runtime/observer_ismo.hpp) as it runs on the motor rig: the
// design condition L V < −q |e1| for the estimation error e = x − x̂, V = ½ eᵀPe, with the robust H_p
// and P of the observer, the three-case rule for h_s, the Itô term of G = [G_p, −H_p G_m √Ts], every
// α ∈ [α], β ∈ [β], friction T_S ∈ [T_S] (the simulated rig's T_S lies inside) and the applied torque
// (the observer is fed the applied, hence already saturated, torque: |u + T_S,nom sign ω_d| ≤ limit).
// Continuous-time condition for the law's h_s (the simulation samples it every Ts).
//
// The stated region: the observer's own variables (e_m, ω̂, α̂, β̂, u) in the box of the options
// (sign ω_d ∈ [0, 1]: the rig's cycle has ω_d ≥ 0), the true errors e1 ∈ [e_m] = e_m + [Δy_m] and
// e2 ∈ [Δx_e,2] (the rule's assumptions: angle noise within δ_y, velocity error within δ_e2).
// Two halves, as for the ISMC:
//  * pave_ismo_region bisects the observer box and evaluates the law's own rule (IsmoRule) over each box:
//      switching  [e_m] has a definite sign at every point and sup([c]/[M]) + ε stays below the law's
//                 clipping bound min(h_max, |e_m| / (|κ_1| Ts)) over the box: the applied h_s is the
//                 rule's, so M h_s < c, i.e. L V < −q|e1|, at every true state of the enclosures (by
//                 construction);
//      strip      every point's [e_m] contains 0 (|e_m| < δ_y): the law sets h_s = 0; covered by the
//                 branch and bound of the problem below;
//      clipped    at every point the rule's h exceeds the clipping bound (a lower bound of every point's
//                 h, from one true configuration of its enclosures, is above the bound's maximum): the
//                 argument does not apply there; not covered (the `clipped` fraction);
//      undecided  the smallest box still mixed, or the budget exhausted: not covered.
//  * ismo_problem: the branch and bound problem of the strip, h_s = 0, true errors |e1| ≤ 2 δ_y,
//    |e2| ≤ δ_e2 outside the box |e1| < 2 δ_y (1 − 2⁻²⁰), |e2| < strip_exclude_e2, every α, β, α̂, β̂, ω̂,
//    u, T_S and sign ω_d = max(sign z, 0) ∈ {0, 1} (z ∈ [−1, 1] a parameter), built
//    from the one model (plants/motor_rig.hpp: the true rig's drift minus the observer's model).
// The ISMO condition is proved on the stated region only when the strip is proved and no box is
// undecided.
#pragma once

#include <Eigen/Dense>
#include <cstddef>

#include "plants/motor_rig.hpp"
#include "runtime/ismc_region.hpp"
#include "runtime/ismo_region.hpp"
#include "runtime/motor_certificates.hpp"
#include "runtime/observer_ismo.hpp"

namespace sliver::runtime {

struct IsmoCertificateOptions {
  double output_error_half_width = 0.5;            // |e_m| ≤ (rad)
  Eigen::Vector2d omega_hat_range{-5.0, 25.0};     // ω̂ (rad/s)
  double strip_exclude_e2 = 0.05;                  // |e2| < this is excluded from the strip problem (rad/s)
  int max_depth = 30;                              // bisections per box at most
  std::size_t max_boxes = 200000;                  // boxes examined at most (the rest counts undecided)
  double min_width = 1e-3;                         // of the branch and bound
};

// e_m, ω̂, α̂, β̂, u.
using IsmoBox = std::array<Interval, 5>;
enum class IsmoBoxKind { switching, strip, clipped, split };

// The observer box of the stated region (u from the torque limit: u = applied − T_S,nom sign ω_d).
IsmoBox ismo_region_box(const MotorDesign& design, const plants::MotorRigParams& plant,
                        const IsmoCertificateOptions& options);
IsmoBoxKind classify_ismo_box(const IsmoRule& rule, const IsmoParams& params, double ts, const IsmoBox& box);

// Volume fractions of the observer box by case (runtime/ismo_region.hpp).
IsmoRegion pave_ismo_region(const MotorDesign& design, const plants::MotorRigParams& plant, const IsmoParams& params,
                            const IsmoGains& gains, double ts, const IsmoCertificateOptions& options);

// The strip problem, with `region` set to the paving above.
LoopProblem ismo_problem(const MotorDesign& design, const plants::MotorRigParams& plant, const IsmoParams& params,
                         const IsmoGains& gains, double ts, const IsmoCertificateOptions& options);

}  // namespace sliver::runtime
