// Correctly rounded elementary functions of one double, rounded down or up (MPFR).
//
// mpfr_lower(f, x) <= f(x) <= mpfr_upper(f, x), each the adjacent double (0 ulps of overestimation,
// up to the subnormal range). These are the reference kernels: slow (about a microsecond) but exact
// in rounding, independent of the CPU rounding mode. Faster kernels must be tested against them.
#pragma once

namespace sliver::mpfr_kernels {

enum class Function { exp, expm1, log, log1p, sin, cos, tan, atan, tanh, sigmoid };
enum class Direction { down, up };

// f(x) rounded in direction d to a double. NaN for x outside f's domain.
double round_directed(Function f, double x, Direction d);
inline double lower(Function f, double x) { return round_directed(f, x, Direction::down); }
inline double upper(Function f, double x) { return round_directed(f, x, Direction::up); }

// x^y (x >= 0) and x^n rounded in direction d; MPFR's special-value rules (0^-1 = inf, 1^inf = 1).
double pow_directed(double x, double y, Direction d);
double pown_directed(double x, long n, Direction d);

// Is there an integer k with (offset + k*period)*pi in [a, b]? false is a proof that no such point
// exists; true means one may exist. offset and period are small exact doubles (0.5, 1, 2, ...).
bool may_contain_pi_multiple(double a, double b, double offset, double period);

// The doubles just below and above pi.
double pi_lower();
double pi_upper();

}  // namespace sliver::mpfr_kernels
