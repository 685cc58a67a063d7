// Tape: expressions compiled once into a flat instruction list, evaluated in any scalar type.
//
// compile() walks the DAG of all outputs together, so a node shared by several outputs (a function
// and its gradient) is computed once. Layout of the value slots of one evaluation:
//   [constants | inputs | constant subexpressions (7/9, pi/2) | temporaries, reused after last use]
// Constants and constant subexpressions are made once per Workspace (per thread, per precision),
// except for types whose ScalarTraits say they must be made per evaluation (Affine: fresh noise
// symbols must come from the evaluation's own AffineNoiseScope).
// evaluate<T>() dispatches on a small op code per instruction (no virtual calls, no std::function)
// and calls the scalar functions unqualified, so any T that supplies + - * / and exp, log, sqrt, sqr,
// sin, cos, tan, atan, tanh, abs, sign, sigmoid, min, max, pow_int(T, int), pow, spow, select, jump,
// abs_pow (found by ADL or declared in numerics/tape_scalar.hpp) works; explicit instantiations
// exist for double, sliver::Interval, sliver::Affine and boost::multiprecision::mpfr_float
// (numerics/mpfr_scalar.hpp). Other types: include numerics/tape_evaluate.hpp.
// Interval and Affine evaluation must run inside an sliver::UpwardRounding scope held by the caller
// (checked once per call: std::logic_error otherwise). Evaluation does not allocate once the
// Workspace has been used with the tape (MPFR aside: its values allocate limbs by themselves).
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "numerics/expression.hpp"
#include "numerics/interval.hpp"

namespace sliver::expr {

// One step: slot[result] = op(slot[args[0]], slot[args[1]], slot[args[2]]; immediate).
struct Instruction {
  Op op;
  std::int32_t immediate;  // pow_int exponent
  std::uint32_t result;
  std::uint32_t args[3];
};

// How a scalar type makes constants. Specialise for new types; the default builds T from the
// enclosure (T::from_interval), which suits enclosure types.
// Optional members, detected at compile time:
//   static void check_context();            // throws if evaluation is not allowed now
//   static unsigned long context_key();     // constants are remade when it changes (precision)
//   static constexpr bool cache_constants;  // false: constants remade on every evaluation
template <class T>
struct ScalarTraits {
  static T constant(const ConstantInfo& c) { return T::from_interval(c.enclosure); }
};

template <>
struct ScalarTraits<double> {
  static double constant(const ConstantInfo& c) { return c.nearest; }
};

template <>
struct ScalarTraits<Interval> {
  static Interval constant(const ConstantInfo& c) { return c.enclosure; }
  static void check_context();
};

// Reusable evaluation storage for one scalar type (one per thread; not shared between threads).
// It remembers the tape it was last prepared for, so alternating tapes re-prepares it.
template <class T>
class Workspace {
 public:
  Workspace() = default;
  std::size_t size() const { return slots_.size(); }

 private:
  friend class Tape;
  std::vector<T> slots_;
  std::uint64_t tape_id_ = 0;
  unsigned long context_ = 0;
};

class Tape {
 public:
  Tape() = default;
  // Compiles outputs over inputs x_0 .. x_{num_variables-1}. Throws ExpressionError if an output uses
  // a variable index >= num_variables.
  static Tape compile(const std::vector<Expr>& outputs, int num_variables);

  int num_variables() const { return num_variables_; }
  int num_outputs() const { return static_cast<int>(output_slots_.size()); }
  // Instructions executed per evaluation (constant subexpressions excluded), and in all.
  std::size_t num_instructions() const { return body_.size(); }
  std::size_t num_constant_instructions() const { return prologue_.size(); }
  std::size_t num_slots() const { return num_slots_; }
  const std::vector<Instruction>& instructions() const { return body_; }
  const std::vector<ConstantInfo>& constants() const { return constants_; }

  // outputs[j] = value of output j at inputs[0 .. num_variables). inputs and outputs may not overlap.
  template <class T>
  void evaluate(const T* inputs, T* outputs, Workspace<T>& workspace) const;
  // The same with a thread-local workspace; throws std::invalid_argument on a wrong input count.
  template <class T>
  std::vector<T> evaluate(const std::vector<T>& inputs) const;

  // A readable listing ("s5 = sin s3"), for debugging.
  std::string listing() const;

 private:
  template <class T>
  void prepare(Workspace<T>& ws) const;

  std::vector<ConstantInfo> constants_;    // slot i holds constant i
  std::vector<Instruction> prologue_;      // constant subexpressions
  std::vector<Instruction> body_;
  std::vector<std::uint32_t> output_slots_;
  std::uint32_t input_base_ = 0;
  std::uint32_t num_slots_ = 0;
  int num_variables_ = 0;
  std::uint64_t id_ = 0;
};

// Convenience: evaluates in interval arithmetic, opening an UpwardRounding scope itself.
// evaluate_interval requires a tape with exactly one output.
Interval evaluate_interval(const Tape& tape, const std::vector<Interval>& box);
std::vector<Interval> evaluate_intervals(const Tape& tape, const std::vector<Interval>& box);

}  // namespace sliver::expr
