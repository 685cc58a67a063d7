#include "verify/certificate_tree.hpp"

#include <algorithm>
#include <cfenv>
#include <stdexcept>

namespace sliver::verify {

namespace {

// The split rule's cut in the given rounding mode, whatever mode the caller is in.
double rule_midpoint(double l, double u, int mode) {
  const int saved = std::fegetround();
  std::fesetround(mode);
  volatile double a = l * 0.5, b = u * 0.5;
  volatile double m = a + b;
  std::fesetround(saved);
  return std::clamp(static_cast<double>(m), l, u);
}

}  // namespace

CertificateTree::NodeId CertificateTree::start(const Box& root) {
  nodes_.assign(1, Node{});
  points_.clear();
  witnesses_.clear();
  root_ = root;
  return 0;
}

std::pair<CertificateTree::NodeId, CertificateTree::NodeId> CertificateTree::split(
    NodeId parent, const Box& box, const Box& lower, std::size_t dim, const std::vector<ExcludeRange>& exclude) {
  if (dim > 255) throw std::invalid_argument("certificate: more than 256 variables");
  const double l = box[dim].lower(), u = box[dim].upper(), cut = lower[dim].upper();
  SplitKind kind = SplitKind::explicit_point;
  if (cut == rule_midpoint(l, u, FE_UPWARD)) kind = SplitKind::midpoint_up;
  else if (cut == rule_midpoint(l, u, FE_TONEAREST)) kind = SplitKind::midpoint_nearest;
  else if (dim < exclude.size() && cut == exclude[dim].interior.lower()) kind = SplitKind::exclude_lower;
  else if (dim < exclude.size() && cut == exclude[dim].interior.upper()) kind = SplitKind::exclude_upper;
  const NodeId first = static_cast<NodeId>(nodes_.size());
  nodes_.resize(nodes_.size() + 2);
  Node& p = nodes_[parent];
  p.lower = first;
  p.kind = static_cast<std::uint8_t>(kind);
  p.dim = static_cast<std::uint8_t>(dim);
  p.decided = true;
  if (kind == SplitKind::explicit_point) points_[parent] = cut;
  return {first, first + 1};
}

void CertificateTree::split(NodeId parent, const Box& box, const std::vector<Box>& children, std::size_t dim,
                            const std::vector<ExcludeRange>& exclude, std::vector<NodeId>& ids) {
  Box rest = box;
  NodeId node = parent;
  for (std::size_t k = 0; k + 1 < children.size(); ++k) {
    const auto [lower, upper] = split(node, rest, children[k], dim, exclude);
    ids.push_back(lower);
    rest[dim] = Interval(children[k][dim].upper(), box[dim].upper(), true);
    node = upper;
  }
  ids.push_back(node);
}

void CertificateTree::leaf(NodeId node, LeafVerdict verdict, LeafMethod method) {
  Node& n = nodes_[node];
  n.decided = true;
  n.verdict = static_cast<std::uint8_t>(verdict);
  n.method = static_cast<std::uint8_t>(method);
}

void CertificateTree::leaf(NodeId node, LeafVerdict verdict, LeafMethod method, std::vector<double> witness) {
  leaf(node, verdict, method);
  witnesses_[node] = std::move(witness);
}

void CertificateTree::graft(NodeId node, const CertificateTree& sub) {
  // Sub's node k becomes node `node` for k = 0, else offset + k - 1.
  const NodeId offset = static_cast<NodeId>(nodes_.size());
  auto map = [&](NodeId k) { return k == 0 ? node : offset + k - 1; };
  nodes_.resize(nodes_.size() + sub.nodes_.size() - 1);
  for (NodeId k = 0; k < sub.nodes_.size(); ++k) {
    Node n = sub.nodes_[k];
    if (n.lower != 0) {
      // Children are allocated in pairs: the upper child is lower + 1 in both numberings.
      n.lower = map(n.lower);
    }
    nodes_[map(k)] = n;
  }
  for (const auto& [k, v] : sub.points_) points_[map(k)] = v;
  for (const auto& [k, w] : sub.witnesses_) witnesses_[map(k)] = w;
}

CertificateTree::Serialized CertificateTree::serialize() const {
  Serialized s;
  if (nodes_.empty()) return s;
  std::vector<NodeId> stack{0};
  while (!stack.empty()) {
    const NodeId id = stack.back();
    stack.pop_back();
    const Node& n = nodes_[id];
    if (n.lower != 0) {
      s.bytes.push_back(n.kind);
      s.bytes.push_back(n.dim);
      if (n.kind == static_cast<std::uint8_t>(SplitKind::explicit_point)) s.split_points.push_back(points_.at(id));
      stack.push_back(n.lower + 1);
      stack.push_back(n.lower);
      continue;
    }
    const std::uint8_t verdict = n.decided ? n.verdict : static_cast<std::uint8_t>(LeafVerdict::undecided);
    const std::uint8_t method = n.decided ? n.method : static_cast<std::uint8_t>(LeafMethod::budget);
    s.bytes.push_back(static_cast<std::uint8_t>(0x80 | (verdict << 4) | method));
    if (auto it = witnesses_.find(id); it != witnesses_.end()) s.witnesses.emplace_back(s.leaves, it->second);
    ++s.verdict_counts[verdict];
    ++s.leaves;
  }
  return s;
}

}  // namespace sliver::verify
