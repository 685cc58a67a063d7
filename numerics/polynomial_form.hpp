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
#include <optional>
#include <utility>
#include <vector>

#include "numerics/expression.hpp"
#include "numerics/interval.hpp"

namespace sliver::expr {

Expr collect_polynomial(const Expr& e, const std::vector<bool>& main_variables, std::size_t max_terms = 400);

// One monomial a * prod_v x_v^k_v of an expanded polynomial: `powers` lists (v, k_v > 0) by increasing
// variable; `coefficient` encloses the exact rational a (rounded outward).
struct MonomialTerm {
  std::vector<std::pair<int, int>> powers;
  Interval coefficient;
};
// e expanded exactly into monomials of its variables (the same expansion as collect_polynomial):
// e equals sum a_m x^m wherever e is defined. nullopt when e has a factor that is not polynomial
// (sin(x), 1/x, pi, a negative power, ...) or more than max_terms monomials. Makes decimal
// constants: call it outside an UpwardRounding scope.
std::optional<std::vector<MonomialTerm>> expand_monomials(const Expr& e, std::size_t max_terms = 400);

}  // namespace sliver::expr
