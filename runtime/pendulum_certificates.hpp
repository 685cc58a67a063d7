// The reaching condition of the paper-002 laws on the pendulum, as a verify problem built from the same
// templated model (plants/inverted_pendulum.hpp) and law (runtime/terminal_smc.hpp) the simulator
// runs. States (e1, σ) (e2 = σ − α e1 − β⌈e1⌋^r), V = ½ σ² (P = diag(0, 1)), rates q = (0, η), so the
// verified condition F = σ σ̇ + η |σ| < 0 is the reaching condition σ σ̇ ≤ −η |σ| (strictly), for
//   every t in [0, 2π/w] (y_d = A sin w t), every disturbance |d| ≤ L_d, every true Θ in the box
//   [Θ̂_i (1 − ρ), Θ̂_i (1 + ρ)] while the law uses Θ̂, the law fed the exact state,
// over ε ≤ |e1| ≤ E, σ_min ≤ |σ| ≤ S: outside the strip |e1| < ε (the law's singularity floor, where
// the law's derivative factor differs from the surface's true one, which is infinite at e1 = 0). The
// two sides e1 ≥ ε and e1 ≤ −ε are two problems (a verify spec's excluded box must lie strictly inside
// the state box, so one box cannot remove the strip). From both: every trajectory that stays in the
// region reaches |σ| ≤ σ_min within (|σ(0)| − σ_min) / η.
#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "runtime/law_pendulum_smc.hpp"
#include "runtime/motor_certificates.hpp"
#include "verify/branch_and_bound.hpp"

namespace sliver::runtime {

struct ReachingCertificateOptions {
  double eta = 1.0;               // η of the reaching condition
  double theta_spread = 0.02;     // ρ: relative half-width of the true-Θ box around Θ̂
  double e1_half_width = 0.6;     // E (rad)
  double sigma_half_width = 2.0;  // S
  double sigma_min = 0.01;        // σ_min
  double min_width = 1e-3;
};

// side = +1: ε ≤ e1 ≤ E; side = −1: −E ≤ e1 ≤ −ε.
LoopProblem pendulum_reaching_problem(const PendulumSmcParams& law, const ReachingCertificateOptions& options, int side);

struct ReachingCertificate {
  LoopProblem loop;
  verify::CertifyResult result;
};

// Runs the verifier (V's positive definiteness is not asked: V = ½σ² is only a reaching function).
// `replay_file` not empty: also writes the run's replayable certificate there (write_replay_file).
ReachingCertificate certify_reaching(const LoopProblem& loop, std::size_t max_boxes, int threads = 0,
                                     const std::string& replay_file = "");

// "proved (sup F = ..., N boxes)", "refuted (witness e1 = ..., ...)" or "unknown (P % of the volume proved, N boxes)".
std::string reaching_verdict(const ReachingCertificate& certificate);
// Both sides: proved when both are, refuted (with the witness) when either is, else unknown.
std::string reaching_verdict(const ReachingCertificate& positive, const ReachingCertificate& negative);
// The verifier's result JSON (verify/result_json.hpp).
nlohmann::json verify_result_json(const ReachingCertificate& certificate);

}  // namespace sliver::runtime
