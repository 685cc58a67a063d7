// Speed of sliver's interval arithmetic against plain doubles, the old MPFR-backed sliver kernels and
// MPFI (53 bits), in ns per operation.
//
// Every benchmark cycles through the same arrays of kN random inputs (so branch prediction and caches
// see varied data, not one repeated argument); one benchmark iteration is one operation, so the
// reported time is the time per operation. Each result goes through benchmark::DoNotOptimize, which
// also keeps the compiler from vectorizing the plain-double loops (a scalar baseline).
//  * double_*: libm / hardware, round-to-nearest.
//  * interval_*: sliver::Interval inside one sliver::UpwardRounding scope (the rigorous kernels of
//    numerics/fast_kernels.hpp for sin/cos/exp/log/...; Boost.Interval for + - * /).
//  * old_sliver_*: the interval functions as they were before the fast kernels: endpoint values from
//    mpfr_kernels (correctly rounded MPFR) and, for sin, mpfr_kernels::may_contain_pi_multiple.
//  * mpfi_*: mpfi_add, mpfi_sub, mpfi_mul, mpfi_div, mpfi_sin, mpfi_exp, mpfi_log at 53 bits.
//  * point_*: one fast kernel enclosure of f(x) at a double (both bounds).
#include <benchmark/benchmark.h>
#include <mpfi.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <random>
#include <vector>

#include "numerics/fast_kernels.hpp"
#include "numerics/interval.hpp"
#include "numerics/mpfr_kernels.hpp"
#include "numerics/rounding.hpp"

