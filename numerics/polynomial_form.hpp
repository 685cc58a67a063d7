// Polynomial normal form of an expression, grouped by a set of "main" variables.
//
// collect_polynomial(e, main) expands sums, products and non-negative integer powers exactly (rational
// coefficients, no rounding) and returns  sum_m  x^m * c_m,  one term per distinct monomial x^m of the
// main variables, each coefficient c_m the expanded polynomial in the other variables. Subexpressions
// that are not polynomial (sin(x), sign(s), 1/x, pi, ...) are kept whole as opaque factors.
// The result equals e wherever e is defined (an exact algebraic identity), but it is usually far
// tighter in interval arithmetic: -x^2 + 0.5 p^2 x^2 becomes x^2 (-1 + 0.5 p^2), and the cancelled
// terms of a Lyapunov derivative disappear. If the expansion would exceed max_terms, e is returned.
#pragma once

#include <cstddef>
#include <vector>

#include "numerics/expression.hpp"

namespace sliver::expr {

Expr collect_polynomial(const Expr& e, const std::vector<bool>& main_variables, std::size_t max_terms = 400);

}  // namespace sliver::expr
