// Taylor form of a polynomial condition: an upper bound of F over a box B, tighter than the
// mean-value form on wide boxes because it keeps the curvature and the signs of even powers.
//
// With c a point of B, d = x - c and Taylor's theorem with the Lagrange remainder of order K,
//     F(x) = sum_{1 <= |a| < K} D^a F(c) d^a / a!  +  sum_{|a| = K} D^a F(xi) d^a / a!  +  F(c)
// for some xi on the segment [c, x], inside B. The coefficients of order < K are enclosed at the
// point c, those of order K over the whole box (when F has degree <= K they are constants and the
// expansion is exact). The terms in one variable x_i form a polynomial p_i(d_i) of degree K, bounded
// on each half [-(c_i - lo_i), 0], [0, hi_i - c_i] by its Bernstein coefficients (and, for its
// quadratic part, by the exact maximum of the parabola: where F is concave along x_i, as a Lyapunov
// derivative is near its equilibrium, that is the vertex value a_1^2 / (2 |a_2|)); a mixed term
// a d_i^k d_j^l ... is bounded by the interval product, in which an even power of a side holding 0
// is >= 0. Then
//     sup_B F <= sup F(c) + sum_i sup p_i + sum_mixed sup (a d^a).
// Where that is not below 0 and at most two sides are still free (a small problem, or one whose
// other sides the monotone faces fixed), the whole polynomial's Bernstein coefficients (degree K
// in each free side) on each orthant of the box around c bound it too: the mixed terms then keep
// their signs.
// K = 4 (F of degree <= 4, such as the derivative of a quadratic V along a cubic drift, is expanded
// exactly) or less when the multi-indices of order <= K would be more than a budget (then K = 2 is
// the second-order centred form F(c) + g(c).d + 1/2 d^T H(B) d with the diagonal's sign kept).
//
// Over a region {h_k <= 0} with polynomial h_k of degree <= K and F expanded exactly, the bound of
// G = F - lambda h_k (lambda >= 0) also bounds F on the box's part in the region, since G >= F there;
// G is expanded at the same point (h_k's derivatives share F's tape), and where F rises across the
// boundary h_k = 0, G does not: boxes the region cuts are proved without splitting down to it.
//
// Only for polynomial F (sums, products, non-negative integer powers): F is then C^infinity and its
// symbolic derivatives are polynomials, brought to their normal form once. Every bound is rounded
// upward; the caller holds an UpwardRounding scope. The bound is +inf when the form gives nothing
// (an empty or unbounded enclosure on the way). One object per thread (it owns its workspaces).
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <mutex>
#include <optional>
#include <vector>

#include "numerics/expanded_polynomials.hpp"
#include "numerics/expression.hpp"
#include "numerics/interval.hpp"
#include "numerics/tape.hpp"
#include "verify/box.hpp"

namespace sliver::verify {

struct TaylorFormOptions {
  int max_order = 4;           // K at most (>= 2)
  std::size_t max_terms = 600;  // nonzero derivatives of order 1..K at most; K is lowered to fit
};

// An interval [-m, p] that holds 0, kept as its magnitudes m, p >= 0 (both rounded upward): the
// sides around the center, their powers and the products of those, whose products are then
// branch-free (taylor_form.cpp).
struct Straddle {
  double m = 0, p = 0;
};

class TaylorForm {
 public:
  static constexpr int kMaxOrder = 4;
  // f: the condition (a polynomial in variables 0 .. num_variables - 1). Throws std::invalid_argument
  // when no order >= 2 fits the budget, or with more than 65535 variables.
  // constraints: the region's h_k (h_k <= 0 in the region); those of degree <= order() get a
  // multiplier in region_upper_bound when F's expansion is exact.
  TaylorForm(const expr::Expr& f, std::size_t num_variables, TaylorFormOptions options = {},
             const std::vector<expr::Expr>& constraints = {});

