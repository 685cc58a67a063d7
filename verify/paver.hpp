// pave_parameters: splits the box of some parameters (gains, or uncertain ranges to size) into
//   certified  boxes: the condition is proved for every state of the region and every value of the
//              other parameters, for every parameter value in the box;
//   refuted    boxes: a witness shows the condition fails there (for every value of the box at once
//              when `witness_for_whole_box`, otherwise at one point of it);
//   undecided  boxes: neither, down to the tolerance (or the box or memory budget ran out);
//   vacuous    boxes: every state box was discarded (the constraints leave the region empty for
//              these parameters): nothing is proved there, they are not certified.
// The union of certified boxes is a guaranteed-stable inner approximation (for this V).
// For each paver box a depth-first B&B runs over states x other parameters; when the best side to
// split is a paved parameter, the paver splits the parameter box instead. Paver boxes are processed in
// breadth-first waves in parallel, results gathered in order: deterministic for any thread count.
#pragma once

#include <optional>
#include <vector>

#include "verify/branch_and_bound.hpp"

namespace sliver::verify {

struct PaveOptions {
  std::vector<std::size_t> paved;          // variable indices (states first, then parameters) to pave
  double tolerance = 1e-2;                 // paved sides at most this wide are not split
  double min_width = 1e-3;                 // state / other-parameter sides at most this wide are not split
  std::size_t max_inner_boxes = 4'000;     // per paver box; beyond it the paver box is undecided
  std::size_t max_paver_boxes = 200'000;   // total paver boxes; the rest stay undecided
  EnclosureOptions enclosure;
  int threads = 0;                         // 0: all cores
  bool quiet = false;
  std::size_t max_memory = default_memory_budget();  // bytes for queued and finished paver boxes; 0: no limit
  // When set, the paver tree and the state trees of the certified and vacuous paver boxes are recorded
  // there as one tree over all variables (verify/certificate_tree); null: no recording.
  CertificateTree* tree = nullptr;
  // Under an MPI launcher, spread each wave of paver boxes over the ranks (verify/distributed_wave.hpp);
  // rank 0 gets the result, the other ranks an empty one. No effect in a plain process.
  bool distributed = false;
};

enum class PaveClass { certified, refuted, undecided, vacuous };
std::string to_string(PaveClass c);

struct PavedBox {
  Box box;  // the paved variables only, in PaveOptions::paved order
  PaveClass cls = PaveClass::undecided;
  double margin = -kInf;            // certified: max sup F over its proved state boxes
  std::optional<Witness> witness;   // refuted: all variables
  bool witness_for_whole_box = false;
};

struct PaveResult {
  std::vector<PavedBox> boxes;
  std::size_t certified = 0, refuted = 0, undecided = 0, vacuous = 0;
  double volume_certified = 0, volume_refuted = 0, volume_undecided = 0, volume_vacuous = 0;  // fractions of the paved box
  bool memory_exhausted = false;  // some boxes were left undecided because max_memory was reached
  double seconds = 0;
};

PaveResult pave_parameters(const ItoProblem& problem, const CompiledCondition& condition,
                           const PaveOptions& options);

}  // namespace sliver::verify
