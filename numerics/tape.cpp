#include "numerics/tape.hpp"

#include <atomic>
#include <stdexcept>
#include <string>

#include "numerics/decimal.hpp"
#include "numerics/expression_internal.hpp"
#include "numerics/rounding.hpp"
#include "numerics/tape_evaluate.hpp"

namespace sliver::expr {

void ScalarTraits<Interval>::check_context() {
  if (!rounding_is_upward()) throw std::logic_error("Interval tape evaluation outside an UpwardRounding scope");
}

void ScalarTraits<Affine>::check_context() {
  if (!rounding_is_upward()) throw std::logic_error("Affine tape evaluation outside an UpwardRounding scope");
}

namespace {
std::atomic<std::uint64_t> next_tape_id{1};
}

Tape Tape::compile(const std::vector<Expr>& outputs, int num_variables) {
  if (num_variables < 0) throw ExpressionError("tape: number of variables must be >= 0");
  Tape t;
  t.id_ = next_tape_id.fetch_add(1, std::memory_order_relaxed);
  t.num_variables_ = num_variables;
  // Scratch reused between calls on this thread: compiling allocates only the tape itself.
  thread_local std::vector<const detail::Node*> order;
  thread_local detail::NodeIndex position;  // node -> index in order
  thread_local std::vector<std::uint32_t> slot, last_use, free_slots;
  detail::topological_order(outputs, order, position);
  const std::size_t n = order.size();
  slot.assign(n, 0);

  enum Kind : std::uint8_t { kConstant, kVariable, kPrologue, kBody };
  auto kind = [](const detail::Node* node) {
    if (node->op == Op::constant) return kConstant;
    if (node->op == Op::variable) return kVariable;
    return node->variable_mask == 0 ? kPrologue : kBody;
  };
  std::size_t num_constants = 0, num_prologue = 0, num_body = 0;
  for (const detail::Node* node : order) {
    switch (kind(node)) {
      case kConstant: ++num_constants; break;
      case kVariable:
        if (node->immediate >= num_variables)
          throw ExpressionError("variable '" + node->name + "' has index " + std::to_string(node->immediate) +
                                " but the tape has " + std::to_string(num_variables) + " variables");
        break;
      case kPrologue: ++num_prologue; break;
      case kBody: ++num_body; break;
    }
  }
  t.constants_.reserve(num_constants);
  t.prologue_.reserve(num_prologue);
  t.body_.reserve(num_body);
  t.input_base_ = static_cast<std::uint32_t>(num_constants);
  std::uint32_t next = t.input_base_ + static_cast<std::uint32_t>(num_variables);

  auto operand = [&](const detail::Node* node, int i) { return *position.find(node->args[i].node()); };
  auto make_instruction = [&](const detail::Node* node, std::uint32_t result) {
    Instruction in{node->op, node->op == Op::pow_int ? node->immediate : 0, result, {0, 0, 0}};
    for (int i = 0; i < node->num_args; ++i) in.args[i] = slot[operand(node, i)];
    return in;
  };

  // Leaves and constant subexpressions get permanent slots.
  for (std::size_t p = 0; p < n; ++p) {
    const detail::Node* node = order[p];
    switch (kind(node)) {
      case kConstant:
        slot[p] = static_cast<std::uint32_t>(t.constants_.size());
        t.constants_.push_back(node->constant);
        break;
      case kVariable: slot[p] = t.input_base_ + static_cast<std::uint32_t>(node->immediate); break;
      case kPrologue:
        slot[p] = next++;
        t.prologue_.push_back(make_instruction(node, slot[p]));
        break;
      case kBody: break;
    }
  }

  // Body: a temporary slot is reused after the last instruction reading it; outputs stay live.
  constexpr std::uint32_t kForever = 0xffffffffu;
  last_use.assign(n, 0);
  for (std::size_t p = 0; p < n; ++p) {
    const detail::Node* node = order[p];
    if (kind(node) != kBody) continue;
    for (int i = 0; i < node->num_args; ++i) last_use[operand(node, i)] = static_cast<std::uint32_t>(p);
  }
  for (const Expr& o : outputs) last_use[*position.find(o.node())] = kForever;
  free_slots.clear();
  for (std::size_t p = 0; p < n; ++p) {
    const detail::Node* node = order[p];
    if (kind(node) != kBody) continue;
    std::uint32_t r;
    if (!free_slots.empty()) {
      r = free_slots.back();
      free_slots.pop_back();
    } else {
      r = next++;
    }
    t.body_.push_back(make_instruction(node, r));
    slot[p] = r;
    // Operands read for the last time here free their slots, after the result slot was taken:
    // a result never overwrites one of its own operands.
    for (int i = 0; i < node->num_args; ++i) {
      const std::uint32_t q = operand(node, i);
      if (kind(order[q]) == kBody && last_use[q] == p) {
        free_slots.push_back(slot[q]);
        last_use[q] = kForever - 1;  // freed once even if read twice (x*y with x == y is sqr)
      }
    }
  }
  t.num_slots_ = next;
  t.output_slots_.reserve(outputs.size());
  for (const Expr& o : outputs) t.output_slots_.push_back(slot[*position.find(o.node())]);
  return t;
}

std::string Tape::listing() const {
  std::string s;
  for (std::size_t i = 0; i < constants_.size(); ++i) s += "s" + std::to_string(i) + " = " + constants_[i].text + "\n";
  for (int i = 0; i < num_variables_; ++i) s += "s" + std::to_string(input_base_ + static_cast<std::uint32_t>(i)) + " = input " + std::to_string(i) + "\n";
  auto list = [&](const std::vector<Instruction>& code, const char* tag) {
    for (const Instruction& in : code) {
      s += tag;
      s += "s" + std::to_string(in.result) + " = " + op_name(in.op);
      for (int i = 0; i < op_arity(in.op); ++i) s += " s" + std::to_string(in.args[i]);
      if (in.op == Op::pow_int) s += " " + std::to_string(in.immediate);
      s += "\n";
    }
  };
  list(prologue_, "(once) ");
  list(body_, "");
  for (std::size_t j = 0; j < output_slots_.size(); ++j) s += "output " + std::to_string(j) + " = s" + std::to_string(output_slots_[j]) + "\n";
  return s;
}

Interval evaluate_interval(const Tape& tape, const std::vector<Interval>& box) {
  if (tape.num_outputs() != 1)
    throw std::invalid_argument("evaluate_interval: the tape has " + std::to_string(tape.num_outputs()) + " outputs, not 1");
  return evaluate_intervals(tape, box)[0];
}

std::vector<Interval> evaluate_intervals(const Tape& tape, const std::vector<Interval>& box) {
  UpwardRounding up;
  return tape.evaluate<Interval>(box);
}

#define SLIVER_TAPE_INSTANTIATE(T)                                                   \
  template void Tape::evaluate<T>(const T* inputs, T* outputs, Workspace<T>& ws) const; \
  template std::vector<T> Tape::evaluate<T>(const std::vector<T>& inputs) const;

SLIVER_TAPE_INSTANTIATE(double)
SLIVER_TAPE_INSTANTIATE(Interval)
SLIVER_TAPE_INSTANTIATE(Affine)
SLIVER_TAPE_INSTANTIATE(MpfrFloat)

#undef SLIVER_TAPE_INSTANTIATE

}  // namespace sliver::expr
