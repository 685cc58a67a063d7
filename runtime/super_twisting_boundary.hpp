// The necessary and sufficient stability boundary of the perturbed super-twisting loop
//   ẋ1 = −k1 ⌈x1⌋^{1/2} + x2,   ẋ2 = −k2 sign(x1) + ρ(t),   |ρ| ≤ L,
// computed numerically after Seeber & Horn (2017): the perturbation ρ = L sign(ẋ1) =
// L sign(x2 − k1⌈x1⌋^{1/2}) is the worst case (its trajectory from (0, x2(0)) encloses those of every
// other admissible ρ), and by homogeneity
// (x1, x2, t) ↦ (κ²x1, κx2, κt) the loop is finite-time stable for every such ρ exactly when one
// half revolution of the worst-case trajectory, from (0, 1) to the next crossing (0, −R), contracts:
// R(k1, k2, L) < 1 (R = 1 on the boundary, where a periodic orbit exists). k2 > L is necessary.
// Floating point (the half revolution is integrated with x2 as the independent variable, which is
// monotone on it): these are reference numbers, not proofs.
#pragma once

namespace sliver::runtime {

// |x2| at the end of the worst-case half revolution started at (0, 1); +∞ when k2 ≤ L.
double super_twisting_contraction(double k1, double k2, double L);

// The smallest k1 with R(k1, k2, L) < 1, by bisection to about 1e-6 (R decreases in k1);
// +∞ when k2 ≤ L.
double super_twisting_k1_boundary(double k2, double L);

// R for a piecewise-constant perturbation ρ = L·s_i (s_i ∈ {−1, 1} drawn by `seed`, switching every
// `dwell` time units) from (0, 1) to the next crossing of x1 = 0 (explicit fine steps): the check
// that no admissible perturbation beats the worst case uses it.
double super_twisting_contraction_random(double k1, double k2, double L, unsigned seed, double dwell);

}  // namespace sliver::runtime
