// Definition of Tape::evaluate<T> (numerics/tape.hpp). Include this only to evaluate a tape in a
// scalar type that tape.cpp does not instantiate (double, Interval, Affine, mpfr_float are).
#pragma once

#include <cmath>
#include <stdexcept>
#include <string>
#include <type_traits>

#include "numerics/interval_branch_free.hpp"
#include "numerics/mpfr_scalar.hpp"
#include "numerics/tape.hpp"
#include "numerics/tape_affine.hpp"
#include "numerics/tape_scalar.hpp"

namespace sliver::expr::evaluation {

// Every overload set the instruction loop may need, so that unqualified calls find the double,
// Interval and mpfr_float versions (ADL alone does not: double has no namespace, Interval's is
// boost::numeric, mpfr_float's boost::multiprecision). Class types elsewhere are found by ADL.
using std::abs;
using std::atan;
using std::cos;
using std::exp;
using std::log;
using std::sin;
using std::sqrt;
using std::tan;
using std::tanh;

using sliver::abs;
using sliver::atan;
using sliver::cos;
using sliver::exp;
using sliver::log;
using sliver::max;
using sliver::min;
using sliver::pow;
using sliver::pow_int;
using sliver::sigmoid;
using sliver::sign;
using sliver::sin;
using sliver::spow;
using sliver::sqr;
using sliver::sqrt;
using sliver::tan;
using sliver::tanh;

using point::abs_pow;
using point::jump;
using point::max;
using point::min;
using point::pow;
using point::pow_int;
using point::select;
using point::sigmoid;
using point::sign;
using point::spow;
using point::sqr;

using interval_ops::abs_pow;
using interval_ops::jump;
using interval_ops::select;

using affine_ops::abs_pow;
using affine_ops::jump;
using affine_ops::select;

using mpfr_scalar::abs_pow;
using mpfr_scalar::jump;
using mpfr_scalar::max;
using mpfr_scalar::min;
using mpfr_scalar::pow;
using mpfr_scalar::pow_int;
using mpfr_scalar::select;
using mpfr_scalar::sigmoid;
using mpfr_scalar::sign;
using mpfr_scalar::spow;
using mpfr_scalar::sqr;

template <class T>
void run(const Instruction* p, const Instruction* end, T* s) {
  for (; p != end; ++p) {
    T& r = s[p->result];
    const T& a = s[p->args[0]];
    // Interval: the operations of polynomials without Boost's sign branches
    // (numerics/interval_branch_free.hpp).
    constexpr bool interval = std::is_same_v<T, Interval>;
    switch (p->op) {
      case Op::neg:
        if constexpr (interval) r = branch_free::neg(a);
        else r = -a;
        break;
      case Op::add:
        if constexpr (interval) r = branch_free::add(a, s[p->args[1]]);
        else r = a + s[p->args[1]];
        break;
      case Op::sub:
        if constexpr (interval) r = branch_free::sub(a, s[p->args[1]]);
        else r = a - s[p->args[1]];
        break;
      case Op::mul:
        if constexpr (interval) r = branch_free::mul(a, s[p->args[1]]);
        else r = a * s[p->args[1]];
        break;
      case Op::div: r = a / s[p->args[1]]; break;
      case Op::sqr:
        if constexpr (interval) r = branch_free::sqr(a);
        else r = sqr(a);
        break;
      case Op::sqrt: r = sqrt(a); break;
      case Op::exp: r = exp(a); break;
      case Op::log: r = log(a); break;
      case Op::sin: r = sin(a); break;
      case Op::cos: r = cos(a); break;
      case Op::tan: r = tan(a); break;
      case Op::atan: r = atan(a); break;
      case Op::tanh: r = tanh(a); break;
      case Op::abs: r = abs(a); break;
      case Op::sign: r = sign(a); break;
      case Op::sigmoid: r = sigmoid(a); break;
      case Op::min: r = min(a, s[p->args[1]]); break;
      case Op::max: r = max(a, s[p->args[1]]); break;
      case Op::pow_int: r = pow_int(a, p->immediate); break;
      case Op::pow: r = pow(a, s[p->args[1]]); break;
      case Op::spow: r = spow(a, s[p->args[1]]); break;
      case Op::select: r = select(a, s[p->args[1]], s[p->args[2]]); break;
      case Op::jump: r = jump(a); break;
      case Op::abs_pow: r = abs_pow(a, s[p->args[1]]); break;
      case Op::constant:
      case Op::variable: break;  // never instructions
    }
  }
}

template <class T>
constexpr bool caches_constants() {
  if constexpr (requires { ScalarTraits<T>::cache_constants; }) {
    return ScalarTraits<T>::cache_constants;
  } else {
    return true;
  }
}

template <class T>
unsigned long context_key() {
  if constexpr (requires { ScalarTraits<T>::context_key(); }) {
    return ScalarTraits<T>::context_key();
  } else {
    return 0;
  }
}

}  // namespace sliver::expr::evaluation

namespace sliver::expr {

template <class T>
void Tape::prepare(Workspace<T>& ws) const {
  const unsigned long key = evaluation::context_key<T>();
  if (ws.tape_id_ == id_ && ws.context_ == key) {
    if constexpr (evaluation::caches_constants<T>()) return;
  } else {
    // New slots on a context change: values made at another precision would keep it.
    if (ws.context_ != key) ws.slots_.clear();
    ws.slots_.resize(num_slots_);
    ws.tape_id_ = id_;
    ws.context_ = key;
  }
  T* s = ws.slots_.data();
  for (std::size_t i = 0; i < constants_.size(); ++i) s[i] = ScalarTraits<T>::constant(constants_[i]);
  evaluation::run(prologue_.data(), prologue_.data() + prologue_.size(), s);
}

template <class T>
void Tape::evaluate(const T* inputs, T* outputs, Workspace<T>& ws) const {
  if constexpr (requires { ScalarTraits<T>::check_context(); }) ScalarTraits<T>::check_context();
  prepare(ws);
  T* s = ws.slots_.data();
  for (int i = 0; i < num_variables_; ++i) s[input_base_ + static_cast<std::uint32_t>(i)] = inputs[i];
  evaluation::run(body_.data(), body_.data() + body_.size(), s);
  for (std::size_t j = 0; j < output_slots_.size(); ++j) outputs[j] = s[output_slots_[j]];
}

template <class T>
std::vector<T> Tape::evaluate(const std::vector<T>& inputs) const {
  if (inputs.size() != static_cast<std::size_t>(num_variables_))
    throw std::invalid_argument("tape has " + std::to_string(num_variables_) + " inputs, got " + std::to_string(inputs.size()));
  thread_local Workspace<T> ws;
  std::vector<T> out(output_slots_.size());
  evaluate(inputs.data(), out.data(), ws);
  return out;
}

}  // namespace sliver::expr
