// MpfiEvaluator: interval evaluation of parsed expressions with MPFI (MPFR interval arithmetic),
// written for the certificate checker and sharing nothing with the verifier's tapes, interval type,
// kernels or affine forms.
//
// Semantics are strict: an output is `valid` only when every operation below it is provably inside
// its domain over the input box (no division by an interval holding 0, sqrt of a possibly negative
// number, log of a possibly non-positive one, a tan pole, jump(u) with u possibly 0, ...) and the
// result is bounded. A valid output encloses the exact value at every point of the box; constants are
// enclosed from their decimal or hex text at the working precision (128 bits by default).
#pragma once

#include <mpfi.h>

#include <cstddef>
#include <string>
#include <vector>

#include "numerics/expression.hpp"

namespace sliver::check {

// An owned MPFI interval.
class Mpfi {
 public:
  explicit Mpfi(unsigned long precision = 128) { mpfi_init2(v_, static_cast<mpfr_prec_t>(precision)); }
  Mpfi(const Mpfi& o) {
    mpfi_init2(v_, mpfi_get_prec(o.v_));
    mpfi_set(v_, o.v_);
  }
  Mpfi& operator=(const Mpfi& o) {
    if (this != &o) mpfi_set(v_, o.v_);
    return *this;
  }
  ~Mpfi() { mpfi_clear(v_); }
  mpfi_ptr get() { return v_; }
  mpfi_srcptr get() const { return v_; }

 private:
  mpfi_t v_;
};

// An owned MPFR number (scratch endpoints of the evaluator; copies own their own limbs).
class Mpfr {
 public:
  explicit Mpfr(unsigned long precision = 128) { mpfr_init2(v_, static_cast<mpfr_prec_t>(precision)); }
  Mpfr(const Mpfr& o) {
    mpfr_init2(v_, mpfr_get_prec(o.v_));
    mpfr_set(v_, o.v_, MPFR_RNDN);
  }
  Mpfr& operator=(const Mpfr& o) {
    if (this != &o) {
      mpfr_set_prec(v_, mpfr_get_prec(o.v_));
      mpfr_set(v_, o.v_, MPFR_RNDN);
    }
    return *this;
  }
  ~Mpfr() { mpfr_clear(v_); }
  mpfr_ptr get() { return v_; }

 private:
  mpfr_t v_;
};

// Encloses the number written in `text` (decimal, C99 hex float, "pi", "-pi"); throws
// std::invalid_argument if it is not a number.
void enclose_text(mpfi_ptr out, const std::string& text);

class MpfiEvaluator {
 public:
  MpfiEvaluator(const std::vector<expr::Expr>& outputs, unsigned long precision = 128);
  // inputs[i] is variable i. Afterwards output(k) / valid(k) hold output k.
  void evaluate(const std::vector<Mpfi>& inputs);
  bool valid(std::size_t k) const { return valid_[out_[k]]; }
  const Mpfi& output(std::size_t k) const { return values_[out_[k]]; }
  std::size_t num_outputs() const { return out_.size(); }

 private:
  struct Step {
    expr::Op op;
    int args[3] = {-1, -1, -1};
    int immediate = 0;
  };
  std::vector<Step> steps_;
  std::vector<Mpfi> values_;
  std::vector<char> valid_;
  std::vector<std::size_t> out_;
  unsigned long precision_;
  Mpfi t1_, t2_;
  Mpfr a_, b_;
};

}  // namespace sliver::check
