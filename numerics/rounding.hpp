// Hardware rounding-mode control for interval code.
//
// sliver's intervals compute every bound with the CPU in upward rounding ("opposite trick": a lower
// bound is -(-a op b)), so the mode is switched once per computation, not once per operation.
// Invariant: every Interval or Affine operation runs inside a live UpwardRounding scope on the
// calling thread (the mode is per thread: each worker thread opens its own scope).
// Parsing and printing of numbers must run outside such a scope (std::from_chars assumes
// round-to-nearest); the helpers in decimal.hpp switch back to nearest themselves.
#pragma once

#include <cfenv>
#if defined(__x86_64__) && defined(__SSE2__)
#include <xmmintrin.h>
#endif

namespace sliver {

// RAII: sets FE_UPWARD for the lifetime of the object and restores the previous mode.
class UpwardRounding {
 public:
  UpwardRounding() : saved_(std::fegetround()) { std::fesetround(FE_UPWARD); }
  ~UpwardRounding() { std::fesetround(saved_); }
  UpwardRounding(const UpwardRounding&) = delete;
  UpwardRounding& operator=(const UpwardRounding&) = delete;

 private:
  int saved_;
};

// RAII: sets round-to-nearest (for libm, parsing, printing) and restores the previous mode.
class NearestRounding {
 public:
  NearestRounding() : saved_(std::fegetround()) { std::fesetround(FE_TONEAREST); }
  ~NearestRounding() { std::fesetround(saved_); }
  NearestRounding(const NearestRounding&) = delete;
  NearestRounding& operator=(const NearestRounding&) = delete;

 private:
  int saved_;
};

#if defined(__x86_64__) && defined(__SSE2__)
// Double arithmetic on x86-64 runs on SSE, whose mode is the RC field of MXCSR (bits 13-14, 10 =
// toward +inf); std::fesetround sets it together with the x87 mode. Reading MXCSR is one instruction,
// std::fegetround a library call (it showed at 5 % of a paving's profile).
inline bool rounding_is_upward() { return (_mm_getcsr() & 0x6000u) == 0x4000u; }
#else
inline bool rounding_is_upward() { return std::fegetround() == FE_UPWARD; }
#endif

}  // namespace sliver
