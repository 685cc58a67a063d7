// Paper 003, state-dependent boundary layer on the two-input cart pendulum: the loop's φ is ultimately
// bounded. Certified claim (runtime/cart_certificates.hpp, the templated plant and law the simulator
// runs): Q̇2 < 0 wherever Q2 = ½ φᵀH2φ ≥ 0.05 in the box |y| ≤ 0.5, |θ| ≤ 0.75, |φ_i| ≤ 3, for every
// disturbance phase, so ‖φ‖ ≤ √(2·0.05/λ_min(H2)) ≈ 0.894 once reached while S1 stays in its box. The
// level 0.025 is too small: refuted with a witness. Exit 0 when both verdicts hold.
#include <cstdio>

#include "runtime/cart_certificates.hpp"
#include "runtime/certificate.hpp"

using namespace sliver;
using namespace sliver::runtime;

int main() {
  Eigen::Matrix2d omega_star;
  omega_star << -3.4, -3.4, 4.0, -4.0;
  const plants::CartPendulumParams plant;
  const BoundaryLayerDesign d =
      make_boundary_layer_design(plant, Eigen::Vector2d(-0.6, -0.6).asDiagonal(), omega_star, 0.1);
  const BoundaryLayerGains gains;  // the paper's state-dependent layer
  CertificateOptions o;
  o.max_boxes = 400000;
  o.threads = 1;
  const Certificate bound = certify_loop(ultimate_bound_problem(plant, d, gains, 0.05, UltimateBoundOptions{}), o);
  const Certificate small = certify_loop(ultimate_bound_problem(plant, d, gains, 0.025, UltimateBoundOptions{}), o);
  std::printf("Q2 >= 0.05 (|phi| <= %.4g): %s\n", ultimate_bound_radius(d, 0.05), verdict_text(bound).c_str());
  std::printf("Q2 >= 0.025: %s\n", verdict_text(small).c_str());
  const bool ok = bound.result.status == verify::CertificateStatus::proved &&
                  small.result.status == verify::CertificateStatus::refuted;
  std::printf("%s\n", ok ? "reproduced" : "NOT reproduced");
  return ok ? 0 : 1;
}
