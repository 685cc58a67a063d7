// Domain guards: where is the condition F defined? Interval evaluation follows IEEE 1788 set semantics
// (sqrt([-1, 4]) = [0, 2]), so an enclosure of F over a box only speaks for the points where F is
// defined. A box may be proved only if F is defined on all of it: every partial operation of F
// (sqrt, log, division, real power, negative integer power, tan) must have its argument provably
// inside its domain on the box.
#pragma once

#include <vector>

#include "numerics/expression.hpp"
#include "numerics/tape.hpp"
#include "verify/box.hpp"

namespace sliver::verify {

enum class GuardKind : unsigned char {
  nonnegative,  // sqrt(u): u >= 0
  positive,     // log(u): u > 0
  nonzero,      // a / u, u^n with n < 0, abs_pow(u, a) with a <= 0: u != 0
  power_base,   // pow(x, y): x > 0, or x >= 0 and y > 0 (two tape outputs: x, y)
  bounded,      // tan(u): no pole inside (the output is tan(u) itself, which must be finite)
};

struct DomainGuards {
  std::vector<GuardKind> kinds;
  expr::Tape arguments;  // outputs in order: one per guard (two for power_base)
  bool empty() const { return kinds.empty(); }
};

DomainGuards collect_domain_guards(const expr::Expr& f, int num_variables);

// Are all guards satisfied on the box? `values` is scratch storage. Inside UpwardRounding.
bool domain_holds(const DomainGuards& guards, const Box& box, std::vector<Interval>& values,
                  expr::Workspace<Interval>& workspace);

}  // namespace sliver::verify
