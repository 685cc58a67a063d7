// PolynomialForm: the checker's own regrouped form of an expression, for a tighter enclosure than the
// expression tree's natural extension.
//
// The expression is expanded into a sum of monomials c * z_1^e_1 ... z_k^e_k over the variables and
// "atoms" (every maximal subexpression that is not a polynomial: sign(x2), |x1|, sin(x), a division by
// a non-constant, ...). Like terms are combined, so that e.g. beta*x2*x2 from two places of
// dV/dx . f counts once and an even power is enclosed as a power of |z|. Coefficients are MPFI
// intervals that contain the exact ones (the decimal constants are enclosed from their text), so the
// identity e(x) = sum c_m z(x)^m holds at every point where e is defined: the natural extension of the
// sum encloses e wherever every atom is proved defined by the strict MpfiEvaluator. The gradient is
// the chain rule through the atoms, dP/dv_i + sum_a dP/da * da/dv_i, with the atoms' symbolic
// derivatives evaluated by the same strict evaluator.
//
// Written for the checker only; it shares nothing with the verifier's polynomial regrouping.
#pragma once

#include <cstddef>
#include <cstdint>
#include <map>
#include <optional>
#include <utility>
#include <vector>

#include "check/mpfi_evaluator.hpp"
#include "numerics/expression.hpp"

namespace sliver::check {

class PolynomialForm {
 public:
  // Expands `e` over `num_vars` variables; ok() is false when the expansion would exceed max_terms
  // monomials (the caller then keeps the expression tree alone).
  PolynomialForm(const expr::Expr& e, std::size_t num_vars, unsigned long precision, std::size_t max_terms = 2048);
  bool ok() const { return ok_; }
  std::size_t terms() const { return terms_.size(); }
  std::size_t atoms() const { return atoms_.size(); }
  // DAG nodes of the atoms: the part of the expression the form leaves to the expression tree.
  std::size_t atom_nodes() const { return atoms_.empty() ? 0 : expr::topological_order(atoms_).size(); }

  // Encloses e over the box; false when an atom is not proved defined there.
  bool evaluate(const std::vector<Mpfi>& inputs, Mpfi& out);
  // Encloses de/dv_i over the box for each variable i; valid[i] is 0 where an atom's derivative in v_i
  // is not proved defined there (a jump of sign(x2) inside the box, ...). False when none is valid.
  bool evaluate_gradient(const std::vector<Mpfi>& inputs, std::vector<Mpfi>& gradient, std::vector<char>& valid);

  // The shape of the expansion, for structural claims (a certificate bundle's positivity argument):
  // the common total degree of the monomials whose coefficient is not exactly zero, when e is a
  // polynomial in the variables alone (no atoms) and they all have that degree; nullopt otherwise.
  std::optional<unsigned> homogeneous_degree() const;
  // True when e is exactly (numerator / denominator) * v_i: one monomial, v_i to the first power,
  // its coefficient enclosed as that one point.
  bool is_variable_times(std::size_t i, long numerator, unsigned long denominator) const;

 private:
  // A monomial: (index, exponent) pairs sorted by index; index < num_vars is a variable, else atom
  // index - num_vars.
  using Monomial = std::vector<std::pair<std::uint16_t, std::uint8_t>>;
  using Poly = std::map<Monomial, Mpfi>;
  struct Term {
    Monomial m;
    Mpfi c;
  };
  // The terms grouped by the powers of z_0, then within each group by those of z_1, ...:
  // sum_k z_0^k P_k(z_1, ...), recursively. By subdistributivity it encloses at least as tightly as the
  // flat sum, and a common factor (x^2 (p^2/2 - 1)) is enclosed as a product. Nodes are stored
  // children first, so one pass in order evaluates them.
  struct GroupNode {
    std::size_t var = 0;                              // the grouping variable (internal nodes)
    std::vector<std::pair<int, std::size_t>> parts;   // (power of z_var, child node)
    bool leaf = false;
    Mpfi c;                                           // leaf: the coefficient
    Mpfi value;                                       // scratch of the evaluation
  };
  using Grouped = std::vector<GroupNode>;
  std::size_t build(Grouped& g, std::vector<const Term*> terms, std::size_t from);
  Grouped group(const std::vector<Term>& terms);

  std::optional<Poly> expand(const expr::Expr& e);
  std::optional<Poly> expand_node(const expr::Expr& e);
  Poly atom(const expr::Expr& e);
  std::optional<Poly> multiply(const Poly& a, const Poly& b);
  void add_into(Poly& acc, const Poly& b, bool negate);
  bool evaluate_atoms(const std::vector<Mpfi>& inputs, bool with_derivatives);
  void evaluate_terms(Grouped& terms, const std::vector<Mpfi>& inputs, Mpfi& out);
  void power(mpfi_srcptr z, int k, Mpfi& out);

  std::size_t num_vars_;
  unsigned long precision_;
  std::size_t max_terms_;
  bool ok_ = false;
  std::map<const expr::detail::Node*, std::size_t> atom_index_;
  std::map<const expr::detail::Node*, std::optional<Poly>> memo_;
  std::vector<expr::Expr> atoms_;
  std::vector<Term> terms_;
  std::vector<std::vector<Term>> partial_;  // dP/dz_j, j over variables then atoms
  Grouped grouped_;
  std::vector<Grouped> grouped_partial_;
  std::optional<MpfiEvaluator> atom_values_, atom_derivatives_;
  std::vector<std::vector<int>> derivative_slot_;  // [atom][variable]: output of atom_derivatives_, or -1
  std::vector<Mpfi> atom_value_, power_;
  Mpfi t_, s_;
  Mpfr lo_, hi_;
};

}  // namespace sliver::check