  // The per-evaluation storage (tape workspaces and per-box vectors): one per thread, so that one
  // compiled form serves every thread.
  struct Scratch {
    expr::Workspace<Interval> center_ws, box_ws;
    Box point;
    std::vector<MidRad> monomials;      // the center's monomials (ExpandedPolynomials)
    std::vector<Interval> center_out, box_out;
    std::vector<Interval> side;         // d_i's range
    std::vector<Interval> base;         // per slot: F's coefficients at the center
    std::vector<Interval> coefficient;  // per slot: those of the bounded polynomial
    std::vector<Interval> slope;        // dF/dx_i over the box, from the expansion
    std::vector<unsigned char> fixed;   // side fixed on a face (bytes: read in the slope loop)
    std::vector<double> extra;          // curvature the product terms d_i d_j add to p_i
    std::vector<Straddle> straddles;    // [i * (K + 1) + e]: d_i^e over the side, as [-m, p]
    std::vector<Straddle> monomial_straddles;  // per slot: its monomial d^a over the sides
    std::vector<int> axis;              // per variable: its axis in the tensor bound, or -1
  };

  // Upper bound of F over `box` from the expansion at `center` (a point of the box, double
  // coordinates) with F(center) enclosed in `center_value`.
  double upper_bound(const Box& box, const std::vector<double>& center, const Interval& center_value,
                     Scratch& scratch, std::vector<Interval>* gradient = nullptr) const;
  // Upper bound of F over the points of `box` where the constraints with a multiplier hold: the
  // smaller of upper_bound and the bound of G = F - lambda_k h_k (lambda_k >= 0, so G >= F where
  // h_k <= 0; G's expansion is F's minus lambda_k times h_k's), tried for each such constraint when
  // the first bound is not below 0.
  double region_upper_bound(const Box& box, const std::vector<double>& center, const Interval& center_value,
                            Scratch& scratch, std::vector<Interval>* gradient = nullptr) const;
  std::size_t num_multipliers() const { return multipliers_.size(); }
  // Multipliers tried per constraint: the first from the gradients at the center, then each
  // kMultiplierStep times the one before.
  static constexpr int kMultiplierTries = 5;
  static constexpr double kMultiplierStep = 4.0;
  // The same with storage of the form's own (not for concurrent use).
  double upper_bound(const Box& box, const std::vector<double>& center, const Interval& center_value) {
    return upper_bound(box, center, center_value, own_);
  }
  // F at a point (double coordinates) from F's expanded form; false when F did not expand (its tape
  // is then the way). Needs UpwardRounding.
  bool value_at(const std::vector<double>& point, Interval& out, Scratch& scratch) const;
  // Whether the expansion is F itself (F of degree <= order()): no remainder term over the box.
  bool exact() const { return exact_; }
  // What the coefficients at a center cost: the terms of their expanded polynomials, or the
  // instructions of their tape where they did not expand.
  std::size_t center_cost() const;

  int order() const { return order_; }
  std::size_t num_terms() const { return terms_.size(); }

