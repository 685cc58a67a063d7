// Paper 001, super-twisting: Levant's setting k1 = 1.5 √L, k2 = 1.1 L (L = 1) makes the closed loop
// ẋ1 = −k1⌈x1⌋^{1/2} + x2, ẋ2 = −k2 sign x1 + ρ, |ρ| ≤ L finite-time stable (Seeber & Horn 2017 prove
// it by hand). Here it is certified with a homogeneous quartic form W in ζ = (⌈x1⌋^{1/2}, x2)
// (runtime/super_twisting_certificate.hpp): (1) W > 0 and (2) ∇W·g + q‖ζ‖₁ < 0 on the annulus
// 3/4 ≤ ‖ζ‖∞ ≤ 1 for every ρ, both proved by the verifier, with a finite reaching-time bound;
// (3) the setting lies inside the numerically computed necessary and sufficient region (the worst-case
// half revolution contracts) and no random admissible perturbation contracts less than the worst case.
// Exit code 0 when all hold.
#include <algorithm>
#include <cmath>
#include <cstdio>

#include "runtime/certificate.hpp"
#include "runtime/super_twisting_boundary.hpp"
#include "runtime/super_twisting_certificate.hpp"

using namespace sliver;
using namespace sliver::runtime;

int main() {
  CertificateOptions o;
  o.max_boxes = 400000;
  const SuperTwistingGains g{1.5, 1.1, 1.0};
  const SuperTwistingQuartic f = super_twisting_quartic(g);
  const double q = super_twisting_quartic_rate(f);
  std::printf("W = %s, sampled margin %g, q = %g\n", super_twisting_quartic_text(f).c_str(), f.sampled_margin, q);
  const Certificate pos = certify_loop(super_twisting_quartic_positivity(f, super_twisting_quartic_positivity_rate(f)), o);
  std::printf("W > 0 on 3/4 <= |zeta| <= 1: %s\n", verdict_text(pos).c_str());
  const Certificate dec = certify_loop(super_twisting_quartic_problem(g, f, q), o);
  const double t = super_twisting_quartic_time_factor(f, q);
  std::printf("k1 = 1.5, k2 = 1.1, L = 1, W decreases: %s; T <= %g W(0)^(1/4)\n", verdict_text(dec).c_str(), t);
  // The verifier's own positive-definiteness test looks at the Hessian at 0, which vanishes for a quartic:
  // positivity is the first problem instead, so both are read as plain proofs of their conditions.
  const auto proved = [](const Certificate& c) { return c.result.status == verify::CertificateStatus::proved; };
  bool ok = proved(pos) && proved(dec) && std::isfinite(t);

  const double R = super_twisting_contraction(1.5, 1.1, 1.0), k1min = super_twisting_k1_boundary(1.1, 1.0);
  double random_max = 0;
  for (unsigned seed = 0; seed < 8; ++seed)
    random_max = std::max(random_max, super_twisting_contraction_random(1.5, 1.1, 1.0, seed, 0.05));
  std::printf("worst-case half revolution R = %g < 1; random perturbations: at most %g; boundary k1 = %g at k2 = 1.1\n", R,
              random_max, k1min);
  ok = ok && R < 1 && random_max <= R && k1min < 1.5;
  std::printf("%s\n", ok ? "claim reproduced" : "claim NOT reproduced");
  return ok ? 0 : 1;
}
