#include "verify/branch_and_bound.hpp"

#include "verify/distributed_wave.hpp"

#include "numerics/interrupt.hpp"
#include "verify/memory_budget.hpp"
#include "verify/positive_definite.hpp"

#include <chrono>
#include <optional>
#include <cmath>
#include <iostream>

namespace sliver::verify {

std::string to_string(CertificateStatus status) {
  switch (status) {
    case CertificateStatus::proved: return "proved";
    case CertificateStatus::refuted: return "refuted";
    case CertificateStatus::unknown: return "unknown";
    case CertificateStatus::vacuous: return "vacuous";
  }
  return "unknown";
}

Box initial_box(const ItoProblem& problem) {
  Box box;
  for (const auto& s : problem.states) box.push_back(s.outer);
  for (const auto& p : problem.params) box.push_back(p.outer);
  return box;
}

BoxProcessor::BoxProcessor(const ItoProblem& problem, const CompiledCondition& condition,
                           EnclosureOptions options, double min_width, RegionContraction contraction)
    : problem_(problem), condition_(condition), evaluator_(condition, options), min_width_(min_width),
      contractor_(problem), contraction_(contractor_.active() ? contraction : RegionContraction::off) {}

BoxProcessor::BoxProcessor(const ItoProblem& problem, const CompiledCondition& condition,
                           EnclosureOptions options, double min_width, RegionContraction contraction,
                           const RegionContractor& contractor)
    : problem_(problem), condition_(condition), evaluator_(condition, options), min_width_(min_width),
      contractor_(contractor), contraction_(contractor_.active() ? contraction : RegionContraction::off) {}

bool BoxProcessor::inside_exclude(const Box& box) const {
  if (problem_.exclude.empty()) return false;
  for (std::size_t i = 0; i < problem_.states.size(); ++i)
    if (!is_subset(box[i], problem_.exclude[i].interior)) return false;
  return true;
}

bool BoxProcessor::overlaps_exclude_interior(const Box& box) const {
  if (problem_.exclude.empty()) return false;
  for (std::size_t i = 0; i < problem_.states.size(); ++i) {
    const Interval& e = problem_.exclude[i].interior;
    if (!(box[i].lower() < e.upper() && box[i].upper() > e.lower())) return false;
  }
  return true;
}

std::optional<std::size_t> BoxProcessor::exclude_split(const Box& box, double& at) const {
  std::optional<std::size_t> best;
  double best_width = -1;
  for (std::size_t i = 0; i < problem_.states.size(); ++i) {
    const Interval& e = problem_.exclude[i].interior;
    for (double cut : {e.lower(), e.upper()}) {
      if (box[i].lower() < cut && cut < box[i].upper() && width(box[i]) > best_width) {
        best = i;
        best_width = width(box[i]);
        at = cut;
      }
    }
  }
  return best;
}

bool BoxProcessor::violates_constraint(const Box& box) {
  for (std::size_t k = 0; k < condition_.constraints.size(); ++k)
    if (evaluator_.constraint(k, box).lower() > 0) return true;
  return false;
}

bool BoxProcessor::check_witness(const std::vector<double>& point, const Box& keep,
                                 const std::vector<SideRole>& roles, std::optional<Witness>& found,
                                 const Interval* value_at_point) {
  const std::size_t n = problem_.states.size();
  Box& w = witness_box_;
  w.resize(point.size());
  // The reported point: as given, pulled into the inner ranges, midpoints of the sides kept whole.
  auto reported = [&](std::size_t i) {
    const VariableRange& range = problem_.variable(i);
    if (!roles.empty() && roles[i] != SideRole::free) return midpoint(keep[i]);
    if (is_empty(range.inner)) return point[i];
    return std::clamp(point[i], range.inner.lower(), range.inner.upper());
  };
  bool is_point_box = true;  // w is the point box of `point`
  for (std::size_t i = 0; i < point.size(); ++i) {
    const VariableRange& range = problem_.variable(i);
    if (!roles.empty() && roles[i] != SideRole::free) {
      w[i] = keep[i];  // kept whole: the witness then holds for every value of this side at once
      is_point_box = false;
    } else if (is_empty(range.inner)) {
      w[i] = range.outer;  // a thin decimal range: its enclosure contains the written value
      is_point_box = false;
    } else {
      const double r = reported(i);
      w[i] = Interval(r);
      is_point_box = is_point_box && r == point[i];
    }
  }
  if (!problem_.exclude.empty()) {
    bool outside = false;
    for (std::size_t i = 0; i < n && !outside; ++i) {
      const Interval& e = problem_.exclude[i].outer;
      outside = w[i].upper() <= e.lower() || w[i].lower() >= e.upper();
    }
    if (!outside) return false;
  }
  for (std::size_t k = 0; k < condition_.constraints.size(); ++k)
    if (!(evaluator_.constraint(k, w).upper() <= 0)) return false;
  if (!evaluator_.defined_on(w)) return false;
  const Interval f = value_at_point && is_point_box ? *value_at_point : evaluator_.natural(w);
  if (is_empty(f) || !(f.lower() >= 0)) return false;
  if (!found) found.emplace();
  found->point.resize(point.size());
  for (std::size_t i = 0; i < point.size(); ++i) found->point[i] = reported(i);
  found->value_lower = f.lower();
  return true;
}

bool BoxProcessor::refute_for_all(const Box& box, const std::vector<SideRole>& roles,
                                  std::optional<Witness>& found) {
  midpoint_.resize(box.size());
  for (std::size_t i = 0; i < box.size(); ++i) midpoint_[i] = midpoint(box[i]);  // box_midpoint's values
  return check_witness(midpoint_, box, roles, found);
}

std::optional<Witness> BoxProcessor::refute_for_all(const Box& box, const std::vector<SideRole>& roles) {
  std::optional<Witness> found;
  refute_for_all(box, roles, found);
  return found;
}

std::optional<std::size_t> BoxProcessor::choose_split(const Box& box, const BoxEnclosure& e,
                                                      const std::vector<SideRole>& roles) const {
  std::optional<std::size_t> best;
  double best_score = -1, best_width = -1;
  for (std::size_t i = 0; i < box.size(); ++i) {
    const SideRole role = roles.empty() ? SideRole::free : roles[i];
    if (role == SideRole::fixed) continue;
    const double w = width(box[i]);
    if (role == SideRole::free && !(w > min_width_)) continue;
    // Width times the derivative's magnitude estimates how much F varies along the side.
    double score = w;
    if (i < e.gradient.size() && !is_empty(e.gradient[i])) score = w * mag(e.gradient[i]);
    if (std::isnan(score)) score = kInf;
    if (score > best_score || (score == best_score && w > best_width)) {
      best = i;
      best_score = score;
      best_width = w;
    }
  }
  return best;
}

BoxOutcome BoxProcessor::process(const Box& box, const std::vector<SideRole>& roles) {
  BoxOutcome out;
  process(box, roles, out);
  return out;
}

namespace {

// out.children = the two halves of box split at `at` on side d, assigned into the vectors out already
// holds (a reused outcome allocates nothing).
void set_children(BoxOutcome& out, const Box& box, std::size_t d, double at) {
  out.children.resize(2);
  out.children[0] = box;
  out.children[1] = box;
  out.children[0][d] = Interval(box[d].lower(), at, true);
  out.children[1][d] = Interval(at, box[d].upper(), true);
}

// The same at both bounds a < b of the exclude box's side d where both lie strictly inside box[d],
// `center` lies between them, and the piece between them lies in the exclude box's interior (every
// other state side inside it: the test that discards a box inside the exclude box): three
// children, in order along d. Otherwise at `at` alone.
void set_children_at_exclude(BoxOutcome& out, const Box& box, std::size_t d, double at,
                             const std::vector<ExcludeRange>& exclude, double center) {
  const double l = box[d].lower(), u = box[d].upper();
  const double a = exclude[d].interior.lower(), b = exclude[d].interior.upper();
  bool middle_excluded = l < a && a < center && center < b && b < u;
  for (std::size_t i = 0; i < exclude.size() && middle_excluded; ++i)
    if (i != d) middle_excluded = is_subset(box[i], exclude[i].interior);
  if (!middle_excluded) {
    set_children(out, box, d, at);
    return;
  }
  out.children.resize(3);
  for (Box& c : out.children) c = box;
  out.children[0][d] = Interval(l, a, true);
  out.children[1][d] = Interval(a, b, true);
  out.children[2][d] = Interval(b, u, true);
}

}  // namespace

void BoxProcessor::process(const Box& box, const std::vector<SideRole>& roles, BoxOutcome& out) {
  out.verdict = BoxVerdict::undecided;
  out.sup = kInf;
  // out.witness is left as it is too (refuted boxes overwrite it, keeping its storage).
  out.split_dim = 0;
  // out.children is left as it is: its boxes' storage serves the next split.
  out.method = LeafMethod::none;
  const bool excluded = inside_exclude(box);
  if (excluded || violates_constraint(box)) {
    out.verdict = BoxVerdict::discarded;
    out.method = excluded ? LeafMethod::exclude_box : LeafMethod::constraint;
    return;
  }
  // The condition is evaluated on `eval`: the box, or the box contracted to its part in the region.
  const Box* eval = &box;
  if (contraction_ != RegionContraction::off) {
    bool empty = false;
    if (contractor_.num_constraints() == 0) {
      // The exclude cut alone: the box is copied only when a side is cut.
      std::size_t side = 0;
      Interval to;
      const auto cut = contractor_.exclude_cut(box, side, to);
      empty = cut == RegionContractor::ExcludeCut::empty;
      if (cut == RegionContractor::ExcludeCut::narrowed && contraction_ == RegionContraction::shrink) {
        contracted_ = box;
        contracted_[side] = to;
        eval = &contracted_;
      }
    } else {
      contracted_ = box;
      empty = !contractor_.contract(contracted_);
      if (contraction_ == RegionContraction::shrink) eval = &contracted_;
    }
    if (empty) {
      out.verdict = BoxVerdict::discarded;
      out.method = LeafMethod::constraint;
      return;
    }
  }
  // A box around the exclude box with F >= 0 at its center for sure is proved by none of the
  // enclosures (each bounds F over the whole box, so its bound is >= F(c); the Taylor step, whose
  // region bound need not be, is skipped when F(c) >= 0 may hold), and it is split at the exclude
  // box anyway: after the center witness it is split there without the enclosures. The root of a
  // search around an equilibrium (F(0) = 0) is such a box, and a paving searches from one for every
  // parameter box.
  if (overlaps_exclude_interior(box)) {
    double at = 0;
    if (const auto d = exclude_split(box, at)) {
      candidate_.resize(eval->size());
      witness_box_.resize(eval->size());
      for (std::size_t i = 0; i < eval->size(); ++i) {
        candidate_[i] = midpoint((*eval)[i]);
        witness_box_[i] = Interval(candidate_[i]);
      }
      const Interval at_center = evaluator_.natural(witness_box_);
      if (!is_empty(at_center) && at_center.lower() >= 0) {
        if (check_witness(candidate_, box, {}, out.witness, &at_center)) {
          out.verdict = BoxVerdict::refuted;
          out.method = LeafMethod::witness_center;
          return;
        }
        out.verdict = BoxVerdict::split;
        out.split_dim = *d;
        // With c inside the exclude box along d and the other states inside it, the piece beyond the
        // cut holds c too (no enclosure proves it) and no exclude cut but the other bound of side d:
        // it would be cut there next, so it is cut there at once.
        set_children_at_exclude(out, box, *d, at, problem_.exclude, candidate_[*d]);
        return;
      }
    }
  }
  BoxEnclosure& e = evaluator_.enclose(*eval);
  auto proved = [&] { return !is_empty(e.value) && e.value.upper() < 0 && evaluator_.defined_on(*eval); };
  if (proved()) {
    out.verdict = BoxVerdict::proved;
    out.sup = e.value.upper();
    out.method = LeafMethod::interval;
    return;
  }
  if (!is_empty(e.center_value) && e.center_value.upper() >= 0) {
    candidate_ = e.center;
    if (check_witness(candidate_, box, {}, out.witness, &e.center_value)) {
      out.verdict = BoxVerdict::refuted;
      out.method = LeafMethod::witness_center;
      return;
    }
  }
  // The affine step before the vertex witness: a box cannot be both proved (F < 0 on its part of the
  // region) and refuted (F >= 0 at a point of that part), so the order changes no verdict, and the
  // boxes the affine step proves (most of those it is tried on) skip the witness evaluation.
  evaluator_.refine_with_affine(*eval, e);
  if (proved()) {
    out.verdict = BoxVerdict::proved;
    out.sup = e.value.upper();
    out.method = LeafMethod::affine;
    return;
  }
  // Then the vertex where the linearisation of F is largest: violations often sit at corners of the
  // parameter box, far from the midpoint.
  if (!e.gradient.empty()) {
    std::vector<double>& vertex = candidate_;
    vertex = e.center;
    bool moved = false;
    for (std::size_t i = 0; i < box.size(); ++i) {
      if (is_empty(e.gradient[i]) || width((*eval)[i]) == 0) continue;
      const double g = midpoint(e.gradient[i]);
      if (g > 0) vertex[i] = (*eval)[i].upper(), moved = true;
      else if (g < 0) vertex[i] = (*eval)[i].lower(), moved = true;
    }
    if (moved) {
      if (check_witness(vertex, box, {}, out.witness)) {
        out.verdict = BoxVerdict::refuted;
        out.method = LeafMethod::witness_vertex;
        return;
      }
    }
  }
  double at = 0;
  if (overlaps_exclude_interior(box)) {
    if (auto d = exclude_split(box, at)) {
      out.verdict = BoxVerdict::split;
      out.split_dim = *d;
      set_children(out, box, *d, at);
      return;
    }
  }
  const auto d = choose_split(box, e, roles);
  if (!d) {
    out.verdict = BoxVerdict::undecided;
    out.method = LeafMethod::min_width;
    return;
  }
  out.split_dim = *d;
  if (!roles.empty() && roles[*d] != SideRole::free) {
    out.verdict = BoxVerdict::split_frozen;
    return;
  }
  // The halves of bisect_box (split at the midpoint).
  out.verdict = BoxVerdict::split;
  set_children(out, box, *d, midpoint(box[*d]));
}

CertifyResult certify_ito_condition(const ItoProblem& problem, const CompiledCondition& condition,
                                    const CertifyOptions& options) {
  using Clock = std::chrono::steady_clock;
  const auto start = Clock::now();
  auto last_report = start;
  CertifyResult result;
  const Box root = initial_box(problem);
  const double total_volume = box_volume(root);

  distributed::DistributedWaveExecutor executor(options.distributed, options.threads, 64, 16, 64, 16, "verify");
  const RegionContractor contractor = RegionContractor::for_problem(condition.region.get(), problem);
  tbb::enumerable_thread_specific<BoxProcessor> processors(
      [&] {
        const RegionContraction contraction = options.tree && options.contraction == RegionContraction::shrink
                                                  ? RegionContraction::decide
                                                  : options.contraction;
        const EnclosureOptions enclosure = options.tree ? options.enclosure.for_recorded_tree() : options.enclosure;
        return BoxProcessor(problem, condition, enclosure, options.min_width, contraction, contractor);
      });
  auto decide = [](BoxProcessor& p, const Box& b) { return p.process(b); };
  if (executor.is_worker()) {
    executor.serve<BoxProcessor, BoxOutcome>(processors, decide);
    return result;
  }

  std::vector<Box> wave{root};
  std::vector<BoxOutcome> outcomes;
  // Certificate recording: the tree node of each box of the wave (empty when not recording).
  CertificateTree* tree = options.tree;
  std::vector<CertificateTree::NodeId> ids, next_ids;
  if (tree) ids.push_back(tree->start(root));
  auto record = [&](std::size_t i, LeafVerdict v, LeafMethod m) {
    if (tree) tree->leaf(ids[i], v, m);
  };
  std::size_t processed = 0;
  double proved_volume = 0, undecided_volume = 0;
  const std::size_t box_bytes = bytes_per_box(root.size());
  while (!wave.empty()) {
    const std::size_t budget = options.max_boxes > processed ? options.max_boxes - processed : 0;
    if (wave.size() > budget && result.budget_exhausted.empty()) result.budget_exhausted = "boxes";
    const std::vector<Box> over_budget = split_off_over_budget(wave, budget);
    executor.run(wave, outcomes, processors, decide);
    throw_if_interrupted();
    processed += wave.size();
    std::vector<Box> next;
    next_ids.clear();
    for (std::size_t i = 0; i < wave.size(); ++i) {
      BoxOutcome& o = outcomes[i];
      switch (o.verdict) {
        case BoxVerdict::proved:
          record(i, LeafVerdict::proved, o.method);
          ++result.boxes.proved;
          proved_volume += box_volume(wave[i]);
          result.margin = std::max(result.margin, o.sup);
          break;
        case BoxVerdict::refuted:
          ++result.boxes.refuted;
          if (tree) tree->leaf(ids[i], LeafVerdict::refuted, o.method, o.witness->point);
          if (!result.witness) result.witness = std::move(o.witness);
          break;
        case BoxVerdict::discarded:
          record(i, o.method == LeafMethod::exclude_box ? LeafVerdict::excluded : LeafVerdict::constraint, o.method);
          ++result.boxes.discarded;
          break;
        case BoxVerdict::split:
        case BoxVerdict::split_frozen:
          // Two waves (this one and the next) are alive at once: both count against the memory budget.
          if (options.max_memory > 0 && (wave.size() + next.size() + o.children.size()) > options.max_memory / box_bytes) {
            if (result.budget_exhausted.empty() || result.budget_exhausted == "boxes") result.budget_exhausted = "memory";
            ++result.boxes.undecided;
            undecided_volume += box_volume(wave[i]);
            record(i, LeafVerdict::undecided, LeafMethod::budget);
            break;
          }
          if (tree) tree->split(ids[i], wave[i], o.children, o.split_dim, problem.exclude, next_ids);
          for (auto& c : o.children) next.push_back(std::move(c));
          break;
        case BoxVerdict::undecided:
          record(i, LeafVerdict::undecided, o.method);
          ++result.boxes.undecided;
          undecided_volume += box_volume(wave[i]);
          break;
      }
    }
    for (const Box& b : over_budget) {
      ++result.boxes.undecided;
      undecided_volume += box_volume(b);
    }
    if (result.witness) {
      // Stop at the first wave with a witness; what is left is neither proved nor refuted.
      for (const Box& b : next) {
        ++result.boxes.undecided;
        undecided_volume += box_volume(b);
      }
      break;
    }
    wave = std::move(next);
    std::swap(ids, next_ids);
    const auto now = Clock::now();
    if (!options.quiet && now - start > std::chrono::seconds(1) && now - last_report > std::chrono::milliseconds(500)) {
      std::cerr << "verify: " << processed << " boxes processed, " << wave.size() << " pending, "
                << result.boxes.proved << " proved\n";
      last_report = now;
    }
  }
  executor.finish(options.quiet);
  result.status = result.witness              ? CertificateStatus::refuted
                  : result.boxes.undecided > 0  ? CertificateStatus::unknown
                  : result.boxes.proved == 0    ? CertificateStatus::vacuous
                                                : CertificateStatus::proved;
  if (result.status != CertificateStatus::unknown) result.budget_exhausted.clear();
  if (result.status == CertificateStatus::proved && options.prove_positive_definite) {
    PositiveDefiniteOptions pd;
    pd.max_boxes = options.positive_definite_boxes;
    pd.min_width = options.min_width;
    pd.threads = options.threads;
    const PositiveDefiniteResult p = prove_positive_definite(problem, pd, condition.positive_definite.get());
    result.lyapunov = p.proved;
    result.lyapunov_note = p.reason;
  }
  if (result.status == CertificateStatus::proved && !options.prove_positive_definite)
    result.lyapunov_note = "positive definiteness not checked";
  if (total_volume > 0 && std::isfinite(total_volume)) {
    result.volume_proved = proved_volume / total_volume;
    result.volume_undecided = undecided_volume / total_volume;
  }
  result.seconds = std::chrono::duration<double>(Clock::now() - start).count();
  return result;
}

}  // namespace sliver::verify
