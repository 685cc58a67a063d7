// CertificateTree: the box tree of a branch-and-bound run or a paving, recorded for a replayable
// certificate (verify/certificate_json writes it, `sliver check` replays it).
//
// Every node is a box of the full variable space (states, then parameters). The root is the initial
// box; an internal node is split along one side into a lower and an upper child that share the cut;
// a leaf carries a verdict, the method that decided it and, for refuted leaves, the witness point.
// The split point is not stored when it follows one of the rules of SplitKind (it is re-derived from
// the parent box), so a node costs two bytes and a leaf one (before compression).
// Recording is opt-in (a pointer in the options of the B&B and the paver, null by default) and done
// in the serial part of the search, in box order: the tree does not depend on the thread count.
#pragma once

#include <cstdint>
#include <map>
#include <utility>
#include <vector>

#include "verify/box.hpp"
#include "verify/ito_problem.hpp"

namespace sliver::verify {

// Leaf verdicts (the numbers are part of the certificate format, docs/verify.md).
enum class LeafVerdict : std::uint8_t {
  proved = 0,         // F < 0 at every point of the leaf that lies in the region
  refuted = 1,        // the witness point (in the region) has F >= 0
  excluded = 2,       // the leaf's states lie in the closed exclude box
  constraint = 3,     // some constraint h_k > 0 on the whole leaf: no point of the region
  undecided = 4,      // no claim
  refuted_whole = 5,  // pave: F >= 0 at the witness for every value of the paved sides of the leaf
};

// How the verdict was reached (informative: the checker uses its own enclosures).
enum class LeafMethod : std::uint8_t {
  none = 0,
  interval = 1,        // natural extension intersected with the mean-value form and monotone faces
  affine = 2,          // affine arithmetic
  witness_center = 3,  // witness at the box midpoint
  witness_vertex = 4,  // witness at the vertex where the linearisation is largest
  exclude_box = 5,
  constraint = 6,
  min_width = 7,       // undecided: nothing left to split
  budget = 8,          // undecided: box, memory or inner budget ran out, or a witness ended the run
  whole_box = 9,       // pave: witness valid for the whole paved box
};

// Split rules (numbers are part of the format): where the cut lies in side [l, u] of the parent.
enum class SplitKind : std::uint8_t {
  midpoint_up = 0,       // l*0.5 + u*0.5 rounded upward
  midpoint_nearest = 1,  // l*0.5 + u*0.5 rounded to nearest
  exclude_lower = 2,     // the lower bound of the exclude box's interior
  exclude_upper = 3,     // its upper bound
  explicit_point = 4,    // a stored double
};

class CertificateTree {
 public:
  using NodeId = std::uint32_t;

  // Starts a tree whose root is `root` (a tree holds one root).
  NodeId start(const Box& root);
  // Records that `parent` (box `box`) was split along `dim` with `lower` as its lower child; returns
  // the ids of the lower and the upper child. The split rule is inferred from the cut.
  std::pair<NodeId, NodeId> split(NodeId parent, const Box& box, const Box& lower, std::size_t dim,
                                  const std::vector<ExcludeRange>& exclude);
  // The same for `children` (two or more, in order along `dim`, covering box): a chain of two-way
  // splits, each cutting the rest at the next child's upper bound. Appends one id per child to ids.
  void split(NodeId parent, const Box& box, const std::vector<Box>& children, std::size_t dim,
             const std::vector<ExcludeRange>& exclude, std::vector<NodeId>& ids);
  void leaf(NodeId node, LeafVerdict verdict, LeafMethod method);
  void leaf(NodeId node, LeafVerdict verdict, LeafMethod method, std::vector<double> witness);
  // Replaces leaf-to-be `node` by a copy of `sub` (whose root box is node's box).
  void graft(NodeId node, const CertificateTree& sub);

  const Box& root() const { return root_; }
  std::size_t num_nodes() const { return nodes_.size(); }

  // Preorder serialisation (lower child first): an internal node is two bytes, kind then side; a leaf
  // one byte, 0x80 | verdict << 4 | method. Nodes never decided are written as undecided leaves.
  struct Serialized {
    std::vector<std::uint8_t> bytes;
    std::vector<double> split_points;                        // explicit cuts, in preorder
    std::vector<std::pair<std::size_t, std::vector<double>>> witnesses;  // (leaf index, point)
    std::size_t leaves = 0;
    std::vector<std::size_t> verdict_counts = std::vector<std::size_t>(6, 0);
  };
  Serialized serialize() const;

 private:
  struct Node {
    NodeId lower = 0;  // 0: no children (the root is never a child)
    std::uint8_t kind = 0, dim = 0;
    bool decided = false;
    std::uint8_t verdict = static_cast<std::uint8_t>(LeafVerdict::undecided), method = 0;
  };
  std::vector<Node> nodes_;
  std::map<NodeId, double> points_;
  std::map<NodeId, std::vector<double>> witnesses_;
  Box root_;
};

}  // namespace sliver::verify