namespace {

using sliver::Interval;
using sliver::mpfr_kernels::Function;

constexpr std::size_t kN = 4096;  // a power of two
constexpr std::size_t kMask = kN - 1;

enum class Range { arithmetic, divisor, trig, exp, log };

// kN intervals [lo, hi]: lo from the range, widths log-uniform in [1e-12, 1e-2] (relative for log).
struct Intervals {
  std::vector<double> lo, hi;
  Intervals(Range range, unsigned seed) : lo(kN), hi(kN) {
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    for (std::size_t i = 0; i < kN; ++i) {
      double a = 0;
      switch (range) {
        case Range::arithmetic: a = -10.0 + 20.0 * u(rng); break;
        case Range::divisor: a = (0.5 + 9.5 * u(rng)) * (u(rng) < 0.5 ? -1.0 : 1.0); break;
        case Range::trig: a = -10.0 + 20.0 * u(rng); break;
        case Range::exp: a = -30.0 + 60.0 * u(rng); break;
        case Range::log: a = std::exp(-20.0 + 40.0 * u(rng)); break;
      }
      const double w = std::pow(10.0, -12.0 + 10.0 * u(rng)) * (range == Range::log ? a : 1.0);
      lo[i] = a;
      hi[i] = range == Range::divisor && a < 0 ? std::min(a + w, -0.25) : a + w;
    }
  }
  std::vector<Interval> intervals() const {
    std::vector<Interval> v;
    for (std::size_t i = 0; i < kN; ++i) v.emplace_back(lo[i], hi[i]);
    return v;
  }
};

const Intervals& data(Range r) {
  static const Intervals arithmetic(Range::arithmetic, 1), divisor(Range::divisor, 3), trig(Range::trig, 4),
      exp(Range::exp, 5), log(Range::log, 6);
  switch (r) {
    case Range::arithmetic: return arithmetic;
    case Range::divisor: return divisor;
    case Range::trig: return trig;
    case Range::exp: return exp;
    case Range::log: return log;
  }
  return arithmetic;
}
// The second operand of + - *: another arithmetic-range array.
const Intervals& second_operand() {
  static const Intervals arithmetic2(Range::arithmetic, 2);
  return arithmetic2;
}

// ------------------------------------------------------------------------------ plain double ---
template <class Op>
void double_binary(benchmark::State& state, Range second, Op op) {
  const std::vector<double>& x = data(Range::arithmetic).lo;
  const std::vector<double>& y = second == Range::divisor ? data(Range::divisor).lo : second_operand().lo;
  std::size_t i = 0;
  for (auto _ : state) {
    double r = op(x[i], y[i]);
    benchmark::DoNotOptimize(r);
    i = (i + 1) & kMask;
  }
}

template <class Op>
void double_unary(benchmark::State& state, Range range, Op op) {
  const std::vector<double>& x = data(range).lo;
  std::size_t i = 0;
  for (auto _ : state) {
    double r = op(x[i]);
    benchmark::DoNotOptimize(r);
    i = (i + 1) & kMask;
  }
}

void BM_double_add(benchmark::State& s) { double_binary(s, Range::arithmetic, [](double a, double b) { return a + b; }); }
void BM_double_sub(benchmark::State& s) { double_binary(s, Range::arithmetic, [](double a, double b) { return a - b; }); }
void BM_double_mul(benchmark::State& s) { double_binary(s, Range::arithmetic, [](double a, double b) { return a * b; }); }
void BM_double_div(benchmark::State& s) { double_binary(s, Range::divisor, [](double a, double b) { return a / b; }); }
void BM_double_sin(benchmark::State& s) { double_unary(s, Range::trig, [](double a) { return std::sin(a); }); }
void BM_double_cos(benchmark::State& s) { double_unary(s, Range::trig, [](double a) { return std::cos(a); }); }
void BM_double_exp(benchmark::State& s) { double_unary(s, Range::exp, [](double a) { return std::exp(a); }); }
void BM_double_log(benchmark::State& s) { double_unary(s, Range::log, [](double a) { return std::log(a); }); }

// --------------------------------------------------------------------------- sliver interval ---
template <class Op>
void interval_binary(benchmark::State& state, Range second, Op op) {
  const std::vector<Interval> x = data(Range::arithmetic).intervals();
  const std::vector<Interval> y = (second == Range::divisor ? data(Range::divisor) : second_operand()).intervals();
  sliver::UpwardRounding up;
  std::size_t i = 0;
  for (auto _ : state) {
    Interval r = op(x[i], y[i]);
    benchmark::DoNotOptimize(r);
    i = (i + 1) & kMask;
  }
}

template <class Op>
void interval_unary(benchmark::State& state, Range range, Op op) {
  const std::vector<Interval> x = data(range).intervals();
  sliver::UpwardRounding up;
  std::size_t i = 0;
  for (auto _ : state) {
    Interval r = op(x[i]);
    benchmark::DoNotOptimize(r);
    i = (i + 1) & kMask;
  }
}

void BM_interval_add(benchmark::State& s) { interval_binary(s, Range::arithmetic, [](const Interval& a, const Interval& b) { return a + b; }); }
void BM_interval_sub(benchmark::State& s) { interval_binary(s, Range::arithmetic, [](const Interval& a, const Interval& b) { return a - b; }); }
void BM_interval_mul(benchmark::State& s) { interval_binary(s, Range::arithmetic, [](const Interval& a, const Interval& b) { return a * b; }); }
void BM_interval_div(benchmark::State& s) { interval_binary(s, Range::divisor, [](const Interval& a, const Interval& b) { return a / b; }); }
void BM_interval_sin(benchmark::State& s) { interval_unary(s, Range::trig, [](const Interval& a) { return sliver::sin(a); }); }
void BM_interval_cos(benchmark::State& s) { interval_unary(s, Range::trig, [](const Interval& a) { return sliver::cos(a); }); }
void BM_interval_tan(benchmark::State& s) { interval_unary(s, Range::trig, [](const Interval& a) { return sliver::tan(a); }); }
void BM_interval_exp(benchmark::State& s) { interval_unary(s, Range::exp, [](const Interval& a) { return sliver::exp(a); }); }
void BM_interval_log(benchmark::State& s) { interval_unary(s, Range::log, [](const Interval& a) { return sliver::log(a); }); }
void BM_interval_atan(benchmark::State& s) { interval_unary(s, Range::exp, [](const Interval& a) { return sliver::atan(a); }); }
void BM_interval_tanh(benchmark::State& s) { interval_unary(s, Range::trig, [](const Interval& a) { return sliver::tanh(a); }); }
void BM_interval_sigmoid(benchmark::State& s) { interval_unary(s, Range::exp, [](const Interval& a) { return sliver::sigmoid(a); }); }

// ------------------------------------------------------------- old MPFR-backed sliver kernels ---
namespace mk = sliver::mpfr_kernels;

Interval old_increasing(Function f, const Interval& x) {
  return Interval(mk::lower(f, x.lower()), mk::upper(f, x.upper()), true);
}

Interval old_sin(const Interval& x) {
  const double a = x.lower(), b = x.upper();
  double lo = std::min(mk::lower(Function::sin, a), mk::lower(Function::sin, b));
  double hi = std::max(mk::upper(Function::sin, a), mk::upper(Function::sin, b));
  if (a != b) {
    if (mk::may_contain_pi_multiple(a, b, 0.5, 2.0)) hi = 1.0;
    if (mk::may_contain_pi_multiple(a, b, -0.5, 2.0)) lo = -1.0;
  }
  return Interval(std::max(lo, -1.0), std::min(hi, 1.0), true);
}

void BM_old_sliver_sin(benchmark::State& s) { interval_unary(s, Range::trig, [](const Interval& a) { return old_sin(a); }); }
void BM_old_sliver_exp(benchmark::State& s) { interval_unary(s, Range::exp, [](const Interval& a) { return old_increasing(Function::exp, a); }); }
void BM_old_sliver_log(benchmark::State& s) { interval_unary(s, Range::log, [](const Interval& a) { return old_increasing(Function::log, a); }); }

// --------------------------------------------------------------------------- point kernels ---
void point(benchmark::State& state, Range range, Function f) {
  const std::vector<double>& x = data(range).lo;
  sliver::UpwardRounding up;
  std::size_t i = 0;
  for (auto _ : state) {
    sliver::fast_kernels::Bounds r = sliver::fast_kernels::enclose(f, x[i]);
    benchmark::DoNotOptimize(r);
    i = (i + 1) & kMask;
  }
}
void BM_point_sin(benchmark::State& s) { point(s, Range::trig, Function::sin); }
void BM_point_exp(benchmark::State& s) { point(s, Range::exp, Function::exp); }
void BM_point_log(benchmark::State& s) { point(s, Range::log, Function::log); }

// ------------------------------------------------------------------------------ MPFI 53 bits ---
class MpfiArray {
 public:
  explicit MpfiArray(const Intervals& v) : a_(kN) {
    for (std::size_t i = 0; i < kN; ++i) {
      mpfi_init2(a_[i].v, 53);
      mpfi_interv_d(a_[i].v, v.lo[i], v.hi[i]);
    }
  }
  ~MpfiArray() {
    for (auto& e : a_) mpfi_clear(e.v);
  }
  MpfiArray(const MpfiArray&) = delete;
  MpfiArray& operator=(const MpfiArray&) = delete;
  mpfi_ptr operator[](std::size_t i) { return a_[i].v; }

