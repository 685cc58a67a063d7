#include "runtime/super_twisting_boundary.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

namespace sliver::runtime {

namespace {

// dx1/dx2 = (k1 √x1 − x2)/c with ẋ2 = −c, c = k2 − ρ ∈ [k2 − L, k2 + L]. Going down in x2, x1 rises
// while x2 > k1 √x1 (ẋ1 > 0) and falls after; the worst case keeps x1 as large as possible at every
// level of x2 (comparison principle for this scalar equation), so it takes the smallest c (ρ = +L)
// while x1 rises and the largest (ρ = −L) while it falls: ρ = L sign(ẋ1).
double slope(double k1, double k2, double L, double x1, double x2) {
  const double v = k1 * std::sqrt(std::max(x1, 0.0)) - x2;  // −ẋ1
  return v / (v < 0 ? k2 - L : k2 + L);
}

// RK4 in x2 from x2 = a down to x2 = b (b < a) or until x1 returns to 0; returns x1 at b, and sets
// `crossed` with the x2 of the crossing when x1 reached 0 first.
double sweep(double k1, double k2, double L, double x1, double a, double b, double h, bool& crossed,
             double& x2_cross) {
  crossed = false;
  double x2 = a;
  while (x2 > b) {
    const double s = std::min(h, x2 - b);
    const double d = -s;  // x2 decreases
    const double f1 = slope(k1, k2, L, x1, x2), f2 = slope(k1, k2, L, x1 + 0.5 * d * f1, x2 + 0.5 * d);
    const double f3 = slope(k1, k2, L, x1 + 0.5 * d * f2, x2 + 0.5 * d), f4 = slope(k1, k2, L, x1 + d * f3, x2 + d);
    const double next = x1 + d * (f1 + 2 * f2 + 2 * f3 + f4) / 6;
    if (next <= 0 && x2 < a) {  // linear interpolation of the crossing inside this step
      crossed = true;
      x2_cross = x2 - s * x1 / (x1 - next);
      return 0;
    }
    x1 = std::max(next, 0.0);
    x2 += d;
  }
  return x1;
}

}  // namespace

double super_twisting_contraction(double k1, double k2, double L) {
  if (!(k2 > L)) return std::numeric_limits<double>::infinity();
  constexpr double h = 1e-4;
  bool crossed = false;
  double x2c = 0;
  // x1 > 0 from the start (ẋ1 = 1) to the next crossing; the sweep goes down in x2 in stretches
  // until x1 returns to 0 (x2 falls at least at the rate k2 − L > 0, so it does).
  double x1 = 0, top = 1.0;
  for (int stretch = 0; stretch < 10000; ++stretch) {
    x1 = sweep(k1, k2, L, x1, top, top - 1.0, h, crossed, x2c);
    if (crossed) return -x2c;
    top -= 1.0;
  }
  return std::numeric_limits<double>::infinity();
}

double super_twisting_k1_boundary(double k2, double L) {
  if (!(k2 > L)) return std::numeric_limits<double>::infinity();
  double lo = 0, hi = 1;
  while (super_twisting_contraction(hi, k2, L) >= 1) {
    lo = hi;
    hi *= 2;
    if (hi > 1e6) return std::numeric_limits<double>::infinity();
  }
  while (hi - lo > 1e-6 * std::max(1.0, hi)) {
    const double mid = 0.5 * (lo + hi);
    (super_twisting_contraction(mid, k2, L) < 1 ? hi : lo) = mid;
  }
  return hi;
}

double super_twisting_contraction_random(double k1, double k2, double L, unsigned seed, double dwell) {
  std::mt19937 gen(seed);
  std::bernoulli_distribution coin(0.5);
  constexpr double dt = 1e-5;
  double x1 = 0, x2 = 1, t = 0, next_switch = 0, rho = 0;
  bool left = false;  // x1 became positive
  for (long i = 0; i < 200000000L; ++i) {
    if (t >= next_switch) {
      rho = coin(gen) ? L : -L;
      next_switch += dwell;
    }
    // Midpoint step of ẋ1 = −k1 √x1 + x2, ẋ2 = −k2 + ρ on x1 ≥ 0.
    const double a1 = -k1 * std::sqrt(std::max(x1, 0.0)) + x2, a2 = -k2 + rho;
    const double m1 = x1 + 0.5 * dt * a1, m2 = x2 + 0.5 * dt * a2;
    const double n1 = x1 + dt * (-k1 * std::sqrt(std::max(m1, 0.0)) + m2), n2 = x2 + dt * a2;
    if (left && n1 <= 0) return -(x2 + (n2 - x2) * x1 / (x1 - n1));
    left = left || n1 > 0;
    x1 = n1, x2 = n2, t += dt;
  }
  return std::numeric_limits<double>::infinity();
}

}  // namespace sliver::runtime
