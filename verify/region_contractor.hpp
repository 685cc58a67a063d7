// RegionContractor: forward-backward (HC4-revise) contraction of a box against the region of an
// ItoProblem, that is the constraints h_k(x, p) <= 0 and the complement of the exclude box's interior.
//
// contract(B) replaces B by a sub-box B' with B ∩ region ⊆ B' (no point of the region is removed) and
// returns false when it proves B ∩ region empty. Each usable constraint is expanded once into its exact
// polynomial normal form (numerics/polynomial_form: 0.4*x*x becomes 0.4*x^2, which interval arithmetic
// bounds far more tightly than the product as written) and flattened into a DAG of nodes; a revise
// evaluates the nodes forward over B in interval arithmetic, intersects the root with (-inf, 0], and
// projects back to the operands (x + y = z gives x ⊆ z - y, x^2 = z gives x ⊆ ±sqrt(z), ...), narrowing
// the variables' sides. The exclude box cuts side i of B to the part outside the exclude interior when
// every other state side lies strictly inside it. Revises repeat while a side still shrinks by more
// than a tenth of its width, at most max_rounds times (2: a third round changed box counts by under 3 %
// on the scaling family and cost more than it saved).
// A constraint of degree <= 2 in a variable x_i is also solved for x_i: written a x_i^2 + b x_i + r
// with a, b, r polynomials in the other variables (their interval enclosures A, B, R over the box), a
// point of the region has  A.lo x^2 + B.lo x + R.lo <= 0  (x >= 0) or  A.lo x^2 + B.hi x + R.lo <= 0
// (x <= 0), and side i is cut to the hull of those roots (interval-rounded). Unlike the projections
// of the sum, this keeps the cross terms x_i x_j exact in x_i, which matters for V = x^T P x. When the
// constraint has total degree <= 2 (a quadratic V), A, B and R are sums of its monomials' values over
// the box, each product made once per box, instead of three evaluations of polynomials per variable.
// Only constraints defined everywhere (Expr::is_total) made of + - * neg sqr pow_int exp are used;
// others are left to the branch and bound's own test (a missing projection only weakens the contraction).
// Every bound is outward rounded: call from inside an UpwardRounding scope. One contractor per thread.
#pragma once

#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "verify/box.hpp"
#include "verify/ito_problem.hpp"

namespace sliver::verify {

// What the region contraction may do to a box before its condition is
// evaluated: nothing; only decide (discard a box it proves outside the region); or also evaluate the
// condition on the contracted box (box ∩ region lies in it, and a proved leaf claims F < 0 only at
// the points of the region). Shrinking is not used when a certificate is recorded, because the
// checker re-proves every leaf on the whole leaf box.
enum class RegionContraction { off, decide, shrink };

class RegionContractor {
 public:
  explicit RegionContractor(const ItoProblem& problem, int max_rounds = 2);
  // Copies share the compiled constraints (expanding and differentiating them is the costly part, and
  // a small problem would pay it once per thread); each copy has its own scratch space.
  RegionContractor(const RegionContractor&) = default;
  // A contractor for `problem`: a copy of `compiled` (with problem's exclude box) when compiled was made
  // for the same constraints, variable names and constants (ranges may differ: the compiled
  // constraints do not depend on them), otherwise one compiled afresh. Null `compiled`: afresh.
  static RegionContractor for_problem(const RegionContractor* compiled, const ItoProblem& problem);

  // Is there anything to contract with (a usable constraint or an exclude box)?
  bool active() const { return !constraints_->empty() || !exclude_.empty(); }
  std::size_t num_constraints() const { return constraints_->size(); }
  // Narrows `box` (states then parameters) keeping every point of box ∩ region; false: box ∩ region is
  // empty (the box is then left in an unspecified state).
  bool contract(Box& box);
  // The exclude box's cut alone, without changing `box`: the box lies in the open exclude box
  // (empty), keeps every side (none), or side `side` narrows to `to` (narrowed). With no constraint
  // (num_constraints() == 0) contract() is exactly this cut, so a caller can skip copying the box.
  enum class ExcludeCut { none, empty, narrowed };
  ExcludeCut exclude_cut(const Box& box, std::size_t& side, Interval& to) const;

 private:
  struct Node {
    expr::Op op = expr::Op::constant;
    int exponent = 0;  // pow_int
    std::uint32_t a = 0, b = 0;  // operands (node indices)
    std::uint32_t var = 0;       // variables
    Interval constant;           // constants
  };
  using Nodes = std::vector<Node>;  // post-order: operands before their users; the root is last
  // h = a x_i^2 + b x_i + r: h'' = 2a, h'(x_i = 0) = b, h(x_i = 0) = r.
  struct Quadratic {
    std::uint32_t var = 0;
    Nodes first, second;  // dh/dx_i and d2h/dx_i^2, collected
  };
  // h of total degree <= 2: h = c0 + sum_j l_j x_j + sum_{j <= k} q_jk x_j x_k, the coefficients
  // enclosed. Then the coefficients of each x_i come from the monomials' values, which costs far
  // less than evaluating h and its derivatives once per variable.
  struct QuadraticForm {
    std::vector<std::uint32_t> vars;  // the variables h depends on; j, k below index this list
    Interval c0;
    std::vector<Interval> linear;     // l_j
    std::vector<Interval> quadratic;  // q_jk at j * m + k, j <= k (m = vars.size())
    bool solves_every_side = false;   // every q_jj > 0: each side gets a cut
  };
  struct Constraint {
    Nodes nodes;
    std::vector<Quadratic> quadratics;
    std::shared_ptr<const QuadraticForm> form;  // null: h has degree > 2
  };
  static std::shared_ptr<const QuadraticForm> quadratic_form(const expr::Expr& h, std::size_t n);
  // Flattens e into nodes; false when e uses an op not built here.
  static bool flatten(const expr::Expr& e, Nodes& nodes);
  // Forward evaluation over box (values_ then holds every node's value); empty: some node is empty.
  Interval forward(const Nodes& nodes, const Box& box);
  bool solve_quadratic(const Constraint& c, const Quadratic& q, Box& box);
  // The same cut, A x_i^2 + B x_i + R <= 0 with A, B, R enclosed over the other sides; false when no
  // point of the side is left.
  static bool cut_side(const Interval& a, const Interval& b, const Interval& r, Interval& side);
  enum class Revise { empty, satisfied, narrowed };
  // Every side's cut from a QuadraticForm, after h's range over the box (from the same monomial
  // values) shows it is neither met everywhere nor nowhere on the box.
  Revise solve_quadratic_form(const QuadraticForm& form, Box& box);
  // One HC4-revise of constraint c on box: proved empty, met on the whole box, or (maybe) narrowed.
  Revise revise(const Constraint& c, Box& box);
  bool revise_exclude(Box& box) const;

  // What the constraints were compiled from (for_problem checks it before sharing them).
  struct Source {
    std::vector<std::string> constraints, names;
    std::map<std::string, std::string> constants;
  };

  std::shared_ptr<const std::vector<Constraint>> constraints_;
  std::shared_ptr<const Source> source_;
  std::vector<ExcludeRange> exclude_;
  std::size_t num_states_ = 0;
  int max_rounds_;
  std::vector<Interval> values_;  // node values of the current revise (reused)
  std::vector<double> widths_;    // side widths before a revise (reused)
  Box scratch_;                   // the box with x_i = 0 (reused)
  std::vector<Interval> terms_;   // q_jk x_j x_k over the box (QuadraticForm cuts; reused)
};

}  // namespace sliver::verify
