// Plant models (plants/): the 000 motor rig and its driving cycle, the Itô example, the 004 tutorial
// perturbation and the electropneumatic actuator (flow model, sliding-variable model, inversion).
#include <catch2/catch.hpp>

#include <cmath>

#include "plants/adaptive_tutorial.hpp"
#include "plants/electropneumatic.hpp"
#include "plants/ito_scalar.hpp"
#include "plants/motor_rig.hpp"

using namespace sliver::plants;

TEST_CASE("driving cycle: periodic 8 s, rate in [0, peak], consistent derivatives", "[plants]") {
  const DrivingCycle c;
  const double h = 1e-5;
  for (double t = 0.0; t < 16.0; t += 0.37) {
    const auto s = c.at(t);
    CHECK(s.rate >= 0.0);
    CHECK(s.rate <= c.peak_rate + 1e-12);
    CHECK(c.at(t + c.period).rate == Approx(s.rate).margin(1e-9));
    CHECK((c.at(t + h).angle - c.at(t - h).angle) / (2 * h) == Approx(s.rate).margin(1e-6));
    CHECK((c.at(t + h).rate - c.at(t - h).rate) / (2 * h) == Approx(s.acceleration).margin(1e-5));
  }
  CHECK(c.at(4.0).rate == Approx(c.peak_rate));
  CHECK(c.at(8.0).angle == Approx(c.peak_rate * 4.0));  // Ω·P/2 per cycle
}

TEST_CASE("motor rig: parameters inside the paper's box, friction opposes motion", "[plants]") {
  const MotorRigParams p;
  CHECK(p.alpha() >= p.alpha_lo);
  CHECK(p.alpha() <= p.alpha_hi);
  CHECK(p.beta() >= p.beta_lo);
  CHECK(p.beta() <= p.beta_hi);
  double dx[2];
  const double moving[2] = {0.0, 1.0};
  motor_rig_drift(p, moving, 0.0, dx);
  CHECK(dx[0] == 1.0);
  CHECK(dx[1] == Approx((-p.damping - p.static_friction) / p.inertia));
  const double still[2] = {0.0, 0.0};
  motor_rig_drift(p, still, 0.0, dx);
  CHECK(dx[1] == 0.0);  // sign(0) = 0
}

TEST_CASE("Itô example: analytic mean-square rate changes sign at sqrt(2)", "[plants]") {
  CHECK(ito_scalar_mean_square_rate(std::sqrt(2.0)) == Approx(0.0).margin(1e-15));
  CHECK(ito_scalar_mean_square_rate(1.41) < 0);
  CHECK(ito_scalar_mean_square_rate(1.42) > 0);
  const ItoScalarParams p{1.5, 1.0};
  CHECK(ito_scalar_diffusion(p, 2.0) == 3.0);
}

TEST_CASE("tutorial perturbation: bounded by 300, reaches it, changes sign", "[plants]") {
  const AdaptiveTutorialParams p;
  double lo = 1e9, hi = -1e9;
  for (double t = 0; t <= 300; t += 0.01) {
    lo = std::min(lo, tutorial_psi(p, t));
    hi = std::max(hi, tutorial_psi(p, t));
  }
  CHECK(hi <= p.psi_bound());
  CHECK(hi > 299.9);
  CHECK(lo < 0);
  CHECK(lo >= -100.0 - 1e-9);
}

TEST_CASE("orifice flow: zero at equal pressures, signed, choked below the critical ratio", "[plants]") {
  const double r = 287.0, T = 293.15, a = 1e-6;
  CHECK(orifice_mass_flow(a, 5e5, 5e5, r, T) == 0.0);
  CHECK(orifice_mass_flow(a, 5e5, 3e5, r, T) > 0.0);
  CHECK(orifice_mass_flow(a, 3e5, 5e5, r, T) == Approx(-orifice_mass_flow(a, 5e5, 3e5, r, T)));
  // Choked: independent of the downstream pressure below 0.528 p_up.
  CHECK(orifice_mass_flow(a, 7e5, 1e5, r, T) == Approx(orifice_mass_flow(a, 7e5, 2e5, r, T)));
  // Monotone in the pressure drop.
  CHECK(orifice_mass_flow(a, 7e5, 6e5, r, T) < orifice_mass_flow(a, 7e5, 5e5, r, T));
}

TEST_CASE("electropneumatic sliding model predicts dσ/dt of the plant and inverts it", "[plants]") {
  ElectropneumaticParams p;
  p.mass = p.nominal_mass;  // model and plant agree
  p.flow_scale = 1.0;
  const double lambda = 33.0;
  const double x[4] = {5.2e5, 4.1e5, 0.12, 0.05};
  const double t = 0.7;
  for (double u : {2.5, -3.0}) {
    // dσ/dt by a central difference along the plant's flow (the reference moves with t).
    const double h = 1e-7;
    auto sigma_at = [&](double dt) {
      double dx[4], xs[4];
      electropneumatic_drift(p, x, u, dx);
      for (int i = 0; i < 4; ++i) xs[i] = x[i] + dt * dx[i];
      return electropneumatic_sliding_variable(xs, electropneumatic_acceleration(p, xs, p.mass), lambda,
                                               electropneumatic_reference(t + dt));
    };
    const double numeric = (sigma_at(h) - sigma_at(-h)) / (2 * h);
    const auto m = electropneumatic_sliding_model(p, x, electropneumatic_acceleration(p, x, p.mass), lambda,
                                                  electropneumatic_reference(t));
    CHECK(m.gamma_pos > 0);
    CHECK(m.gamma_neg > 0);
    const double predicted = m.psi + (u > 0 ? m.gamma_pos : m.gamma_neg) * u;
    CHECK(numeric == Approx(predicted).epsilon(1e-4));
    // Inversion: Ψ + Γ(u) u hits the target for either sign of the solution.
    for (double target : {m.psi + 40.0, m.psi - 40.0}) {
      const double v = invert_sliding_model(m, target);
      CHECK(m.psi + (v > 0 ? m.gamma_pos : m.gamma_neg) * v == Approx(target));
    }
  }
}
