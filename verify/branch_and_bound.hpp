// certify_ito_condition: branch-and-bound proof of F < 0 over the region of an ItoProblem.
//
// Every box of the state x parameter box is either proved (sup F < 0 on it), discarded (provably
// outside the region: inside the exclude box, or violating a constraint), refuted (a point of the
// region where F >= 0 holds rigorously: the witness), or undecided (no side wider than min_width is
// left to split, or the box or memory budget ran out). The answer:
//   proved   every box proved or discarded, at least one proved: F < 0 on the whole region;
//   vacuous  every box discarded: the region is empty, there is nothing to prove;
//   refuted  a witness exists (the first one found, in a deterministic order);
//   unknown  undecided boxes remain and no witness was found.
// When the decrease is proved, V's positive definiteness is checked too (verify/positive_definite):
// `lyapunov` is true only when both hold. A SIGINT/SIGTERM (numerics/interrupt) throws Interrupted.
// Boxes are processed in breadth-first waves, each wave in parallel (oneTBB) with results gathered in
// box order, so the status, the counts and the witness do not depend on the number of threads.
#pragma once

#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "verify/box.hpp"
#include "verify/box_enclosure.hpp"
#include "verify/certificate_tree.hpp"
#include "verify/ito_problem.hpp"
#include "verify/memory_budget.hpp"
#include "verify/region_contractor.hpp"

namespace sliver::verify {

enum class CertificateStatus { proved, refuted, unknown, vacuous };
std::string to_string(CertificateStatus status);

struct CertifyOptions {
  double min_width = 1e-3;             // sides narrower than this are not split
  std::size_t max_boxes = 2'000'000;   // budget of processed boxes; the rest stay undecided
  EnclosureOptions enclosure;          // which enclosures intersect the natural extension
  int threads = 0;                     // 0: all cores
  bool quiet = false;                  // no progress lines on stderr
  // Bytes the queued boxes may take (estimate: bytes_per_box); the rest stay undecided. 0: no limit.
  std::size_t max_memory = default_memory_budget();
  bool prove_positive_definite = true;          // check V > 0 (sets CertifyResult::lyapunov)
  std::size_t positive_definite_boxes = 200'000;  // box budget of that check
  // When set, every box's outcome is recorded there (verify/certificate_tree); null: no recording.
  CertificateTree* tree = nullptr;
  // Forward-backward contraction of the region; shrink is lowered to decide while a tree is recorded.
  RegionContraction contraction = RegionContraction::shrink;
  // Under an MPI launcher, spread each wave over the ranks (verify/distributed_wave.hpp); rank 0 gets
  // the result, the other ranks an empty one. No effect in a plain process.
  bool distributed = false;
};

struct Witness {
  std::vector<double> point;  // one value per variable (states, then parameters)
  double value_lower = 0;     // rigorous lower bound of F there (>= 0)
};

struct BoxCounts {
  std::size_t proved = 0, refuted = 0, undecided = 0, discarded = 0;
};

struct CertifyResult {
  CertificateStatus status = CertificateStatus::unknown;
  BoxCounts boxes;
  double volume_proved = 0;     // fraction of the total box volume
  double volume_undecided = 0;  // fraction of the total box volume
  double margin = -kInf;        // max of sup F over the proved boxes (< 0); -inf if none
  std::optional<Witness> witness;
  // Proved and V positive definite (proved in interval arithmetic): a Lyapunov certificate. False
  // otherwise; lyapunov_note then says why (empty when the decrease itself was not proved).
  bool lyapunov = false;
  std::string lyapunov_note;
  // Why boxes were left undecided without reaching min_width: "", "boxes" or "memory".
  std::string budget_exhausted;
  double seconds = 0;
};

// The initial box (states then parameters, outer bounds), as proofs cover it.
Box initial_box(const ItoProblem& problem);

CertifyResult certify_ito_condition(const ItoProblem& problem, const CompiledCondition& condition,
                                    const CertifyOptions& options);

// ---- pieces shared with the paver -----------------------------------------------------------------

// split_frozen: the best side to split belongs to a frozen variable (the paver splits it instead).
enum class BoxVerdict { proved, refuted, discarded, split, split_frozen, undecided };

// Per-variable role in process(): free (split by the B&B), frozen (report split_frozen when it is
// the best side to split), fixed (never split).
enum class SideRole : unsigned char { free, frozen, fixed };

struct BoxOutcome {
  BoxVerdict verdict = BoxVerdict::undecided;
  double sup = kInf;                 // sup F on the box (proved boxes)
  // Refuted boxes. A reused outcome keeps the witness's storage between boxes, so for the other
  // verdicts it is unspecified (as children are for verdicts other than split).
  std::optional<Witness> witness;
  std::size_t split_dim = 0;         // split boxes
  // Split boxes, in order along split_dim: two, or three where the box is cut at both bounds of the
  // exclude box at once (unspecified for other verdicts).
  std::vector<Box> children;
  LeafMethod method = LeafMethod::none;  // what decided the box (for certificates)
};

// Decides one box: region test, enclosure, witness test at the midpoint, split choice.
// `roles` gives each variable's SideRole (empty: all free).
class BoxProcessor {
 public:
  BoxProcessor(const ItoProblem& problem, const CompiledCondition& condition, EnclosureOptions options,
               double min_width, RegionContraction contraction = RegionContraction::shrink);
  // The same with a copy of `contractor` (made for `problem`), sharing its compiled constraints.
  BoxProcessor(const ItoProblem& problem, const CompiledCondition& condition, EnclosureOptions options,
               double min_width, RegionContraction contraction, const RegionContractor& contractor);
  BoxOutcome process(const Box& box, const std::vector<SideRole>& roles = {});
  // The same into `out`, whose vectors are reused: a caller that keeps one outcome (and copies the
  // children out) allocates nothing per box. out.children is only meaningful for split verdicts.
  void process(const Box& box, const std::vector<SideRole>& roles, BoxOutcome& out);
  // A witness valid for every value of the non-free variables at once: F's lower bound >= 0 at the
  // midpoint of the free variables with the others kept as whole intervals. The witness point holds
  // the midpoints of the non-free sides.
  std::optional<Witness> refute_for_all(const Box& box, const std::vector<SideRole>& roles);
  // The same into `found` (its storage reused): true when refuted; `found` is unchanged otherwise.
  bool refute_for_all(const Box& box, const std::vector<SideRole>& roles, std::optional<Witness>& found);
  BoxEvaluator& evaluator() { return evaluator_; }