 private:
  // One nonzero derivative D^a F / a!: up to K (variable, exponent) pairs.
  struct Term {
    std::array<std::uint16_t, kMaxOrder> variable{};
    std::array<std::uint8_t, kMaxOrder> exponent{};
    std::uint8_t count = 0;     // distinct variables
    bool at_center = true;      // order < K (or F of degree <= K): enclosed at c; else over the box
    bool has_output = true;     // false: a slot for moved coefficients only (starts at 0)
    std::uint32_t output = 0;   // output index in its tape
    double factorial = 1;       // a!
    Interval inverse_factorial{1.0};  // 1 / a!, enclosed
    std::array<int, kMaxOrder> dropped{};  // the slot without variable v (-1: the constant)
  };
  // A constraint h_k of degree <= K: h_k(c) at center output value_output, and (slot, center
  // output) for each nonzero D^a h_k.
  struct Multiplier {
    std::uint32_t value_output = 0;
    std::vector<std::pair<std::uint32_t, std::uint32_t>> terms;
  };
  // At most this many free sides for the tensor Bernstein bound ((K + 1)^free coefficients).
  static constexpr int kTensorMaxVariables = 2;
  // sup of constant + sum coefficient_s d^a over the sides in scratch, from the Bernstein
  // coefficients of the whole polynomial (mixed terms included) on each orthant around the center;
  // +inf when more than kTensorMaxVariables sides are free, or once the bound is not below `cutoff`
  // (a bound already known, which this one could then not improve).
  double tensor_bernstein_sup(const Interval& constant, Scratch& scratch, double cutoff) const;
  // D^a f / a! from D^a f (a = t's multi-index), enclosed.
  static Interval divided_by_factorial(const Term& t, const Interval& derivative);
  // Evaluates the tapes at `center` (and over `box`) into scratch.base; false when the center is
  // not in the box or the sizes differ.
  bool load(const Box& box, const std::vector<double>& center, Scratch& scratch) const;
  // The bound of the polynomial with coefficients scratch.coefficient (changed) and constant term
  // center_value; with `tensor`, also its tensor Bernstein bound where the others are not below 0.
  double bound(const Box& box, const std::vector<double>& center, const Interval& center_value,
               Scratch& scratch, bool tensor, std::vector<Interval>* gradient = nullptr) const;
  std::size_t n_ = 0;
  int order_ = 0;
  std::vector<Multiplier> multipliers_;
  std::vector<Term> terms_;
  std::vector<Term> slots_;  // terms_, then the multi-indices made by dropping variables
  bool exact_ = false;       // no order-K term over the box: the expansion is F itself
  expr::Tape center_tape_, box_tape_;
  // The center outputs expanded into monomials, evaluated without the tape when all expand (the
  // usual case: they are derivatives of polynomials).
  std::optional<expr::ExpandedPolynomials> center_polynomials_;
  std::optional<expr::ExpandedPolynomials> value_polynomial_;  // F itself
  // Per slot: whether its coefficient is the same at every center (a constant derivative of the
  // expanded outputs, divided by a! once), and that coefficient.
  std::vector<unsigned char> constant_slot_;
  std::vector<Interval> constant_base_;
  std::size_t num_center_outputs_ = 0, num_box_outputs_ = 0;
  // One term of dF/dd_i: slot s's coefficient times `factor` (d_i's exponent in it) times the
  // monomial of slot `monomial`, the multi-index with d_i's exponent one less (always a slot: every
  // multi-index below a nonzero derivative's is one too), or -1 for the constant 1 (s is d_i itself).
  // Made once, so that the slope loop of each bound does no index arithmetic.
  struct SlopeTerm {
    std::uint32_t slot = 0;
    std::uint16_t variable = 0;
    std::uint8_t factor = 1;
    int monomial = -1;
  };
  std::vector<SlopeTerm> slope_terms_;    // by variable: those of d_i in [slope_begin_[i], slope_begin_[i + 1])
  std::vector<std::uint32_t> slope_begin_;
  std::vector<std::uint32_t> monomial_order_;  // the slots by number of variables
  // Per variable: (slot, position of the variable in it) for the slots it appears in, in slot order.
  std::vector<std::vector<std::pair<std::uint32_t, int>>> occurrences_;
  // univariate_[i * (K + 1) + k]: the slot of d_i^k, or -1.
  std::vector<int> univariate_;
  std::vector<std::size_t> mixed_;  // the slots in two or more variables
  Scratch own_;
};

// A condition's Taylor form, compiled on first use and then shared: by the threads of a run and by
// every run on the same compiled condition (a paving or a bisection runs the verifier many times).
// Thread-safe.
class SharedTaylorForm {
 public:
  SharedTaylorForm(expr::Expr f, std::size_t num_variables, std::vector<expr::Expr> constraints = {})
      : f_(std::move(f)), num_variables_(num_variables), constraints_(std::move(constraints)) {}
  // The form, compiled by the first caller; null when no order >= 2 fits the budget.
  const TaylorForm* get() const;

