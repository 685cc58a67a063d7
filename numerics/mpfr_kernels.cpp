#include "numerics/mpfr_kernels.hpp"

#include <mpfr.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "numerics/rounding.hpp"

namespace sliver::mpfr_kernels {
namespace {

// One set of MPFR registers per thread: no allocation per call, no sharing between threads.
struct Registers {
  mpfr_t x, y, t, u;
  Registers() {
    mpfr_inits2(64, x, y, t, u, static_cast<mpfr_ptr>(nullptr));
  }
  ~Registers() { mpfr_clears(x, y, t, u, static_cast<mpfr_ptr>(nullptr)); }
};

Registers& registers() {
  thread_local Registers r;
  return r;
}

mpfr_rnd_t mode(Direction d) { return d == Direction::down ? MPFR_RNDD : MPFR_RNDU; }
mpfr_rnd_t opposite(Direction d) { return d == Direction::down ? MPFR_RNDU : MPFR_RNDD; }

}  // namespace

double round_directed(Function f, double x, Direction d) {
  if (std::isnan(x)) return std::numeric_limits<double>::quiet_NaN();
  NearestRounding nearest;  // MPFR's own double conversions are exact then.
  Registers& r = registers();
  const mpfr_rnd_t rnd = mode(d);
  mpfr_set_prec(r.x, 53);
  mpfr_set_d(r.x, x, MPFR_RNDN);  // exact
  if (f == Function::sigmoid) {
    // 1/(1+exp(-x)): each step rounded so the final quotient moves in direction d.
    mpfr_set_prec(r.t, 96);
    mpfr_neg(r.t, r.x, MPFR_RNDN);            // exact
    mpfr_exp(r.t, r.t, opposite(d));          // e^-x moved against d
    mpfr_add_ui(r.t, r.t, 1, opposite(d));    // 1 + e^-x moved against d
    mpfr_ui_div(r.t, 1, r.t, rnd);            // quotient moved with d
    return mpfr_get_d(r.t, rnd);
  }
  mpfr_set_prec(r.y, 53);
  switch (f) {
    case Function::exp: mpfr_exp(r.y, r.x, rnd); break;
    case Function::expm1: mpfr_expm1(r.y, r.x, rnd); break;
    case Function::log: mpfr_log(r.y, r.x, rnd); break;
    case Function::log1p: mpfr_log1p(r.y, r.x, rnd); break;
    case Function::sin: mpfr_sin(r.y, r.x, rnd); break;
    case Function::cos: mpfr_cos(r.y, r.x, rnd); break;
    case Function::tan: mpfr_tan(r.y, r.x, rnd); break;
    case Function::atan: mpfr_atan(r.y, r.x, rnd); break;
    case Function::tanh: mpfr_tanh(r.y, r.x, rnd); break;
    case Function::sigmoid: break;
  }
  return mpfr_get_d(r.y, rnd);
}

double pow_directed(double x, double y, Direction d) {
  NearestRounding nearest;
  Registers& r = registers();
  mpfr_set_prec(r.x, 53);
  mpfr_set_prec(r.t, 53);
  mpfr_set_prec(r.y, 53);
  mpfr_set_d(r.x, x, MPFR_RNDN);
  mpfr_set_d(r.t, y, MPFR_RNDN);
  mpfr_pow(r.y, r.x, r.t, mode(d));
  return mpfr_get_d(r.y, mode(d));
}

double pown_directed(double x, long n, Direction d) {
  NearestRounding nearest;
  Registers& r = registers();
  mpfr_set_prec(r.x, 53);
  mpfr_set_prec(r.y, 53);
  mpfr_set_d(r.x, x, MPFR_RNDN);
  mpfr_pow_si(r.y, r.x, n, mode(d));
  return mpfr_get_d(r.y, mode(d));
}

bool may_contain_pi_multiple(double a, double b, double offset, double period) {
  if (!(a <= b)) return false;
  if (std::isinf(a) || std::isinf(b)) return true;
  NearestRounding nearest;
  Registers& r = registers();
  int ea = 0, eb = 0;
  std::frexp(a, &ea);
  std::frexp(b, &eb);
  // Enough bits that a/pi is known to far beyond its integer part.
  const mpfr_prec_t prec = 96 + std::max({0, ea, eb});
  mpfr_set_prec(r.t, prec);  // pi, rounded as each bound needs
  mpfr_set_prec(r.u, prec);
  // Lower bound of (a/pi - offset)/period.
  mpfr_const_pi(r.t, a >= 0 ? MPFR_RNDU : MPFR_RNDD);
  mpfr_set_d(r.u, a, MPFR_RNDN);
  mpfr_div(r.u, r.u, r.t, MPFR_RNDD);
  mpfr_sub_d(r.u, r.u, offset, MPFR_RNDD);
  mpfr_div_d(r.u, r.u, period, MPFR_RNDD);
  mpfr_ceil(r.u, r.u);  // smallest integer k with point_k >= a (or possibly one below)
  mpfr_set_prec(r.x, prec);
  mpfr_set(r.x, r.u, MPFR_RNDN);  // exact: integer with < prec bits
  // Upper bound of (b/pi - offset)/period.
  mpfr_const_pi(r.t, b >= 0 ? MPFR_RNDD : MPFR_RNDU);
  mpfr_set_d(r.u, b, MPFR_RNDN);
  mpfr_div(r.u, r.u, r.t, MPFR_RNDU);
  mpfr_sub_d(r.u, r.u, offset, MPFR_RNDU);
  mpfr_div_d(r.u, r.u, period, MPFR_RNDU);
  mpfr_floor(r.u, r.u);
  return mpfr_cmp(r.x, r.u) <= 0;
}

double pi_lower() {
  static const double v = [] {
    NearestRounding nearest;
    mpfr_t p;
    mpfr_init2(p, 53);
    mpfr_const_pi(p, MPFR_RNDD);
    const double d = mpfr_get_d(p, MPFR_RNDD);
    mpfr_clear(p);
    return d;
  }();
  return v;
}

double pi_upper() { return std::nextafter(pi_lower(), std::numeric_limits<double>::infinity()); }

}  // namespace sliver::mpfr_kernels
