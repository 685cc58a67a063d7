// sliver::Affine as a Tape scalar: constants as Affine::from_interval(enclosure), made on every
// evaluation (a cached constant's noise symbol could collide with the fresh symbols of a later
// AffineNoiseScope), and the internal derivative ops select / jump / abs_pow, which keep the affine
// form where the sign of the condition is known and otherwise fall back to a sound interval result
// as a fresh noise symbol.
// Callers hold an UpwardRounding scope and, for deterministic symbols, an AffineNoiseScope that
// starts above the noise indices of the input forms.
#pragma once

#include "numerics/affine.hpp"
#include "numerics/tape.hpp"
#include "numerics/tape_scalar.hpp"

namespace sliver::expr {

template <>
struct ScalarTraits<Affine> {
  static Affine constant(const ConstantInfo& c) { return Affine::from_interval(c.enclosure); }
  static void check_context();
  static constexpr bool cache_constants = false;
};

namespace affine_ops {

inline Affine select(const Affine& c, const Affine& p, const Affine& n) {
  if (c.is_empty()) return c;
  const Interval ci = c.to_interval();
  if (ci.lower() > 0) return p;
  if (ci.upper() < 0) return n;
  return Affine::from_interval(hull(p.to_interval(), n.to_interval()));
}

inline Affine jump(const Affine& u) {
  if (u.is_empty()) return u;
  return zero_in(u.to_interval()) ? Affine::from_interval(entire_interval()) : Affine(0.0);
}

inline Affine abs_pow(const Affine& x, const Affine& a) {
  const Interval xi = x.to_interval();
  if (!is_empty(xi) && !zero_in(xi)) return sliver::pow(sliver::abs(x), a);
  return Affine::from_interval(interval_ops::abs_pow(xi, a.to_interval()));
}

}  // namespace affine_ops
}  // namespace sliver::expr
