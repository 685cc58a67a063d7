#include "verify/paver.hpp"

#include "verify/distributed_wave.hpp"

#include "numerics/interrupt.hpp"
#include "verify/memory_budget.hpp"

#include <algorithm>
#include <chrono>
#include <memory>
#include <optional>
#include <iostream>
#include <stdexcept>

namespace sliver::verify {

std::string to_string(PaveClass c) {
  switch (c) {
    case PaveClass::certified: return "certified";
    case PaveClass::refuted: return "refuted";
    case PaveClass::undecided: return "undecided";
    case PaveClass::vacuous: return "vacuous";
  }
  return "undecided";
}

namespace {

struct InnerOutcome {
  PaveClass cls = PaveClass::undecided;
  bool split = false;  // split the paver box (only when it is wide enough)
  std::size_t split_side = 0;  // index into the paved list
  double margin = -kInf;
  std::optional<Witness> witness;
  bool whole = false;
  std::shared_ptr<CertificateTree> tree;  // certified and vacuous boxes, when recording
};

// For the distributed executor (the fields above, bit for bit).
void encode(distributed::ByteWriter& w, const InnerOutcome& o) {
  w.put<std::uint8_t>(static_cast<std::uint8_t>(o.cls));
  w.put<std::uint8_t>(o.split ? 1 : 0);
  w.put<std::uint64_t>(o.split_side);
  w.put(o.margin);
  w.put_witness(o.witness);
  w.put<std::uint8_t>(o.whole ? 1 : 0);
}

void decode(distributed::ByteReader& r, InnerOutcome& o) {
  o.cls = static_cast<PaveClass>(r.get<std::uint8_t>());
  o.split = r.get<std::uint8_t>() != 0;
  o.split_side = r.get<std::uint64_t>();
  o.margin = r.get<double>();
  o.witness = r.get_witness();
  o.whole = r.get<std::uint8_t>() != 0;
}

class InnerSolver {
 public:
  InnerSolver(const ItoProblem& problem, const CompiledCondition& condition, const PaveOptions& options,
              const RegionContractor& contractor)
      : problem_(problem),
        options_(options),
        processor_(problem, condition, options.tree ? options.enclosure.for_recorded_tree() : options.enclosure,
                   options.min_width, options.tree ? RegionContraction::decide : RegionContraction::shrink, contractor),
        base_(initial_box(problem)) {}

