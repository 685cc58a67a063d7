// The sliding surfaces and laws of paper 002 for a second-order plant ẋ1 = x2, ẋ2 = f + g u + d,
// errors e1 = x1 − y_d, e2 = x2 − ẏ_d, r = q/p (p, q odd, q < p < 2q):
//   σ = e2 + α e1 + β ⌈e1⌋^r                                  (⌈x⌋^r = |x|^r sign x)
//   u = (−f̂ + ÿ_d − β r φ(e1) e2 − α e2 − K sign σ) / ĝ,      φ(e1) = max(|e1|, ε)^{r−1}
// One formula, three laws: TSM (surface and law (5): α = 0), FTSM (surface (22), law (26)) and the
// linear-surface baseline "SMC-DD" (β = 0). K = L_d + δ is the switching gain. φ is the derivative
// factor d⌈e1⌋^r/de1 = r |e1|^{r−1}/r, which is infinite at e1 = 0: it is evaluated at |e1| floored to ε
// (the singularity floor; docs/runtime.md says what that costs). Written once on the scalar type
// (plants/model_scalar.hpp): the simulator runs it in double, the reaching-condition certificate
// builds it as an expression.
// The sliding-phase times (the time from e1(0) to e1 = 0 once σ = 0), formulas (8) and (32):
//   TSM:  t_s = p / (β (p − q)) |e1(0)|^{1−r}
//   FTSM: t_s = p / (α (p − q)) ln((α |e1(0)|^{1−r} + β) / β)
#pragma once

#include <cmath>

#include "plants/model_scalar.hpp"

namespace sliver::plants {
inline double abs_pow(double x, double a) { return std::pow(std::fabs(x), a); }
inline double spow(double x, double a) { return std::pow(std::fabs(x), a) * sign(x); }
}  // namespace sliver::plants

namespace sliver::runtime {

// The law's constants (as S: doubles for the simulator, named exact constants for the verifier).
template <class S>
struct TerminalSmcConstants {
  S alpha, beta, ratio, floor, gain;  // α, β, r = q/p, ε, K = L_d + δ
};

template <class S>
S terminal_sliding_variable(const TerminalSmcConstants<S>& c, const S& e1, const S& e2) {
  using plants::spow;
  return e2 + c.alpha * e1 + c.beta * spow(e1, c.ratio);
}

// The derivative factor φ(e1) = max(|e1|, ε)^{r − 1}.
template <class S>
S terminal_derivative_factor(const TerminalSmcConstants<S>& c, const S& e1) {
  using plants::abs;
  using plants::abs_pow;
  using plants::max;
  return abs_pow(max(abs(e1), c.floor), c.ratio - plants::integer<S>(1));
}

// The command, given the model's f̂, ĝ at the estimate, ÿ_d and the sliding variable σ.
template <class S>
S terminal_smc_command(const TerminalSmcConstants<S>& c, const S& f_hat, const S& g_hat, const S& yd_ddot,
                       const S& e1, const S& e2, const S& sigma) {
  using plants::sign;
  return (-f_hat + yd_ddot - c.beta * c.ratio * terminal_derivative_factor(c, e1) * e2 - c.alpha * e2 -
          c.gain * sign(sigma)) /
         g_hat;
}

inline double tsm_settling_time(double p, double q, double beta, double e10) {
  return p / (beta * (p - q)) * std::pow(std::fabs(e10), 1.0 - q / p);
}
inline double ftsm_settling_time(double p, double q, double alpha, double beta, double e10) {
  return p / (alpha * (p - q)) * std::log((alpha * std::pow(std::fabs(e10), 1.0 - q / p) + beta) / beta);
}

// y_d = A sin(w t) and its derivatives.
struct SineReference {
  double amplitude = 0.1, frequency = 1.0;  // A (rad), w (rad/s)
  double value(double t) const { return amplitude * std::sin(frequency * t); }
  double rate(double t) const { return amplitude * frequency * std::cos(frequency * t); }
  double acceleration(double t) const { return -amplitude * frequency * frequency * std::sin(frequency * t); }
};

}  // namespace sliver::runtime
