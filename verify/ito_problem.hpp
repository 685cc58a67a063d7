// The Itô/Lyapunov decrease condition that sliver certifies, as plain data, and its compilation.
//
// System dx = f(x,p,t) dt + g(x,p,t) dw with n states and an n x m diffusion g (optional), a Lyapunov
// function V(x,p,t) and a rate vector q >= 0. The condition is
//     F(x,p,t) := dV/dt + grad V . f + 1/2 tr(g^T Hess V g) + q^T |x|  <  0
// for every (x,p,t) of the region: the state box minus the interior of the exclude box, intersected with
// the constraints h_k(x,p) <= 0, for every parameter (and t) in its box.
// Bounds are kept twice: `outer` encloses the written (decimal) range and is what proofs cover; `inner`
// holds doubles surely inside it, where refutation witnesses are taken from (it may be empty).
#pragma once

#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "numerics/expression.hpp"
#include "numerics/interval.hpp"
#include "numerics/tape.hpp"
#include "verify/domain_guards.hpp"

namespace sliver::verify {

struct VariableRange {
  std::string name;
  Interval outer;
  Interval inner;
};

// Open box removed from the state region (its boundary stays in the region).
struct ExcludeRange {
  Interval interior;  // bounds rounded inward: only points strictly inside it are discarded
  Interval outer;     // bounds rounded outward: a witness must not lie strictly inside it
};

struct ItoProblem {
  std::vector<VariableRange> states;
  std::vector<VariableRange> params;  // "t" (time), when present, is one of them
  std::vector<ExcludeRange> exclude;  // empty, or one entry per state
  std::map<std::string, std::string> constants;  // name -> decimal text
  std::vector<std::string> drift;                 // n expressions
  std::vector<std::vector<std::string>> diffusion;  // n rows of m expressions, or empty
  std::string lyapunov;                             // V as an expression, or empty when P is given
  std::vector<std::vector<std::string>> lyapunov_matrix;  // P (decimal text), V = 1/2 x^T P x
  std::vector<std::string> rates;                   // q (decimal text), empty means zeros
  std::vector<std::string> constraints;             // each means expr <= 0
  double min_width = 1e-3;

  std::size_t num_variables() const { return states.size() + params.size(); }
  std::vector<std::string> variable_names() const;
  // Variable i in the order of the compiled tapes: the states, then the parameters.
  const VariableRange& variable(std::size_t i) const {
    return i < states.size() ? states[i] : params[i - states.size()];
  }
};

class RegionContractor;
struct PositiveDefiniteTapes;
class SharedTaylorForm;

// F and its derivatives, compiled once. Variables: the states in order, then the parameters.
struct CompiledCondition {
  expr::Expr condition;                 // F
  expr::Tape value;                     // F
  expr::Tape value_and_gradient;        // F, dF/dv_0, ..., dF/dv_{N-1}
  std::vector<expr::Tape> constraints;  // h_k
  DomainGuards domain;                  // where F is defined
  bool smooth = true;                   // F has no sign/jump: mean-value forms are informative
  // Every variable occurs at most once in F's expression tree: the natural interval extension is
  // then the exact range up to rounding (Moore's single-use theorem), and the centered and affine
  // forms cannot tighten it, so the evaluator skips them.
  bool single_use = false;
  std::size_t num_variables = 0;
  // The region's forward-backward contractor (verify/region_contractor), compiled with F so that a
  // run does not expand the constraints again; null: each run compiles its own.
  std::shared_ptr<const RegionContractor> region;
  // V's compiled pieces for the positive definiteness check (verify/positive_definite); null: each
  // run compiles its own.
  std::shared_ptr<const PositiveDefiniteTapes> positive_definite;
  // F's Taylor form (verify/taylor_form), compiled by the first run that needs it and then shared by
  // the later runs; null: each run makes its own.
  std::shared_ptr<const SharedTaylorForm> taylor;
};

// V as an expression over the states then the parameters (V itself, or 1/2 x^T P x).
// Throws std::invalid_argument (one line) on malformed expressions.
expr::Expr lyapunov_expression(const ItoProblem& problem);

// Builds F symbolically and compiles it. Throws std::invalid_argument (one line) on unknown symbols,
// wrong sizes or malformed expressions.
CompiledCondition compile_condition(const ItoProblem& problem);

}  // namespace sliver::verify