 private:
  bool inside_exclude(const Box& box) const;
  bool overlaps_exclude_interior(const Box& box) const;
  bool violates_constraint(const Box& box);
  // Rigorous check of a witness candidate: builds the evaluation box (the point, pulled into the inner
  // ranges; thin decimal ranges kept as their enclosure), checks the region and F >= 0 on it. True:
  // the witness is written into `found` (its storage reused); `found` is unchanged otherwise.
  // value_at_point, when given, is F's natural enclosure on the point box of `point`, which the
  // caller has evaluated already: it stands for the evaluation where the evaluation box is that box.
  bool check_witness(const std::vector<double>& point, const Box& keep, const std::vector<SideRole>& roles,
                     std::optional<Witness>& found, const Interval* value_at_point = nullptr);
  std::optional<std::size_t> exclude_split(const Box& box, double& at) const;
  std::optional<std::size_t> choose_split(const Box& box, const BoxEnclosure& e,
                                          const std::vector<SideRole>& roles) const;

  const ItoProblem& problem_;
  const CompiledCondition& condition_;
  BoxEvaluator evaluator_;
  double min_width_;
  RegionContractor contractor_;
  RegionContraction contraction_;
  Box contracted_;                 // the contracted box of process() (reused)
  Box witness_box_;               // check_witness's evaluation box (reused)
  std::vector<double> candidate_;  // witness candidates: midpoint, vertex (reused)
  std::vector<double> midpoint_;   // refute_for_all's point (reused)
};

}  // namespace sliver::verify
