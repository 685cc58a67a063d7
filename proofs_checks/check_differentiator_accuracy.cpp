// Paper 001 / Levant 2003: after convergence the sampled robust exact differentiator of order n has
// |z_i − f^(i)| ≤ μ_i L τ^{n−i+1} (no noise). Measured bound, not a proof: for n = 1..5 with the
// homogeneous (Taylor) discretisation on f = sin t + 0.5 cos(t/2), the sup errors over [20, 30] s at
// four halvings of τ have log-log slopes within 0.15 of n − i + 1, and halving τ shrinks every error.
// Exit code 0 when that holds.
#include <array>
#include <cmath>
#include <cstdio>
#include <vector>

#include "runtime/hosm_differentiator.hpp"
#include "runtime/reproduce_hosm.hpp"

using namespace sliver::runtime;


int main() {
  bool ok = true;
  for (int n = 1; n <= 5; ++n) {
    const double tau_max = n >= 4 ? 0.02 : 0.01;
    std::vector<double> lx;
    std::vector<std::array<double, 6>> ly;
    for (int k = 0; k < 4; ++k) {
      const double tau = std::ldexp(tau_max, -k);
      HosmDifferentiator d(n, hosm_test_lipschitz(n), DifferentiatorScheme::taylor);
      d.reset(hosm_test_signal(0, 0));
      std::array<double, 6> w{};
      const long steps = std::lround(30.0 / tau);
      for (long j = 0; j < steps; ++j) {
        const double t = static_cast<double>(j) * tau;
        if (t >= 20.0)
          for (int i = 0; i <= n; ++i) w[static_cast<std::size_t>(i)] = std::max(w[static_cast<std::size_t>(i)], std::abs(d.z(i) - hosm_test_signal(i, t)));
        d.step(hosm_test_signal(0, t), tau);
      }
      lx.push_back(std::log(tau));
      std::array<double, 6> l{};
      for (int i = 0; i <= n; ++i) l[static_cast<std::size_t>(i)] = std::log(w[static_cast<std::size_t>(i)]);
      ly.push_back(l);
    }
    for (int i = 0; i <= n; ++i) {
      double sx = 0, sy = 0, sxx = 0, sxy = 0;
      bool shrinks = true;
      for (std::size_t k = 0; k < lx.size(); ++k) {
        const double y = ly[k][static_cast<std::size_t>(i)];
        sx += lx[k], sy += y, sxx += lx[k] * lx[k], sxy += lx[k] * y;
        if (k > 0 && !(y < ly[k - 1][static_cast<std::size_t>(i)])) shrinks = false;
      }
      const double m = static_cast<double>(lx.size());
      const double slope = (m * sxy - sx * sy) / (m * sxx - sx * sx);
      const bool fine = shrinks && std::abs(slope - (n - i + 1)) <= 0.15;
      std::printf("n = %d, z_%d: slope %.3f (theory %d)%s\n", n, i, slope, n - i + 1, fine ? "" : "  <- off");
      ok = ok && fine;
    }
  }
  std::printf("%s\n", ok ? "claim reproduced" : "claim NOT reproduced");
  return ok ? 0 : 1;
}
