// The scalar vocabulary of sliver's models: every plant and law is written once as a template on its
// scalar type S and instantiated with double (the simulator) and with expr::Expr (the verifier, which
// builds its Itô condition symbolically and then evaluates it in interval / affine arithmetic), as
// CAPD uses one map for double and interval.
//
// Inside a model, call sign, abs, min, max, sin unqualified: for double the overloads below are found,
// for expr::Expr the builders of numerics/expression.hpp (argument-dependent lookup).
// Numbers enter a model through a SymbolTable: for double it returns the number itself; for Expr it
// returns a named symbol and records the number's exact text (integer, or hex float "0x1.8p+1"), which
// the verifier substitutes as an exact literal, so the verified model uses bit for bit the doubles the
// simulator runs with. sign(0) = 0.
#pragma once

#include <algorithm>
#include <cmath>
#include <map>
#include <string>
#include <type_traits>
#include <vector>

#include "numerics/expression.hpp"

namespace sliver::plants {

inline double sign(double v) { return v > 0 ? 1.0 : (v < 0 ? -1.0 : 0.0); }
inline double abs(double v) { return std::fabs(v); }
inline double min(double a, double b) { return std::min(a, b); }
inline double max(double a, double b) { return std::max(a, b); }
inline double sin(double v) { return std::sin(v); }

// The exact text of a finite double: an integer below 2^53 in decimal, anything else as a hex float.
// expr::constant(exact_text(v)) is the constant v itself (not a decimal near it).
std::string exact_text(double v);
// expr::constant(exact_text(v)).
expr::Expr exact_constant(double v);

// Names the numbers of a model. double: the number; Expr: a symbol (a variable numbered after the
// model's own variables) whose exact text is kept in constants(), for ItoProblem::constants.
template <class S>
class SymbolTable;

template <>
class SymbolTable<double> {
 public:
  double operator()(const std::string& /*name*/, double value) { return value; }
};

template <>
class SymbolTable<expr::Expr> {
 public:
  // Symbols are numbered from `first_index` (the number of variables of the problem).
  explicit SymbolTable(int first_index = 1000) : next_(first_index) {}
  // The same name twice must mean the same number (one symbol).
  expr::Expr operator()(const std::string& name, double value);
  const std::map<std::string, std::string>& constants() const { return constants_; }

 private:
  int next_;
  std::map<std::string, std::string> constants_;
  std::map<std::string, expr::Expr> symbols_;
};

// An integer as S (exact for both).
template <class S>
S integer(long v) {
  if constexpr (std::is_same_v<S, double>)
    return static_cast<double>(v);
  else
    return expr::constant(v);
}

}  // namespace sliver::plants