  InnerOutcome run(const Box& paved_box) {
    // The stack's boxes, the roles and the outcome are members reused from one paver box to the next:
    // a box is copied into a slot that keeps its storage, so the search allocates almost nothing.
    std::size_t top = 0;
    auto push = [&](const Box& b) {
      if (top == stack_.size()) stack_.push_back(b);
      else stack_[top] = b;
      ++top;
    };
    // A child's storage is exchanged with the free slot's (process() assigns into it again).
    auto push_child = [&](Box& b) {
      if (top == stack_.size()) stack_.push_back(b);
      else stack_[top].swap(b);
      ++top;
    };
    push(base_);
    Box& root = stack_[0];
    std::vector<SideRole>& roles = roles_;
    roles.assign(root.size(), SideRole::free);
    std::optional<std::size_t> widest;
    double widest_width = -1;
    for (std::size_t k = 0; k < options_.paved.size(); ++k) {
      const std::size_t v = options_.paved[k];
      root[v] = paved_box[k];
      const bool splittable = width(paved_box[k]) > options_.tolerance;
      roles[v] = splittable ? SideRole::frozen : SideRole::fixed;
      if (splittable && width(paved_box[k]) > widest_width) {
        widest = k;
        widest_width = width(paved_box[k]);
      }
    }
    auto paved_index = [&](std::size_t variable) {
      for (std::size_t k = 0; k < options_.paved.size(); ++k)
        if (options_.paved[k] == variable) return k;
      return std::size_t{0};
    };
    InnerOutcome out;
    // Recording: the state tree of this paver box, and the tree node of each stacked box.
    std::shared_ptr<CertificateTree> tree;
    std::vector<CertificateTree::NodeId> ids;
    if (options_.tree) {
      tree = std::make_shared<CertificateTree>();
      ids.push_back(tree->start(root));
    }
    std::size_t count = 0;
    bool undecided = false, any_proved = false;
    bool point_refuted = false;  // a box refuted at a point: its witness is in outcome_.witness
    while (top > 0 && !interrupted()) {
      --top;
      std::swap(box_, stack_[top]);  // box_'s old storage goes back to the free slot
      const Box& box = box_;
      CertificateTree::NodeId id = 0;
      if (tree) {
        id = ids.back();
        ids.pop_back();
      }
      if (++count > options_.max_inner_boxes) {
        undecided = true;
        break;
      }
      BoxOutcome& o = outcome_;
      processor_.process(box, roles, o);
      switch (o.verdict) {
        case BoxVerdict::proved:
          out.margin = std::max(out.margin, o.sup);
          any_proved = true;
          if (tree) tree->leaf(id, LeafVerdict::proved, o.method);
          break;
        case BoxVerdict::discarded:
          if (tree)
            tree->leaf(id, o.method == LeafMethod::exclude_box ? LeafVerdict::excluded : LeafVerdict::constraint,
                       o.method);
          break;
        case BoxVerdict::refuted: {
          if (processor_.refute_for_all(box, roles, whole_witness_)) {
            out.cls = PaveClass::refuted;
            out.witness = *whole_witness_;
            out.whole = true;
            return out;
          }
          point_refuted = true;
          top = 0;
          break;
        }
        case BoxVerdict::split_frozen:
          out.split = true;
          out.split_side = paved_index(o.split_dim);
          return out;
        case BoxVerdict::split:
          if (tree) {  // ids is a stack like stack_: the children's ids in reverse order
            const std::size_t first = ids.size();
            tree->split(id, box, o.children, o.split_dim, problem_.exclude, ids);
            std::reverse(ids.begin() + static_cast<std::ptrdiff_t>(first), ids.end());
          }
          for (auto it = o.children.rbegin(); it != o.children.rend(); ++it) push_child(*it);
          break;
        case BoxVerdict::undecided: undecided = true; break;
      }
      if (point_refuted) break;
    }
    if (!point_refuted && !undecided) {
      // Every box discarded: these parameters leave the region empty, nothing was proved.
      out.cls = any_proved ? PaveClass::certified : PaveClass::vacuous;
      out.tree = std::move(tree);
      return out;
    }
    if (widest) {  // mixed or undecided: a narrower parameter box may decide
      out.split = true;
      out.split_side = *widest;
      return out;
    }
    if (point_refuted) {
      out.cls = PaveClass::refuted;
      out.witness = *outcome_.witness;
    }
    return out;
  }

