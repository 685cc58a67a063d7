#include "plants/model_scalar.hpp"

#include <cstdio>
#include <stdexcept>

#include "numerics/rounding.hpp"

namespace sliver::plants {

std::string exact_text(double v) {
  if (!std::isfinite(v)) throw std::invalid_argument("a model number must be finite");
  if (v == std::floor(v) && std::fabs(v) <= 9007199254740992.0) return std::to_string(static_cast<long long>(v));
  char buf[64];
  NearestRounding nearest;  // %a is exact; the scope only keeps libc in its expected mode
  std::snprintf(buf, sizeof buf, "%a", v);
  return buf;
}

expr::Expr exact_constant(double v) { return expr::constant(exact_text(v)); }

expr::Expr SymbolTable<expr::Expr>::operator()(const std::string& name, double value) {
  const std::string text = exact_text(value);
  const auto it = symbols_.find(name);
  if (it != symbols_.end()) {
    if (constants_.at(name) != text) throw std::invalid_argument("model symbol '" + name + "' bound twice");
    return it->second;
  }
  expr::Expr s = expr::variable(next_++, name);
  symbols_.emplace(name, s);
  constants_[name] = text;
  return s;
}

}  // namespace sliver::plants
