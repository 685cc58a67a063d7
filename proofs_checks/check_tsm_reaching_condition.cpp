// Paper 002, law (5): with the exact model (Θ̂ = Θ) and the switching gain L_d + δ, the TSM surface
// σ = e2 + β⌈e1⌋^{q/p} satisfies σσ̇ = σ(d − (L_d + δ) sign σ) ≤ −δ|σ| for every |d| ≤ L_d, the
// paper's Lyapunov argument. Check on the pendulum (p 9, q 7, β 2, L_d 0.3, δ 3), states (e1, σ) with
// ε ≤ e1 ≤ 0.6 and 0.01 ≤ |σ| ≤ 1, t over one period of y_d = 0.1 sin t: the verifier proves
// σσ̇ ≤ −2.5|σ| and refutes σσ̇ ≤ −3.1|σ| (the bound δ is sharp at d = ±L_d). One side of e1 = 0 only,
// to keep the check cheap (`sliver reproduce ftsmc-pendulum` proves both sides of the FTSMC's).
// Exit code 0 when the claim is reproduced.
#include <cstdio>

#include "runtime/pendulum_certificates.hpp"

using namespace sliver;
using namespace sliver::runtime;

int main() {
  PendulumSmcParams law;
  law.law = "tsm";
  ReachingCertificateOptions o;
  o.theta_spread = 0;  // the exact model
  o.sigma_half_width = 1;
  bool ok = true;
  for (int side : {1}) {
    o.eta = 2.5;
    const ReachingCertificate below = certify_reaching(pendulum_reaching_problem(law, o, side), 200000);
    o.eta = 3.1;
    const ReachingCertificate above = certify_reaching(pendulum_reaching_problem(law, o, side), 200000);
    std::printf("side %+d: eta 2.5 %s; eta 3.1 %s\n", side, reaching_verdict(below).c_str(), reaching_verdict(above).c_str());
    ok = ok && below.result.status == verify::CertificateStatus::proved &&
         above.result.status == verify::CertificateStatus::refuted;
  }
  std::printf("%s\n", ok ? "reproduced" : "NOT reproduced");
  return ok ? 0 : 1;
}