 private:
  struct Entry {
    mpfi_t v;
  };
  std::vector<Entry> a_;
};

template <class Op>
void mpfi_binary(benchmark::State& state, Range second, Op op) {
  MpfiArray x(data(Range::arithmetic));
  MpfiArray y(second == Range::divisor ? data(Range::divisor) : second_operand());
  mpfi_t r;
  mpfi_init2(r, 53);
  std::size_t i = 0;
  for (auto _ : state) {
    op(r, x[i], y[i]);
    benchmark::DoNotOptimize(r);
    i = (i + 1) & kMask;
  }
  mpfi_clear(r);
}

template <class Op>
void mpfi_unary(benchmark::State& state, Range range, Op op) {
  MpfiArray x(data(range));
  mpfi_t r;
  mpfi_init2(r, 53);
  std::size_t i = 0;
  for (auto _ : state) {
    op(r, x[i]);
    benchmark::DoNotOptimize(r);
    i = (i + 1) & kMask;
  }
  mpfi_clear(r);
}

void BM_mpfi_add(benchmark::State& s) { mpfi_binary(s, Range::arithmetic, [](mpfi_ptr r, mpfi_ptr a, mpfi_ptr b) { mpfi_add(r, a, b); }); }
void BM_mpfi_sub(benchmark::State& s) { mpfi_binary(s, Range::arithmetic, [](mpfi_ptr r, mpfi_ptr a, mpfi_ptr b) { mpfi_sub(r, a, b); }); }
void BM_mpfi_mul(benchmark::State& s) { mpfi_binary(s, Range::arithmetic, [](mpfi_ptr r, mpfi_ptr a, mpfi_ptr b) { mpfi_mul(r, a, b); }); }
void BM_mpfi_div(benchmark::State& s) { mpfi_binary(s, Range::divisor, [](mpfi_ptr r, mpfi_ptr a, mpfi_ptr b) { mpfi_div(r, a, b); }); }
void BM_mpfi_sin(benchmark::State& s) { mpfi_unary(s, Range::trig, [](mpfi_ptr r, mpfi_ptr a) { mpfi_sin(r, a); }); }
void BM_mpfi_exp(benchmark::State& s) { mpfi_unary(s, Range::exp, [](mpfi_ptr r, mpfi_ptr a) { mpfi_exp(r, a); }); }
void BM_mpfi_log(benchmark::State& s) { mpfi_unary(s, Range::log, [](mpfi_ptr r, mpfi_ptr a) { mpfi_log(r, a); }); }

}  // namespace

BENCHMARK(BM_double_add);
BENCHMARK(BM_double_sub);
BENCHMARK(BM_double_mul);
BENCHMARK(BM_double_div);
BENCHMARK(BM_double_sin);
BENCHMARK(BM_double_cos);
BENCHMARK(BM_double_exp);
BENCHMARK(BM_double_log);
BENCHMARK(BM_interval_add);
BENCHMARK(BM_interval_sub);
BENCHMARK(BM_interval_mul);
BENCHMARK(BM_interval_div);
BENCHMARK(BM_interval_sin);
BENCHMARK(BM_interval_cos);
BENCHMARK(BM_interval_tan);
BENCHMARK(BM_interval_exp);
BENCHMARK(BM_interval_log);
BENCHMARK(BM_interval_atan);
BENCHMARK(BM_interval_tanh);
BENCHMARK(BM_interval_sigmoid);
BENCHMARK(BM_point_sin);
BENCHMARK(BM_point_exp);
BENCHMARK(BM_point_log);
BENCHMARK(BM_old_sliver_sin);
BENCHMARK(BM_old_sliver_exp);
BENCHMARK(BM_old_sliver_log);
BENCHMARK(BM_mpfi_add);
BENCHMARK(BM_mpfi_sub);
BENCHMARK(BM_mpfi_mul);
BENCHMARK(BM_mpfi_div);
BENCHMARK(BM_mpfi_sin);
BENCHMARK(BM_mpfi_exp);
BENCHMARK(BM_mpfi_log);

int main(int argc, char** argv) {
  // Build the kernels' MPFR tables before timing anything.
  (void)sliver::fast_kernels::enclose(Function::exp, 1.0);
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
