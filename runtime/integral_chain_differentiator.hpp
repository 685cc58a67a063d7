// The integral chain differentiator (ICD) of paper 002, third order:
//   dx̂1/dt = x̂2,  dx̂2/dt = x̂3,  dx̂3/dt = −γ1/ω³ (x̂1 − y) − γ2/ω² x̂2 − γ3/ω x̂3,
// fed the measured position y (held between samples): x̂1 ≈ y, x̂2 ≈ ẏ, x̂3 ≈ ÿ. The error dynamics
// have the characteristic polynomial s³ + (γ3/ω) s² + (γ2/ω²) s + γ1/ω³ (Hurwitz when s³ + γ3 s² + γ2 s
// + γ1 is); with ω = 0.01, γ = (10, 15, 15) its roots are about −1398 and −51 ± 67j rad/s, so the
// differentiator is stiff. It is integrated with explicit RK4 at h = Ts / substeps (default 0.25 ms
// for Ts = 1 ms: λh ≈ −0.35 at the fast pole, far inside RK4's real stability interval [−2.78, 0]).
// Units follow y (rad, rad/s, rad/s²); ω in s.
#pragma once

#include <array>
#include <complex>

namespace sliver::runtime {

struct IcdParams {
  double omega = 0.01;                    // ω (s)
  double gamma1 = 10, gamma2 = 15, gamma3 = 15;
  int substeps = 4;                       // RK4 steps per sample (h = Ts / substeps)
};

class IntegralChainDifferentiator {
 public:
  explicit IntegralChainDifferentiator(IcdParams params = {}, std::array<double, 3> x0 = {0, 0, 0});
  // Integrates over one sample of length dt with y held.
  void advance(double y, double dt);
  // Integrates over dt with y moving linearly from y0 to y1 (a first-order hold: no staircase, whose
  // steps the chain would turn into a ripple of ÿ at the sampling frequency).
  void advance_ramp(double y0, double y1, double dt);
  const std::array<double, 3>& estimate() const { return x_; }
  const IcdParams& params() const { return p_; }
  // The roots of s³ + (γ3/ω) s² + (γ2/ω²) s + γ1/ω³ (eigenvalues of the error dynamics), sorted by
  // real part ascending.
  static std::array<std::complex<double>, 3> poles(const IcdParams& params);

 private:
  void derivative(const std::array<double, 3>& x, double y, std::array<double, 3>& dx) const;
  IcdParams p_;
  std::array<double, 3> x_;
};

}  // namespace sliver::runtime
