#include "verify/box_enclosure.hpp"

namespace sliver::verify {

namespace {

// Only sums and products: the one-error-term affine form loses nothing that matters there (the
// correlations it drops are between rounding errors), while for a shared nonlinear subexpression
// such as sin(x) used in several terms the linearisation error must stay one shared symbol.
bool polynomial_tape(const expr::Tape& tape) {
  for (const expr::Instruction& in : tape.instructions()) {
    switch (in.op) {
      case expr::Op::neg:
      case expr::Op::add:
      case expr::Op::sub:
      case expr::Op::mul:
      case expr::Op::sqr: break;
      case expr::Op::pow_int:
        if (in.immediate < 0) return false;
        break;
      default: return false;
    }
  }
  return true;
}

// value := value intersected with a (an enclosure of F over the box). value's upper bound may hold
// only over the box's part in the region (the Taylor step's multipliers), and lie below a: an empty
// intersection then says that part is empty, and value is kept.
void narrow(Interval& value, const Interval& a) {
  if (is_empty(a)) return;
  const Interval both = intersect(value, a);
  if (!is_empty(both)) value = both;
}

}  // namespace

BoxEvaluator::BoxEvaluator(const CompiledCondition& condition, EnclosureOptions options)
    : condition_(condition),
      options_(options),
      constraint_ws_(condition.constraints.size()),
      dense_affine_(condition.num_variables <= DenseAffine::kMaxSymbols && polynomial_tape(condition.value)),
      taylor_(condition.taylor ? condition.taylor
                               : std::make_shared<const SharedTaylorForm>(condition.condition, condition.num_variables),
              options.taylor && polynomial_tape(condition.value), options.multipliers) {}

bool BoxEvaluator::taylor_alone() {
  if (taylor_alone_ == Choice::undecided) {
    const bool eligible = options_.taylor && options_.centered && !condition_.single_use;
    taylor_alone_ = eligible && taylor_.prefer_alone(condition_.value_and_gradient.num_instructions()) ? Choice::yes
                                                                                                       : Choice::no;
  }
  return taylor_alone_ == Choice::yes;
}

bool BoxEvaluator::defined_on(const Box& box) {
  return domain_holds(condition_.domain, box, guard_values_, guard_ws_);
}

Interval BoxEvaluator::natural(const Box& box) {
  Interval out;
  condition_.value.evaluate(box.data(), &out, value_ws_);
  return out;
}

Interval BoxEvaluator::constraint(std::size_t k, const Box& box) {
  Interval out;
  condition_.constraints[k].evaluate(box.data(), &out, constraint_ws_[k]);
  return out;
}

BoxEnclosure& BoxEvaluator::enclose(const Box& box) {
  const std::size_t n = box.size();
  BoxEnclosure& e = enclosure_;
  e.center.resize(n);
  for (std::size_t i = 0; i < n; ++i) e.center[i] = midpoint(box[i]);
  // Where the Taylor form is F itself and costs no more than the natural extension below, it is the
  // only enclosure (TaylorStep::prefer_alone); F(c) comes from F's expanded form.
  bool have_center = false;
  if (taylor_alone()) {
    have_center = taylor_.value_at(e.center, e.center_value);
    if (have_center && taylor_.enclose_alone(box, e.center, e.center_value, e.value, e.gradient)) return e;
    // F(c) >= 0 may hold (or the form gave nothing): the gradient for the witness and the split
    // comes from the natural extension below.
  }
  // Natural extension of F and of its gradient in one pass (shared subexpressions computed once).
  outputs_.resize(n + 1);
  condition_.value_and_gradient.evaluate(box.data(), outputs_.data(), gradient_ws_);
  e.value = outputs_[0];
  e.gradient.assign(outputs_.begin() + 1, outputs_.end());
  if (!is_empty(e.value) && e.value.upper() < 0) {
    e.center_value = empty_interval();  // proved already: nothing needs F(c)
    return e;
  }
  scratch_.resize(n);
  // F(c): from F's expanded form where the Taylor step has one (cheaper than the tape at a point),
  // else the natural extension on the point box.
  if (!have_center && !taylor_.value_at(e.center, e.center_value)) {
    for (std::size_t i = 0; i < n; ++i) scratch_[i] = Interval(e.center[i]);
    e.center_value = natural(scratch_);
  }
  if (is_empty(e.value) || condition_.single_use) return e;

  if (options_.centered && !is_empty(e.center_value)) {
    // Mean-value form: F(B) in F(c) + sum_i G_i(B) (B_i - c_i). Sound for the nonsmooth functions
    // too: their derivative rules enclose every difference quotient (expression.hpp).
    Interval mv = e.center_value;
    for (std::size_t i = 0; i < n; ++i) mv += e.gradient[i] * (box[i] - e.center[i]);
    if (!is_empty(mv)) e.value = intersect(e.value, mv);
    // Monotonicity: where dF/dv_i has a sign on B, sup F is attained on one face.
    bool reduced = false;
    for (std::size_t i = 0; i < n; ++i) {
      scratch_[i] = box[i];
      if (is_empty(e.gradient[i])) continue;
      if (e.gradient[i].lower() >= 0) {
        scratch_[i] = Interval(box[i].upper());
        reduced = true;
      } else if (e.gradient[i].upper() <= 0) {
        scratch_[i] = Interval(box[i].lower());
        reduced = true;
      }
    }
    if (reduced) {
      const Interval face = natural(scratch_);
      if (!is_empty(face) && face.upper() < e.value.upper())
        e.value = Interval(e.value.lower(), std::max(e.value.lower(), face.upper()), true);
    }
    if (e.value.upper() < 0) return e;
  }
  taylor_.refine(box, e.center, e.center_value, e.value);
  return e;
}

bool BoxEvaluator::affine_can_decide(const BoxEnclosure& e) const {
  if (is_empty(e.center_value)) return true;
  const double at_center = e.center_value.upper();
  // F(c) >= 0 for sure: no enclosure can show F < 0 on a box that contains c.
  if (e.center_value.lower() >= 0) return false;
  // The reach rule below was measured on polynomial F only; elsewhere (sin, sign, ...) the shared
  // error symbols of sliver::Affine can narrow the gap much more, so every box gets the affine step.
  if (!dense_affine_ || !(at_center < 0)) return true;
  // The affine upper bound u_a lies above F(c) too. On the polynomial conditions measured (the
  // scaling family n = 2..6, Van der Pol) (u_a - F(c)) / (u - F(c)) never fell below 0.32, with u
  // the bound already known; an affine step that must shrink that excess more than kAffineReach-fold
  // to reach 0 is skipped (the box is split as it would be after a failed affine step).
  const double excess = e.value.upper() - at_center;
  return !(excess > kAffineReach * -at_center);
}

void BoxEvaluator::refine_with_affine(const Box& box, BoxEnclosure& e) {
  if (!options_.affine || condition_.single_use || is_empty(e.value) || e.value.upper() < 0) return;
  if (!affine_can_decide(e)) return;
  // After the exact Taylor form the affine bound never proved a box it had left (the scaling family
  // n = 2..6 and Van der Pol: it was tried on 9593 boxes at n = 6, 301 at n = 4, 60 at n = 2 and
  // on Van der Pol, and proved none).
  if (taylor_.tried() && taylor_.exact()) return;
  const std::size_t n = box.size();
  if (dense_affine_ && n <= DenseAffine::kMaxSymbols) {
    // One coefficient per variable and one accumulated error: O(n) per operation, no allocation.
    dense_inputs_.resize(n);
    for (std::size_t i = 0; i < n; ++i) dense_inputs_[i] = DenseAffine::input(box[i], i);
    DenseAffine out;
    condition_.value.evaluate(dense_inputs_.data(), &out, dense_ws_);
    narrow(e.value, out.to_interval());
    return;
  }
  AffineNoiseScope scope(n + 1);
  affine_inputs_.resize(n);
  for (std::size_t i = 0; i < n; ++i) affine_inputs_[i] = Affine::from_interval(box[i], i + 1);
  Affine out;
  condition_.value.evaluate(affine_inputs_.data(), &out, affine_ws_);
  narrow(e.value, out.to_interval());
}

}  // namespace sliver::verify
