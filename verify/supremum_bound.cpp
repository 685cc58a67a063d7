#include "verify/supremum_bound.hpp"

#include <algorithm>
#include <cmath>
#include <optional>
#include <stdexcept>
#include <string>

namespace sliver::verify {

namespace {

struct Node {
  double upper;  // bound of e (or |e|) over the box; never NaN, so heap comparisons are a strict order
  Box box;
};

bool lower_priority(const Node& a, const Node& b) { return a.upper < b.upper; }

bool tolerance_met(double lower, double upper, double tolerance) {
  if (upper == -kInf) return true;  // nothing left where e is defined: sup = -inf exactly
  if (lower == -kInf || upper == kInf) return false;  // also keeps inf - inf (NaN) out of the test
  return upper - lower <= tolerance * std::max(1.0, std::abs(upper));
}

class Search {
 public:
  Search(const expr::Tape& tape, const Box& box, bool absolute_value, const SupremumOptions& options)
      : tape_(tape),
        absolute_value_(absolute_value),
        options_(options),
        outputs_(static_cast<std::size_t>(tape.num_outputs())) {
    // Widths relative to the initial box, so that variables on different scales are refined evenly.
    // Unbounded or degenerate sides use scale 1 (an unbounded side is then always the widest).
    for (const Interval& side : box) {
      const double w = width(side);
      scale_.push_back(w > 0 && w < kInf ? w : 1.0);
    }
  }

  // Encloses e over the box and tries its midpoint as a witness for the lower bound. Returns no node
  // when e is defined nowhere on the box, or when the box cannot hold a value above the current lower
  // bound (the box holding the maximiser always has upper >= lower, so dropping the others is sound).
  std::optional<Node> process(Box box, double parent_upper) {
    ++result_.boxes;
    const Interval enclosure = evaluate(box);
    if (is_empty(enclosure)) return std::nullopt;
    // A sub-box's sup is at most its parent's, and the parent's enclosure may have been the tighter one.
    const double upper = std::min(absolute_value_ ? mag(enclosure) : enclosure.upper(), parent_upper);

    std::vector<double> point = box_midpoint(box);
    const Interval at_point = evaluate(point_box(point));
    if (!is_empty(at_point)) {
      // |e(p)| >= mig([a, b]) = max(0, a, -b) for e(p) in [a, b].
      const double candidate = absolute_value_ ? mig(at_point) : at_point.lower();
      if (candidate > result_.lower) {
        result_.lower = candidate;
        result_.argmax = std::move(point);
      }
    }
    if (upper < result_.lower) return std::nullopt;
    return Node{upper, std::move(box)};
  }

  // The side to bisect: the widest relative to the initial box among those wider than min_width whose
  // midpoint is strictly inside (a side one ulp wide would bisect into a copy of itself, forever).
  std::optional<std::size_t> split_side(const Box& box) const {
    std::optional<std::size_t> best;
    double best_score = -1;
    for (std::size_t i = 0; i < box.size(); ++i) {
      const double w = width(box[i]);
      const double m = midpoint(box[i]);
      if (!(w > options_.min_width) || !(box[i].lower() < m && m < box[i].upper())) continue;
      const double score = w / scale_[i];
      if (score > best_score) best = i, best_score = score;
    }
    return best;
  }

  SupremumBound run(const Box& initial) {
    std::vector<Node> heap;  // max-heap on upper
    if (auto root = process(initial, kInf)) heap.push_back(std::move(*root));
    // Max of the uppers of boxes popped but not split: they still bound e on their part of the box.
    double settled_upper = -kInf;
    for (;;) {
      result_.upper = std::max(settled_upper, heap.empty() ? -kInf : heap.front().upper);
      if (tolerance_met(result_.lower, result_.upper, options_.relative_tolerance)) {
        result_.converged = true;
        break;
      }
      if (heap.empty() || result_.boxes + 2 > options_.max_boxes) break;
      std::pop_heap(heap.begin(), heap.end(), lower_priority);
      Node node = std::move(heap.back());
      heap.pop_back();
      const std::optional<std::size_t> side = split_side(node.box);
      if (!side) {
        settled_upper = std::max(settled_upper, node.upper);
        continue;
      }
      auto [low_half, high_half] = bisect_box(node.box, *side);
      for (Box* half : {&low_half, &high_half}) {
        if (auto child = process(std::move(*half), node.upper)) {
          heap.push_back(std::move(*child));
          std::push_heap(heap.begin(), heap.end(), lower_priority);
        }
      }
    }
    return std::move(result_);
  }

 private:
  Interval evaluate(const Box& box) {
    tape_.evaluate<Interval>(box.data(), outputs_.data(), workspace_);
    return outputs_[0];
  }

  const expr::Tape& tape_;
  bool absolute_value_;
  SupremumOptions options_;
  std::vector<double> scale_;
  expr::Workspace<Interval> workspace_;
  std::vector<Interval> outputs_;
  SupremumBound result_;
};

}  // namespace

SupremumBound bound_supremum(const expr::Tape& tape, const Box& box, bool absolute_value,
                             const SupremumOptions& options) {
  if (box.size() != static_cast<std::size_t>(tape.num_variables()))
    throw std::invalid_argument("bound_supremum: the box has " + std::to_string(box.size()) +
                                " sides, the tape " + std::to_string(tape.num_variables()) + " variables");
  if (tape.num_outputs() < 1) throw std::invalid_argument("bound_supremum: the tape has no output");
  for (std::size_t i = 0; i < box.size(); ++i)
    if (is_empty(box[i]))
      throw std::invalid_argument("bound_supremum: side " + std::to_string(i) + " is empty");
  if (!(options.relative_tolerance >= 0) || !(options.min_width >= 0))
    throw std::invalid_argument("bound_supremum: relative_tolerance and min_width must be >= 0");
  UpwardRounding up;
  return Search(tape, box, absolute_value, options).run(box);
}

}  // namespace sliver::verify
