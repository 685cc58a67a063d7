// Internals shared by expression.cpp (nodes, builders) and expression_parser.cpp (text, literals).
// Not a public interface.
#pragma once

#include <cstdint>
#include <utility>
#include <vector>
#include <string>
#include <string_view>

#include "numerics/expression.hpp"

namespace sliver::expr::detail {

// A non-owning reference to a callable returning ConstantInfo (std::function would allocate for
// lambdas capturing more than two references).
class InfoMaker {
 public:
  template <class F>
  InfoMaker(const F& f) : object_(&f), call_([](const void* o) { return (*static_cast<const F*>(o))(); }) {}
  ConstantInfo operator()() const { return call_(object_); }

 private:
  const void* object_;
  ConstantInfo (*call_)(const void*);
};

// The interned constant whose canonical text is `text`; make_info() is called only when the constant
// does not exist yet (its enclosure may need MPFR) and must return info with info.text == text.
Expr intern_constant(std::string_view text, InfoMaker make_info);

// Map from node to a small integer, open addressing, reused between calls (no allocation once warm).
class NodeIndex {
 public:
  // Empties the map (cost proportional to the entries used since the last clear).
  void clear();
  // The value of `node`, or nullptr.
  std::uint32_t* find(const Node* node);
  // Inserts (node, value) if absent; returns the stored value and whether it was inserted.
  std::pair<std::uint32_t*, bool> insert(const Node* node, std::uint32_t value);
  std::size_t size() const { return used_.size(); }

 private:
  std::size_t bucket(const Node* node) const;
  void grow();
  std::vector<std::pair<const Node*, std::uint32_t>> table_;
  std::vector<std::uint32_t> used_;  // occupied buckets
};

// Every node reachable from roots, children first; index maps each to its position in `order`.
void topological_order(const std::vector<Expr>& roots, std::vector<const Node*>& order, NodeIndex& index);

// The constant 0 (shared).
const Expr& zero_constant();
// Integer constant (|value| <= 2^53 required by the caller).
Expr integer_constant(std::int64_t value);
// -c for a constant node c (exact).
Expr negated_constant(const Expr& c);

// Length of the number literal starting at text[pos] (decimal or hex float, no sign), or 0 if the
// text there is not a well-formed literal; `problem` then says why.
std::size_t scan_number(std::string_view text, std::size_t pos, std::string* problem);
// The constant written by a literal (already scanned: no sign, well formed), negated if asked.
Expr literal_constant(std::string_view literal, bool negative);

constexpr std::int64_t kMaxExactInteger = std::int64_t{1} << 53;

}  // namespace sliver::expr::detail
