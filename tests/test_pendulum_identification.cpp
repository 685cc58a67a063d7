// Differential evolution (pagmo2 rand/1/bin) and least squares recovering a known Θ of the pendulum
// regression from noise-free data; the same seed gives the same answer; the reaching-condition
// certificate is refuted when the switching gain is below the disturbance bound.
#include <catch2/catch.hpp>
#include <cmath>

#include "plants/inverted_pendulum.hpp"
#include "runtime/pendulum_certificates.hpp"
#include "runtime/pendulum_identification.hpp"

using namespace sliver::runtime;
namespace plants = sliver::plants;

namespace {

// Noise-free rows of Y Θ = τ along x1 = 0.6 sin(1.3 t), u = 2 cos(0.7 t) (ẍ1 taken from the model).
PendulumRegression exact_rows(const std::array<double, 3>& theta) {
  const int n = 200;
  PendulumRegression r;
  r.Y.resize(n, 3);
  r.tau.resize(n);
  for (int i = 0; i < n; ++i) {
    const double t = 0.05 * i, x1 = 0.6 * std::sin(1.3 * t), x2 = 0.78 * std::cos(1.3 * t), u = 2 * std::cos(0.7 * t);
    const auto m = plants::pendulum_model(theta, x1, x2);
    const double xdd = m.f + m.g * u, s = std::sin(x1), c = std::cos(x1);
    r.Y.row(i) << xdd, -s, x2 * x2 * s * c - xdd * c * c;
    r.tau(i) = u * c;
  }
  return r;
}

}  // namespace

TEST_CASE("least squares and DE recover a known Theta from noise-free data") {
  const std::array<double, 3> theta{1.52, 18.62, 0.24};
  const PendulumRegression r = exact_rows(theta);
  const Eigen::Vector3d ls = least_squares_theta(r);
  for (int i = 0; i < 3; ++i) CHECK(ls(i) == Approx(theta[static_cast<std::size_t>(i)]).epsilon(1e-9));
  sliver::synthesis::DifferentialEvolutionOptions o;  // NP 90, G 200, F 0.6, CR 0.5
  const IdentificationResult de = identify_theta_de(r, {0.5, 5, 0.05}, {5, 50, 1}, o);
  for (int i = 0; i < 3; ++i) CHECK(de.theta(i) == Approx(theta[static_cast<std::size_t>(i)]).epsilon(1e-3));
  CHECK(de.criterion < 1e-6);
  CHECK(de.de.convergence.size() == 201);
  CHECK(de.de.convergence.back() <= de.de.convergence.front());
  CHECK(de.de.evaluations == 90u * 201u);
  // Deterministic for a seed.
  const IdentificationResult again = identify_theta_de(r, {0.5, 5, 0.05}, {5, 50, 1}, o);
  CHECK(again.theta == de.theta);
  CHECK_THROWS_AS(identify_theta_de(r, {5, 5, 0.05}, {0.5, 50, 1}, o), std::invalid_argument);
}

TEST_CASE("the reaching condition is refuted when the switching gain is below L_d") {
  PendulumSmcParams law;  // FTSMC, L_d 0.3
  law.delta = -0.1;       // K = 0.2 < L_d
  ReachingCertificateOptions o;
  o.eta = 0.05;
  const ReachingCertificate c = certify_reaching(pendulum_reaching_problem(law, o, 1), 20000, 1);
  REQUIRE(c.result.status == sliver::verify::CertificateStatus::refuted);
  REQUIRE(c.result.witness);
  // The witness's disturbance (variable index: e1, sigma, theta1..3, d, t) pushes against the gain.
  CHECK(std::abs(c.result.witness->point[5]) > 0.2);
  CHECK(reaching_verdict(c).rfind("refuted", 0) == 0);
}
