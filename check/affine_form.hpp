// AffineEvaluator: the checker's own affine-arithmetic enclosure of an expression over a box, for the
// leaves where the tree, the polynomial form and the mean-value form are too wide (state-dependent
// gains: the same sqrt(...) and sin(theta) occur in several places, so their errors cancel only when
// they are tracked as shared noise symbols).
//
// Each quantity is c + sum_i a_i e_i with MPFI coefficients and noise symbols e_i in [-1, 1]: one per
// variable (its half-width) and one new one per non-affine operation (the product's quadratic
// remainder, the linearisation error of sqrt, 1/y, sin, ...). Invariant: at every point of the box
// there are values e_i in [-1, 1] such that every node's exact value lies in the MPFI evaluation of its
// form. Every node is also enclosed by its plain interval image, and the two enclosures are
// intersected; a unary function f on the node's enclosure [l, u] is replaced by alpha*x + zeta +
// delta*e_new with |f(t) - alpha t - zeta| <= delta on [l, u], zeta and delta enclosed with MPFI
// (Chebyshev for the convex/concave sqr, sqrt, 1/y and |x|, the mean-value remainder for sin and cos).
// Operations outside {+, -, *, /, neg, sqr, sqrt, abs, sin, cos, pow_int} make the result invalid,
// as does any possible domain violation (strict semantics as in MpfiEvaluator).
//
// Written for the checker only; it shares nothing with the verifier's affine forms.
#pragma once

#include <cstddef>
#include <utility>
#include <vector>

#include "check/mpfi_evaluator.hpp"
#include "numerics/expression.hpp"

namespace sliver::check {

class AffineEvaluator {
 public:
  AffineEvaluator(const expr::Expr& e, unsigned long precision);
  // False when an operation is unsupported or not proved defined on the box; else `out` encloses e.
  bool evaluate(const std::vector<Mpfi>& inputs, Mpfi& out);

 private:
  struct Form {
    explicit Form(unsigned long p) : c(p), range(p), precision(p) {}
    // Appends the deviation of noise symbol `index` (indices increase), reusing the entries of earlier
    // boxes so that an evaluation allocates no MPFR numbers once warm.
    mpfi_ptr push(std::size_t index) {
      if (n == dev.size()) dev.emplace_back(index, Mpfi(precision));
      dev[n].first = index;
      return dev[n++].second.get();
    }
    Mpfi c;
    std::vector<std::pair<std::size_t, Mpfi>> dev;  // the first n are the deviations, by noise index
    std::size_t n = 0;
    Mpfi range;  // an enclosure of the node's value on the box
    unsigned long precision;
  };
  struct Step {
    expr::Op op;
    int args[2] = {-1, -1};
    int immediate = 0;
    Mpfi constant;
  };
  void radius(const Form& f, Mpfi& r);
  void finish_range(Form& f, mpfi_srcptr interval_image);
  void combine(const Form& x, const Form& y, bool subtract, Form& out);
  void multiply(const Form& x, const Form& y, Form& out);
  // out = alpha*x + zeta + delta*e_new.
  void linear(const Form& x, mpfi_srcptr alpha, mpfi_srcptr zeta, mpfi_srcptr delta, Form& out);
  bool unary(expr::Op op, const Form& x, Form& out);

  std::vector<Step> steps_;
  std::vector<Form> forms_;
  unsigned long precision_;
  std::size_t next_noise_ = 0;
  bool supported_ = true;
};

}  // namespace sliver::check