 private:
  const ItoProblem& problem_;
  const PaveOptions& options_;
  BoxProcessor processor_;
  Box base_;
  std::vector<Box> stack_;  // slots [0, top) of run() are the pending boxes, the rest spare storage
  Box box_;                 // the box being decided
  std::vector<SideRole> roles_;
  BoxOutcome outcome_;
  std::optional<Witness> whole_witness_;  // refute_for_all's witness (storage reused)
};

}  // namespace

PaveResult pave_parameters(const ItoProblem& problem, const CompiledCondition& condition,
                           const PaveOptions& options) {
  using Clock = std::chrono::steady_clock;
  const auto start = Clock::now();
  auto last_report = start;
  if (options.paved.empty()) throw std::invalid_argument("no parameters to pave");
  const Box full = initial_box(problem);
  Box paved_root;
  for (std::size_t v : options.paved) {
    if (v >= full.size()) throw std::invalid_argument("paved variable index out of range");
    paved_root.push_back(full[v]);
  }
  const double total_volume = box_volume(paved_root);

  distributed::DistributedWaveExecutor executor(options.distributed, options.threads, 16, 4, 1, 1, "pave");
  const RegionContractor contractor = RegionContractor::for_problem(condition.region.get(), problem);
  tbb::enumerable_thread_specific<InnerSolver> solvers([&] { return InnerSolver(problem, condition, options, contractor); });
  auto decide = [](InnerSolver& s, const Box& b) { return s.run(b); };

  PaveResult result;
  if (executor.is_worker()) {
    executor.serve<InnerSolver, InnerOutcome>(solvers, decide);
    return result;
  }
  std::vector<Box> wave{paved_root};
  std::vector<InnerOutcome> outcomes;
  // Certificate recording: the tree node of each paver box of the wave (empty when not recording).
  CertificateTree* tree = options.tree;
  std::vector<CertificateTree::NodeId> ids, next_ids;
  if (tree) ids.push_back(tree->start(full));
  auto full_box = [&](const Box& paved_box) {
    Box b = full;
    for (std::size_t k = 0; k < options.paved.size(); ++k) b[options.paved[k]] = paved_box[k];
    return b;
  };
  std::size_t processed = 0;
  // A paver box in a wave and in the results, plus its inner search's stack (one per thread).
  const std::size_t box_bytes = bytes_per_box(paved_root.size()) + sizeof(PavedBox);
  while (!wave.empty()) {
    const std::size_t budget = options.max_paver_boxes > processed ? options.max_paver_boxes - processed : 0;
    std::vector<Box> over = split_off_over_budget(wave, budget);
    executor.run(wave, outcomes, solvers, decide);
    throw_if_interrupted();
    processed += wave.size();
    std::vector<Box> next;
    next.reserve(2 * wave.size());
    next_ids.clear();
    for (std::size_t i = 0; i < wave.size(); ++i) {
      InnerOutcome& o = outcomes[i];
      const bool memory_left = options.max_memory == 0 ||
                               wave.size() + next.size() + result.boxes.size() + 2 <= options.max_memory / box_bytes;
      if (!memory_left && o.split) {
        result.memory_exhausted = true;
        o.split = false;
        o.cls = PaveClass::undecided;
        o.witness.reset();
      }
      if (o.split) {
        const Box parent = tree ? full_box(wave[i]) : Box{};
        Box hi = split_off_upper_half(wave[i], o.split_side);  // wave[i] is the lower half now
        if (tree) {
          const auto [a, b] = tree->split(ids[i], parent, full_box(wave[i]), options.paved[o.split_side], problem.exclude);
          next_ids.push_back(a);
          next_ids.push_back(b);
        }
        next.push_back(std::move(wave[i]));
        next.push_back(std::move(hi));
        continue;
      }
      PavedBox pb;
      pb.box = std::move(wave[i]);  // a leaf: the wave's box is not used again
      pb.cls = o.cls;
      pb.margin = o.margin;
      pb.witness = std::move(o.witness);
      pb.witness_for_whole_box = o.whole;
      if (tree) {
        if (o.tree && (o.cls == PaveClass::certified || o.cls == PaveClass::vacuous)) tree->graft(ids[i], *o.tree);
        else if (o.cls == PaveClass::refuted && pb.witness)
          tree->leaf(ids[i], o.whole ? LeafVerdict::refuted_whole : LeafVerdict::refuted,
                     o.whole ? LeafMethod::whole_box : LeafMethod::none, pb.witness->point);
        else tree->leaf(ids[i], LeafVerdict::undecided, LeafMethod::budget);
      }
      result.boxes.push_back(std::move(pb));
    }
    for (Box& b : over) {
      PavedBox pb;
      pb.box = std::move(b);
      result.boxes.push_back(std::move(pb));
    }
    wave = std::move(next);
    std::swap(ids, next_ids);
    const auto now = Clock::now();
    if (!options.quiet && now - start > std::chrono::seconds(1) && now - last_report > std::chrono::milliseconds(500)) {
      std::cerr << "pave: " << processed << " parameter boxes processed, " << wave.size() << " pending\n";
      last_report = now;
    }
  }
  executor.finish(options.quiet);
  for (const PavedBox& b : result.boxes) {
    const double v = total_volume > 0 ? box_volume(b.box) / total_volume : 0.0;
    switch (b.cls) {
      case PaveClass::certified: ++result.certified; result.volume_certified += v; break;
      case PaveClass::refuted: ++result.refuted; result.volume_refuted += v; break;
      case PaveClass::undecided: ++result.undecided; result.volume_undecided += v; break;
      case PaveClass::vacuous: ++result.vacuous; result.volume_vacuous += v; break;
    }
  }
  result.seconds = std::chrono::duration<double>(Clock::now() - start).count();
  return result;
}

}  // namespace sliver::verify
