// sliver::expr::ExpandedPolynomials — several polynomials in expanded form, evaluated together at
// points.
//
// Each output is a sum of monomials a_m x^m (expand_monomials: exact rational coefficients, enclosed).
// At a point, every distinct monomial's value is made once, as one product of a monomial of lower
// degree and a coordinate, and each output is then a sum of coefficient times monomial in
// midpoint-radius form: a few flops per term in a plain loop, without an interpreter's dispatch. For the
// many derivatives of one polynomial at a point (the Taylor form's coefficients) that is several
// times cheaper than their tape.
// Soundness invariant: outputs[k] encloses the exact value of output k at the given point (its
// double coordinates taken exactly). Evaluation runs inside an UpwardRounding scope (MidRad).
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <vector>

#include "numerics/expression.hpp"
#include "numerics/interval.hpp"
#include "numerics/midpoint_radius.hpp"

namespace sliver::expr {

class ExpandedPolynomials {
 public:
  // nullopt unless every output is a polynomial in variables 0 .. num_variables - 1 with at most
  // max_terms monomials (expand_monomials). Makes decimal constants: call it outside an
  // UpwardRounding scope.
  static std::optional<ExpandedPolynomials> expand(const std::vector<Expr>& outputs, int num_variables,
                                                   std::size_t max_terms = 400);

  std::size_t num_outputs() const { return begin_.empty() ? 0 : begin_.size() - 1; }
  std::size_t num_monomials() const { return monomials_.size(); }
  std::size_t num_terms() const { return terms_.size(); }
  // Whether output k is a constant (then evaluate_at writes the same enclosure at every point).
  bool is_constant(std::size_t k) const;

  // outputs[k] (num_outputs() of them) := enclosure of output k at `point` (num_variables
  // coordinates). `monomials` is storage reused between calls.
  void evaluate_at(const double* point, Interval* outputs, std::vector<MidRad>& monomials) const;

 private:
  // Value of monomial i (i >= 1) = value of monomial `parent` (< i) times x_variable; monomial 0 is 1.
  struct Monomial {
    std::uint32_t parent = 0;
    std::uint32_t variable = 0;
  };
  struct Term {
    std::uint32_t monomial = 0;
    MidRad coefficient;
  };
  // Output k's enclosure from its terms and the monomials' values.
  Interval sum_terms(std::size_t k, const MidRad* value) const;
  std::vector<Monomial> monomials_;
  std::vector<Term> terms_;          // output k's terms: [begin_[k], begin_[k + 1])
  std::vector<std::uint32_t> begin_;
  // The outputs with a term of degree >= 1, summed at each point, and the constant ones (the
  // highest derivatives of a polynomial), enclosed once with the same sum.
  std::vector<std::uint32_t> varying_;
  // Per output with T terms: (T + 2) 2^-51 and (2 T + 1) 2^-1074, its error bound's factors (sum_terms).
  struct ErrorFactors {
    double relative = 0, absolute = 0;
  };
  std::vector<ErrorFactors> error_factors_;
  std::vector<std::pair<std::uint32_t, Interval>> constants_;
};

}  // namespace sliver::expr
