#include "verify/domain_guards.hpp"

namespace sliver::verify {

DomainGuards collect_domain_guards(const expr::Expr& f, int num_variables) {
  DomainGuards guards;
  std::vector<expr::Expr> outputs;
  for (const expr::detail::Node* node : expr::topological_order({f})) {
    switch (node->op) {
      case expr::Op::sqrt:
        guards.kinds.push_back(GuardKind::nonnegative);
        outputs.push_back(node->args[0]);
        break;
      case expr::Op::log:
        guards.kinds.push_back(GuardKind::positive);
        outputs.push_back(node->args[0]);
        break;
      case expr::Op::div:
        guards.kinds.push_back(GuardKind::nonzero);
        outputs.push_back(node->args[1]);
        break;
      case expr::Op::pow_int:
        if (node->immediate < 0) {
          guards.kinds.push_back(GuardKind::nonzero);
          outputs.push_back(node->args[0]);
        }
        break;
      case expr::Op::abs_pow: {
        // |u|^a is +inf at u = 0 for a < 0 and is defined everywhere for a > 0; a = 0 is 1.
        const Interval a = expr::constant_enclosure(node->args[1]);
        if (!(a.lower() >= 0)) {
          guards.kinds.push_back(GuardKind::nonzero);
          outputs.push_back(node->args[0]);
        }
        break;
      }
      case expr::Op::pow:
        guards.kinds.push_back(GuardKind::power_base);
        outputs.push_back(node->args[0]);
        outputs.push_back(node->args[1]);
        break;
      case expr::Op::tan:
        guards.kinds.push_back(GuardKind::bounded);
        outputs.push_back(expr::tan(node->args[0]));
        break;
      default: break;
    }
  }
  if (!outputs.empty()) guards.arguments = expr::Tape::compile(outputs, num_variables);
  return guards;
}

bool domain_holds(const DomainGuards& guards, const Box& box, std::vector<Interval>& values,
                  expr::Workspace<Interval>& workspace) {
  if (guards.empty()) return true;
  values.resize(static_cast<std::size_t>(guards.arguments.num_outputs()));
  guards.arguments.evaluate(box.data(), values.data(), workspace);
  std::size_t k = 0;
  for (GuardKind kind : guards.kinds) {
    const Interval& u = values[k++];
    if (is_empty(u)) return false;
    switch (kind) {
      case GuardKind::nonnegative:
        if (!(u.lower() >= 0)) return false;
        break;
      case GuardKind::positive:
        if (!(u.lower() > 0)) return false;
        break;
      case GuardKind::nonzero:
        if (zero_in(u)) return false;
        break;
      case GuardKind::power_base: {
        const Interval& y = values[k++];
        if (is_empty(y)) return false;
        if (!(u.lower() > 0 || (u.lower() >= 0 && y.lower() > 0))) return false;
        break;
      }
      case GuardKind::bounded:
        if (!is_bounded(u)) return false;
        break;
    }
  }
  return true;
}

}  // namespace sliver::verify
