#include "check/mpfi_evaluator.hpp"

#include <stdexcept>
#include <unordered_map>

namespace sliver::check {

namespace {

using expr::Op;

// |x|^a over x (a interval) for x not holding 0: exp(a log|x|).
void pow_abs(mpfi_ptr out, mpfi_srcptr x, mpfi_srcptr a, mpfi_ptr tmp) {
  mpfi_abs(tmp, x);
  mpfi_log(tmp, tmp);
  mpfi_mul(tmp, tmp, a);
  mpfi_exp(out, tmp);
}

bool bounded(mpfi_srcptr x) { return !mpfi_nan_p(x) && mpfi_bounded_p(x); }

}  // namespace

void enclose_text(mpfi_ptr out, const std::string& text) {
  if (text == "pi" || text == "-pi") {
    mpfi_const_pi(out);
    if (text[0] == '-') mpfi_neg(out, out);
    return;
  }
  const mpfr_prec_t prec = mpfi_get_prec(out);
  mpfr_t lo, hi;
  mpfr_init2(lo, prec);
  mpfr_init2(hi, prec);
  char* end_lo = nullptr;
  char* end_hi = nullptr;
  mpfr_strtofr(lo, text.c_str(), &end_lo, 0, MPFR_RNDD);
  mpfr_strtofr(hi, text.c_str(), &end_hi, 0, MPFR_RNDU);
  const bool ok = !text.empty() && end_lo && *end_lo == '\0' && end_hi && *end_hi == '\0' && mpfr_number_p(lo) &&
                  mpfr_number_p(hi);
  if (ok) mpfi_interv_fr(out, lo, hi);
  mpfr_clear(lo);
  mpfr_clear(hi);
  if (!ok) throw std::invalid_argument("'" + text + "' is not a finite number");
}

MpfiEvaluator::MpfiEvaluator(const std::vector<expr::Expr>& outputs, unsigned long precision)
    : precision_(precision), t1_(precision), t2_(precision), a_(precision), b_(precision) {
  std::unordered_map<const expr::detail::Node*, int> index;
  for (const expr::detail::Node* n : expr::topological_order(outputs)) {
    Step s;
    s.op = n->op;
    s.immediate = n->immediate;
    for (int i = 0; i < n->num_args; ++i) s.args[i] = index.at(n->args[i].node());
    values_.emplace_back(precision);
    if (n->op == Op::constant) enclose_text(values_.back().get(), n->constant.text);
    index[n] = static_cast<int>(steps_.size());
    steps_.push_back(s);
  }
  valid_.assign(steps_.size(), 1);
  for (const expr::Expr& e : outputs) out_.push_back(static_cast<std::size_t>(index.at(e.node())));
}

void MpfiEvaluator::evaluate(const std::vector<Mpfi>& inputs) {
  for (std::size_t k = 0; k < steps_.size(); ++k) {
    const Step& s = steps_[k];
    mpfi_ptr r = values_[k].get();
    char& ok = valid_[k];
    if (s.op == Op::constant) {
      ok = 1;
      continue;
    }
    if (s.op == Op::variable) {
      mpfi_set(r, inputs.at(static_cast<std::size_t>(s.immediate)).get());
      ok = 1;
      continue;
    }
    const bool v0 = s.args[0] < 0 || valid_[s.args[0]], v1 = s.args[1] < 0 || valid_[s.args[1]],
               v2 = s.args[2] < 0 || valid_[s.args[2]];
    mpfi_srcptr x = s.args[0] >= 0 ? values_[s.args[0]].get() : nullptr;
    mpfi_srcptr y = s.args[1] >= 0 ? values_[s.args[1]].get() : nullptr;
    mpfi_srcptr z = s.args[2] >= 0 ? values_[s.args[2]].get() : nullptr;
    ok = 0;
    if (s.op == Op::select) {
      // Only the branch that can be taken must be defined.
      if (!v0) continue;
      if (mpfi_is_strictly_pos(x)) {
        if (v1) mpfi_set(r, y), ok = 1;
      } else if (mpfi_is_strictly_neg(x)) {
        if (v2) mpfi_set(r, z), ok = 1;
      } else if (v1 && v2) {
        mpfi_union(r, y, z);
        ok = 1;
      }
      continue;
    }
    if (!v0 || !v1 || !v2) continue;
    bool defined = true;
    switch (s.op) {
      case Op::neg: mpfi_neg(r, x); break;
      case Op::add: mpfi_add(r, x, y); break;
      case Op::sub: mpfi_sub(r, x, y); break;
      case Op::mul: mpfi_mul(r, x, y); break;
      case Op::div:
        defined = !mpfi_has_zero(y);
        if (defined) mpfi_div(r, x, y);
        break;
      case Op::sqr: mpfi_sqr(r, x); break;
      case Op::sqrt:
        defined = mpfi_is_nonneg(x);
        if (defined) mpfi_sqrt(r, x);
        break;
      case Op::exp: mpfi_exp(r, x); break;
      case Op::log:
        defined = mpfi_is_strictly_pos(x);
        if (defined) mpfi_log(r, x);
        break;
      case Op::sin: mpfi_sin(r, x); break;
      case Op::cos: mpfi_cos(r, x); break;
      case Op::tan: mpfi_tan(r, x); break;
      case Op::atan: mpfi_atan(r, x); break;
      case Op::tanh: mpfi_tanh(r, x); break;
      case Op::abs: mpfi_abs(r, x); break;
      case Op::sign:
        mpfi_interv_si(r, mpfi_is_strictly_pos(x) ? 1 : (mpfr_sgn(&x->left) < 0 ? -1 : 0),
                       mpfi_is_strictly_neg(x) ? -1 : (mpfr_sgn(&x->right) > 0 ? 1 : 0));
        break;
      case Op::sigmoid:
        // 1 / (1 + exp(-x)): x occurs once, so the interval result is tight.
        mpfi_neg(t1_.get(), x);
        mpfi_exp(t1_.get(), t1_.get());
        mpfi_add_ui(t1_.get(), t1_.get(), 1);
        mpfi_ui_div(r, 1, t1_.get());
        break;
      case Op::min:
      case Op::max: {
        const bool is_min = s.op == Op::min;
        (is_min ? mpfr_min : mpfr_max)(a_.get(), &x->left, &y->left, MPFR_RNDD);
        (is_min ? mpfr_min : mpfr_max)(b_.get(), &x->right, &y->right, MPFR_RNDU);
        mpfi_interv_fr(r, a_.get(), b_.get());
        break;
      }
      case Op::pow_int: {
        const int n = s.immediate;
        if (n == 0) {
          mpfi_set_ui(r, 1);
        } else if (n % 2 == 0) {
          // Even power: of |x|, whose range is [mig, mag].
          mpfi_abs(t1_.get(), x);
          mpfr_pow_ui(a_.get(), &t1_.get()->left, static_cast<unsigned long>(n > 0 ? n : -n), MPFR_RNDD);
          mpfr_pow_ui(b_.get(), &t1_.get()->right, static_cast<unsigned long>(n > 0 ? n : -n), MPFR_RNDU);
          mpfi_interv_fr(r, a_.get(), b_.get());
        } else {
          mpfr_pow_ui(a_.get(), &x->left, static_cast<unsigned long>(n > 0 ? n : -n), MPFR_RNDD);
          mpfr_pow_ui(b_.get(), &x->right, static_cast<unsigned long>(n > 0 ? n : -n), MPFR_RNDU);
          mpfi_interv_fr(r, a_.get(), b_.get());
        }
        if (n < 0) {
          defined = !mpfi_has_zero(x);
          if (defined) mpfi_inv(r, r);
        }
        break;
      }
      case Op::pow:
        // x^y = exp(y log x), only for x > 0 (x = 0 with y > 0 is left undecided).
        defined = mpfi_is_strictly_pos(x);
        if (defined) {
          mpfi_log(t1_.get(), x);
          mpfi_mul(t1_.get(), t1_.get(), y);
          mpfi_exp(r, t1_.get());
        }
        break;
      case Op::spow:
        // sign(x) |x|^a.
        if (mpfi_is_strictly_pos(x)) {
          pow_abs(r, x, y, t1_.get());
        } else if (mpfi_is_strictly_neg(x)) {
          pow_abs(r, x, y, t1_.get());
          mpfi_neg(r, r);
        } else if (mpfi_is_strictly_pos(y)) {
          // Increasing in x: the hull of its values at the two ends (0 maps to 0).
          mpfi_set_fr(t2_.get(), &x->left);
          if (mpfr_zero_p(&x->left)) mpfi_set_ui(t2_.get(), 0);
          else {
            pow_abs(t2_.get(), t2_.get(), y, t1_.get());
            if (mpfr_sgn(&x->left) < 0) mpfi_neg(t2_.get(), t2_.get());
          }
          mpfr_set(a_.get(), &t2_.get()->left, MPFR_RNDD);
          mpfi_set_fr(t2_.get(), &x->right);
          if (mpfr_zero_p(&x->right)) mpfi_set_ui(t2_.get(), 0);
          else {
            pow_abs(t2_.get(), t2_.get(), y, t1_.get());
            if (mpfr_sgn(&x->right) < 0) mpfi_neg(t2_.get(), t2_.get());
          }
          mpfr_set(b_.get(), &t2_.get()->right, MPFR_RNDU);
          mpfi_interv_fr(r, a_.get(), b_.get());
        } else {
          defined = false;
        }
        break;
      case Op::abs_pow:
        // |x|^a with the limits at 0 (0 for a > 0, 1 for a = 0, +inf for a < 0).
        if (!mpfi_has_zero(x)) {
          pow_abs(r, x, y, t1_.get());
        } else if (mpfi_is_strictly_pos(y)) {
          mpfi_abs(t2_.get(), x);
          mpfr_set_ui(a_.get(), 0, MPFR_RNDD);
          if (mpfr_zero_p(&t2_.get()->right)) mpfr_set_ui(b_.get(), 0, MPFR_RNDU);
          else {
            mpfi_set_fr(t2_.get(), &t2_.get()->right);
            pow_abs(t2_.get(), t2_.get(), y, t1_.get());
            mpfr_set(b_.get(), &t2_.get()->right, MPFR_RNDU);
          }
          mpfi_interv_fr(r, a_.get(), b_.get());
        } else if (mpfi_is_zero(y)) {
          mpfi_set_ui(r, 1);
        } else {
          defined = false;
        }
        break;
      case Op::jump:
        defined = !mpfi_has_zero(x);
        if (defined) mpfi_set_ui(r, 0);
        break;
      default: defined = false; break;
    }
    ok = defined && bounded(r) ? 1 : 0;
  }
}

}  // namespace sliver::check
