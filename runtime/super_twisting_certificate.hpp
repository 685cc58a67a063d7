// A verified finite-time stability certificate for the super-twisting closed loop
//   ẋ1 = −k1 ⌈x1⌋^{1/2} + x2,   ẋ2 = −k2 sign(x1) + ρ(t),   |ρ| ≤ L,
// with a quadratic form in ζ = (⌈x1⌋^{1/2}, x2) (Moreno & Osorio 2012). Away from x1 = 0,
// ζ̇ = g(ζ, ρ)/|ζ1| with g = (−k1/2 ζ1 + ζ2/2, −k2 ζ1 + |ζ1| ρ), continuous and homogeneous of degree 1
// (g(κζ, ρ) = κ g(ζ, ρ)). With V = ½ ζᵀPζ the verifier proves ∇V·g + qᵀ|ζ| < 0 on the ∞-norm annulus
// {r ≤ ‖ζ‖∞ ≤ 1}, every ρ ∈ [−L, L]. ∇V·g is homogeneous of degree 2, so the bound on the unit ∞-sphere
// extends to every ζ ≠ 0: ∇V·g ≤ −γ V with γ = min(q)/λmax(P) (‖ζ‖₁ ≥ 1 and V ≤ λmax there), and
// V̇ = ∇V·g/|ζ1| ≤ −γ √(λmin(P)/2) V^{1/2} (|ζ1| ≤ ‖ζ‖₂ ≤ √(2V/λmin)): every trajectory reaches 0 before
// T = 2√2 V(0)^{1/2} / (γ √λmin(P)), for every perturbation with |ρ| ≤ L.
// The form P is found by a sampled search (floating point, P = [[p11, p12], [p12, 1]]); only the
// verifier's answer is a proof. A refutation refutes this V, not the stability of the loop.
#pragma once

#include <Eigen/Dense>
#include <array>
#include <string>

#include "runtime/motor_certificates.hpp"

