// Enclosures of the condition F over a box: the tightest of the natural interval extension, affine
// arithmetic, the centered (mean-value) form with monotonicity and the Taylor form, intersected; or,
// for a polynomial F whose Taylor expansion is F itself and costs no more to make than the natural
// extension with its gradient, the Taylor form alone (TaylorStep::prefer_alone). Also point values for
// refutation and constraint enclosures. The affine step uses sliver::DenseAffine (one coefficient per
// variable, one accumulated error: O(n) per operation) when F is a polynomial in at most 16 variables,
// and sliver::Affine (a fresh shared symbol per operation) otherwise.
// Every result is a sound enclosure; call from inside an UpwardRounding scope. One evaluator per thread.
#pragma once

#include <vector>

#include "numerics/affine.hpp"
#include "numerics/affine_dense.hpp"
#include "verify/box.hpp"
#include "verify/ito_problem.hpp"
#include "verify/taylor_form.hpp"

namespace sliver::verify {

// Which enclosures to compute (all on by default; the natural extension is used unless the Taylor form
// alone encloses F, which needs `taylor` and `centered`).
struct EnclosureOptions {
  bool affine = true;    // affine arithmetic on F
  bool centered = true;  // mean-value form F(c) + G(B)(B - c), and the monotonicity reduction
  bool taylor = true;     // polynomial F: its Taylor expansion at the midpoint (verify/taylor_form.hpp)
  // The Taylor step bounds F only over the box's part in the region, with multipliers of the
  // polynomial constraints (TaylorForm::region_upper_bound).
  bool multipliers = true;
  // The natural interval extension alone (every other enclosure off).
  static EnclosureOptions natural_only() { return {false, false, false, false}; }
  // These options for a run that records a certificate tree: the checker replays each leaf with its
  // own enclosures, which bound F over the whole leaf, so the multipliers' region-only bounds are off.
  EnclosureOptions for_recorded_tree() const {
    EnclosureOptions e = *this;
    e.multipliers = false;
    return e;
  }
};

struct BoxEnclosure {
  // Encloses F over the box; with EnclosureOptions::multipliers its upper bound may hold only over
  // the box's part in the region (which is all a proof needs).
  Interval value;
  std::vector<Interval> gradient;  // encloses dF/dv over the box (natural extension, or the Taylor
                                   // form's expansion when it encloses F alone)
  Interval center_value;           // F at the box midpoint (an enclosure of the exact value, from the
                                   // tape or from F's expanded form); empty
                                   // when the natural extension already gives value.upper() < 0
  std::vector<double> center;      // that midpoint
};

class BoxEvaluator {
 public:
  BoxEvaluator(const CompiledCondition& condition, EnclosureOptions options);

  // Natural extension and (if enabled) the centered form; affine arithmetic is a separate, later step
  // because it costs the most and is only worth it when the cheaper forms neither prove nor refute.
  // The result lives in the evaluator (its vectors are reused: no allocation per box) and is valid
  // until the next call.
  BoxEnclosure& enclose(const Box& box);
  // Intersects e.value with the affine enclosure (if enabled), unless the affine step cannot
  // reach sup F < 0: skipped when F at the midpoint c is >= 0 (exact), or, for polynomial F, when a
  // proof would need the affine bound to shrink the gap u - F(c) (u the bound known so far) more than
  // kAffineReach-fold (measured on polynomial F: at most about 3-fold). A skip only leaves the box
  // to be split; it never decides anything.
  void refine_with_affine(const Box& box, BoxEnclosure& e);
  static constexpr double kAffineReach = 4.0;
  // F over a (usually degenerate) box with no refinement: the natural extension.
  Interval natural(const Box& box);
  // Whether the affine step may still prove the box (see refine_with_affine).
  bool affine_can_decide(const BoxEnclosure& e) const;
  // Enclosure of constraint h_k over the box.
  Interval constraint(std::size_t k, const Box& box);
  // Is F defined on the whole box (every partial operation inside its domain)?
  bool defined_on(const Box& box);

 private:
  const CompiledCondition& condition_;
  EnclosureOptions options_;
  // One workspace per tape: a workspace re-prepares itself whenever the tape changes.
  expr::Workspace<Interval> value_ws_, gradient_ws_, guard_ws_;
  std::vector<expr::Workspace<Interval>> constraint_ws_;
  expr::Workspace<Affine> affine_ws_;
  std::vector<Interval> guard_values_;
  std::vector<Interval> outputs_;
  std::vector<Affine> affine_inputs_;
  expr::Workspace<DenseAffine> dense_ws_;
  std::vector<DenseAffine> dense_inputs_;
  bool dense_affine_ = false;  // a polynomial F: DenseAffine instead of Affine
  // Whether the Taylor form alone encloses F (TaylorStep::prefer_alone), decided on the first box:
  // from the condition alone, so every thread and every run decides the same.
  enum class Choice { undecided, yes, no };
  Choice taylor_alone_ = Choice::undecided;
  bool taylor_alone();
  Box scratch_;
  BoxEnclosure enclosure_;
  TaylorStep taylor_;
};

}  // namespace sliver::verify
