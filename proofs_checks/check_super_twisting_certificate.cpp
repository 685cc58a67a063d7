// Paper 001, super-twisting: for k1 = 2, k2 = 1.5, L = 1 the closed loop ẋ1 = −k1⌈x1⌋^{1/2} + x2,
// ẋ2 = −k2 sign x1 + ρ, |ρ| ≤ L is finite-time stable, certified with V = ½ζᵀPζ in ζ = (⌈x1⌋^{1/2}, x2)
// on the annulus 1/2 ≤ ‖ζ‖∞ ≤ 1 (runtime/super_twisting_certificate.hpp).
// Checks: (1) the certificate is proved, with a finite reaching-time bound; (2) the homogeneity the
// reduction rests on: the time-changed field g(ζ, ρ) is homogeneous of degree 1, so the decrease
// condition on the annulus scaled by 2 with rates 2q is 4 times the original one; the verifier proves
// it there too (an independent proof on 1 ≤ ‖ζ‖∞ ≤ 2); (3) the pair k2 = 0.9 < L, unstable, is refuted
// for the form its search returns. Exit code 0 when all three hold.
#include <cmath>
#include <cstdio>

#include "runtime/certificate.hpp"
#include "runtime/super_twisting_certificate.hpp"

using namespace sliver;
using namespace sliver::runtime;

int main() {
  CertificateOptions o;
  o.max_boxes = 200000;
  const SuperTwistingGains g{2.0, 1.5, 1.0};
  const SuperTwistingForm f = super_twisting_form(g);
  const Eigen::Vector2d q = super_twisting_rates(f);
  const Certificate c = certify_loop(super_twisting_problem(g, f.P, q), o);
  const double t = super_twisting_time_factor(f.P, q);
  std::printf("k1 = 2, k2 = 1.5, L = 1 on 1/2 <= |zeta| <= 1: %s; T <= %g V(0)^(1/2)\n", verdict_text(c).c_str(), t);
  bool ok = c.certified() && std::isfinite(t);

  // The scaled annulus: states in [-2, 2]² minus (-1, 1)², rates 2q.
  LoopProblem scaled = super_twisting_problem(g, f.P, 2.0 * q);
  for (auto& s : scaled.problem.states) s.outer = s.inner = Interval(-2.0, 2.0);
  for (auto& e : scaled.problem.exclude) e.interior = e.outer = Interval(-1.0, 1.0);
  const Certificate cs = certify_loop(scaled, o);
  std::printf("same V on 1 <= |zeta| <= 2 with rates 2q: %s\n", verdict_text(cs).c_str());
  ok = ok && cs.certified();

  const SuperTwistingGains bad{1.5, 0.9, 1.0};
  const SuperTwistingForm fb = super_twisting_form(bad);
  const Certificate cb = certify_loop(super_twisting_problem(bad, fb.P, Eigen::Vector2d(0.01, 0.01)), o);
  std::printf("k1 = 1.5, k2 = 0.9 < L: %s\n", verdict_text(cb).c_str());
  ok = ok && cb.result.status == verify::CertificateStatus::refuted;
  std::printf("%s\n", ok ? "claim reproduced" : "claim NOT reproduced");
  return ok ? 0 : 1;
}