namespace sliver::runtime {

struct SuperTwistingGains {
  double k1 = 1.5, k2 = 1.1, L = 1.0;
};

struct SuperTwistingForm {
  Eigen::Matrix2d P;
  double sampled_worst = 0;  // max of ∇V·g over the sampled unit circle and ρ = ±L (< 0 is promising)
};

// The quadratic form with the smallest sampled worst case over a grid of (p11, p12), then refined.
SuperTwistingForm super_twisting_form(const SuperTwistingGains& gains);

// The inner radius r of the annulus the verifier covers (the outer one is 1).
constexpr double kSuperTwistingInnerRadius = 0.5;

// The verifier's problem for V = ½ ζᵀPζ and rates q (the annulus above, ρ a parameter in [−L, L]).
LoopProblem super_twisting_problem(const SuperTwistingGains& gains, const Eigen::Matrix2d& P, const Eigen::Vector2d& q);

// Rates that leave half the sampled margin: q_i = r²·|worst|/4 (0 when the sampled worst is ≥ 0).
Eigen::Vector2d super_twisting_rates(const SuperTwistingForm& form);

// The gain paving's problem: k1 ∈ [k1_lo, k1_hi], k2 ∈ [k2_lo, k2_hi] (k2_lo > 0) as parameters beside ρ,
// with the form of Moreno & Osorio that depends on the gains, V = ½((4k2 + k1²)ζ1² − 2k1ζ1ζ2 + 2ζ2²)
// (positive definite for k2 > 0: its determinant is 8k2 + k1²), q = 0: a certified parameter box has
// sup F < 0 on the compact annulus, a strict margin, which is all the homogeneity argument needs.
verify::ItoProblem super_twisting_gain_problem(double L, double k1_lo, double k1_hi, double k2_lo, double k2_hi);

// Upper bound (outward rounded) of the reaching time T / V(0)^{1/2} the proof gives, for P and q.
double super_twisting_time_factor(const Eigen::Matrix2d& P, const Eigen::Vector2d& q);

// A less conservative certificate: a homogeneous quartic form in ζ,
//   W(ζ) = c0 ζ1⁴ + c1 ζ1³ζ2 + c2 ζ1²ζ2² + c3 ζ1ζ2³ + c4 ζ2⁴,
// the Lyapunov function V = W (smooth in ζ; in x it is continuous, and absolutely continuous along every
// trajectory, which crosses x1 = 0 transversally). Two verifier problems, both on the ∞-norm annulus
// {r ≤ ‖ζ‖∞ ≤ 1}, r = kSuperTwistingQuarticInnerRadius:
//  * positivity, with Euler's identity ∇W·ζ = 4W: drift −ζ/4 gives the condition −W + q‖ζ‖₁ < 0, so W > 0
//    on the annulus, hence (degree 4) on every ζ ≠ 0;
//  * decrease, ∇W·g + q‖ζ‖₁ < 0 for every ρ ∈ [−L, L], with g the time-changed field above.
// By homogeneity ∇W·g ≤ −q ‖ζ‖∞⁴ everywhere, so Ẇ = ∇W·g/|ζ1| ≤ −q ‖ζ‖∞³ ≤ −q (W/C)^{3/4} with
// C = Σ|c_j| ≥ max of W on the unit ∞-sphere: every trajectory reaches 0 before T = 4 C^{3/4} W(0)^{1/4}/q.
// The coefficients come from a sampled linear program (NLopt SLSQP, floating point): maximise the margin
// t with ∇W·g(ζ_j, ±L) ≤ −t, 0.001 ≤ W(ζ_j) ≤ 1 on samples ζ_j of the unit ∞-sphere; only the verifier's
// answers are proofs. The coefficients are rounded to 7 significant digits; the proofs are about the
// doubles nearest to those decimals, taken exactly.
struct SuperTwistingQuartic {
  std::array<double, 5> c{};
  double sampled_margin = 0;  // min over the samples of −max_ρ ∇W·g (W ≤ 1 there): > 0 is promising
  double sampled_min = 0;     // min of W over the samples of the unit ∞-sphere
};

SuperTwistingQuartic super_twisting_quartic(const SuperTwistingGains& gains);

// One W for a whole gain box: the same program with the decrease rows at the box's corners (for fixed ζ,
// ∇W·g is affine in (k1, k2, ρ), so the corners bound it over the box); `samples` intervals per side of
// the sampled half sphere (200 for a single pair). The margin is the smallest over the corners.
SuperTwistingQuartic super_twisting_quartic_box(double L, double k1_lo, double k1_hi, double k2_lo, double k2_hi,
                                                int samples);

constexpr double kSuperTwistingQuarticInnerRadius = 0.75;

// The rate that leaves half the sampled margin on the annulus: q = r³·t/4 (0 when t ≤ 0).
double super_twisting_quartic_rate(const SuperTwistingQuartic& form);

// The rate of the positivity problem: q = r³·min W/4 (0 when the sampled minimum is ≤ 0).
double super_twisting_quartic_positivity_rate(const SuperTwistingQuartic& form);

// W as text, "c0*z1^4 + ..." with the coefficients' exact decimals.
std::string super_twisting_quartic_text(const SuperTwistingQuartic& form);

// The decrease problem and the positivity problem above, rate q on both states (each its own rate).
LoopProblem super_twisting_quartic_problem(const SuperTwistingGains& gains, const SuperTwistingQuartic& form, double q);
LoopProblem super_twisting_quartic_positivity(const SuperTwistingQuartic& form, double q);

// The decrease problem with the gains as parameters, k1 ∈ [k1_lo, k1_hi], k2 ∈ [k2_lo, k2_hi] (beside ρ),
// for one fixed W and q = 0 (a proof is a strict margin on the compact annulus for every gain pair of
// the box, which with the positivity of W is all the argument needs).
verify::ItoProblem super_twisting_quartic_gain_problem(const SuperTwistingQuartic& form, double L, double k1_lo,
                                                       double k1_hi, double k2_lo, double k2_hi);

// Upper bound (outward rounded) of T / W(0)^{1/4} = 4 C^{3/4}/q.
double super_twisting_quartic_time_factor(const SuperTwistingQuartic& form, double q);

}  // namespace sliver::runtime