 private:
  expr::Expr f_;
  std::size_t num_variables_;
  std::vector<expr::Expr> constraints_;
  mutable std::once_flag once_;
  mutable std::unique_ptr<const TaylorForm> form_;
};

// The step of the box evaluator: the form, compiled on first use (a problem whose boxes the cheaper
// enclosures all decide never pays for it), applied only where it may prove the box.
class TaylorStep {
 public:
  // form: the condition's shared form; eligible: the condition is a polynomial (otherwise the step
  // does nothing).
  // region: bound F over the box's part in the region (TaylorForm::region_upper_bound).
  TaylorStep(std::shared_ptr<const SharedTaylorForm> form, bool eligible, bool region = false);
  // Lowers value's upper bound to the form's bound when that is smaller. Skipped when F(c) >= 0
  // might hold (nothing that contains c can then prove F < 0), when value is already below 0, and
  // when a proof would need the form to shrink the gap between value's bound u and F(c) more than
  // kReach-fold (measured: at most 1 / 0.22 when it proves). A skip never decides anything.
  void refine(const Box& box, const std::vector<double>& center, const Interval& center_value, Interval& value);
  // The form as the box's only enclosure, where the expansion is F itself: value := (-inf, u] with u
  // the form's bound (over the box's part in the region with `region`), and gradient := dF/dx over
  // the box from the expansion (the derivative of an exact expansion is F's). Not filtered by
  // kReach: no earlier bound exists. False, with value and gradient unspecified, when the form is
  // not exact, F(c) < 0 is not certain, or the form gave no gradient (a center outside the box,
  // coefficients that are not finite).
  bool enclose_alone(const Box& box, const std::vector<double>& center, const Interval& center_value,
                     Interval& value, std::vector<Interval>& gradient);
  // Whether enclose_alone should replace the natural extension of F and its gradient, whose tape has
  // `natural_instructions` instructions: the form is exact and its coefficients at a center cost no
  // more than that tape (then the tape is no cheap filter before the form, and the form's gradient is
  // the tighter one on the small boxes that make up most of a run). Compiles the form.
  bool prefer_alone(std::size_t natural_instructions);
  static constexpr double kReach = 5.0;
  // F at a point from the form's expanded F (compiling the form on first use); false when the step
  // is off or F did not expand.
  bool value_at(const std::vector<double>& point, Interval& out);

  // Whether the last refine computed the form's bound (the affine step then has nothing to add
  // when the form is exact: see BoxEvaluator::refine_with_affine).
  bool tried() const { return tried_; }
  bool exact() const { return compiled_ && compiled_->exact(); }

 private:
  // The shared form, compiled on the first call; false (and the step off from then on) when no
  // form fits the budget.
  bool compiled();
  std::shared_ptr<const SharedTaylorForm> form_;
  bool eligible_ = false;
  bool region_ = false;
  bool tried_ = false;
  const TaylorForm* compiled_ = nullptr;
  TaylorForm::Scratch scratch_;
};

// sup over d in [-minus, plus] (minus, plus >= 0) of a d + 1/2 h d^2 for every a in [a_lo, a_hi]
// and every curvature up to h, rounded upward; +inf unless all are finite. Exposed for the tests.
double parabola_sup(double a_lo, double a_hi, double h, double minus, double plus);

// sup over t in [0, s] (s >= 0) of sum_{k=1..degree} a_k t^k for every a_k in coefficients[k - 1],
// from the Bernstein coefficients on [0, s], rounded upward (degree <= TaylorForm::kMaxOrder).
double bernstein_sup(const Interval* coefficients, int degree, double s);

}  // namespace sliver::verify
