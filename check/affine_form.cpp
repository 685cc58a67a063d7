#include "check/affine_form.hpp"

#include <unordered_map>

namespace sliver::check {

namespace {

using expr::Op;

bool supported_op(Op op) {
  switch (op) {
    case Op::constant:
    case Op::variable:
    case Op::neg:
    case Op::add:
    case Op::sub:
    case Op::mul:
    case Op::div:
    case Op::sqr:
    case Op::sqrt:
    case Op::sin:
    case Op::cos:
    case Op::abs:
    case Op::pow_int: return true;
    default: return false;
  }
}

bool bounded(mpfi_srcptr x) { return !mpfi_nan_p(x) && mpfi_bounded_p(x); }

}  // namespace

AffineEvaluator::AffineEvaluator(const expr::Expr& e, unsigned long precision) : precision_(precision) {
  std::unordered_map<const expr::detail::Node*, int> index;
  for (const expr::detail::Node* n : expr::topological_order({e})) {
    Step s{n->op, {-1, -1}, n->immediate, Mpfi(precision)};
    if (!supported_op(n->op) || (n->op == Op::pow_int && (n->immediate < 1 || n->immediate > 2))) supported_ = false;
    for (int i = 0; i < n->num_args && i < 2; ++i) s.args[i] = index.at(n->args[i].node());
    if (n->op == Op::constant) enclose_text(s.constant.get(), n->constant.text);
    index[n] = static_cast<int>(steps_.size());
    steps_.push_back(std::move(s));
    forms_.emplace_back(precision);
  }
}

void AffineEvaluator::radius(const Form& f, Mpfi& r) {
  // An upper bound R of sum |a_i| (over every choice inside the coefficient intervals), as [R, R].
  Mpfr sum(precision_), m(precision_);
  mpfr_set_ui(sum.get(), 0, MPFR_RNDU);
  for (std::size_t k = 0; k < f.n; ++k) {
    mpfi_mag(m.get(), f.dev[k].second.get());
    mpfr_add(sum.get(), sum.get(), m.get(), MPFR_RNDU);
  }
  mpfi_set_fr(r.get(), sum.get());
}

void AffineEvaluator::finish_range(Form& f, mpfi_srcptr image) {
  Mpfi r(precision_), box(precision_);
  radius(f, r);
  mpfi_neg(box.get(), r.get());
  mpfi_put(box.get(), r.get());  // [-R, R]
  mpfi_add(box.get(), box.get(), f.c.get());
  if (!image) {
    mpfi_set(f.range.get(), box.get());
    return;
  }
  // Both contain the node's value at every point of the box.
  mpfi_intersect(f.range.get(), box.get(), image);
  if (mpfi_is_empty(f.range.get())) mpfi_set(f.range.get(), image);
}

void AffineEvaluator::combine(const Form& x, const Form& y, bool subtract, Form& out) {
  (subtract ? mpfi_sub : mpfi_add)(out.c.get(), x.c.get(), y.c.get());
  out.n = 0;
  std::size_t i = 0, j = 0;
  while (i < x.n || j < y.n) {
    if (j == y.n || (i < x.n && x.dev[i].first < y.dev[j].first)) {
      mpfi_set(out.push(x.dev[i].first), x.dev[i].second.get());
      ++i;
    } else if (i == x.n || y.dev[j].first < x.dev[i].first) {
      mpfi_ptr d = out.push(y.dev[j].first);
      if (subtract) mpfi_neg(d, y.dev[j].second.get());
      else mpfi_set(d, y.dev[j].second.get());
      ++j;
    } else {
      (subtract ? mpfi_sub : mpfi_add)(out.push(x.dev[i].first), x.dev[i].second.get(), y.dev[j].second.get());
      ++i, ++j;
    }
  }
  Mpfi image(precision_);
  (subtract ? mpfi_sub : mpfi_add)(image.get(), x.range.get(), y.range.get());
  finish_range(out, image.get());
}

void AffineEvaluator::multiply(const Form& x, const Form& y, Form& out) {
  // (cx + X)(cy + Y) = cx cy + cx Y + cy X + X Y with |X Y| <= Rx Ry: one new noise symbol.
  mpfi_mul(out.c.get(), x.c.get(), y.c.get());
  out.n = 0;
  Mpfi t(precision_);
  std::size_t i = 0, j = 0;
  while (i < x.n || j < y.n) {
    if (j == y.n || (i < x.n && x.dev[i].first < y.dev[j].first)) {
      mpfi_mul(out.push(x.dev[i].first), x.dev[i].second.get(), y.c.get());
      ++i;
    } else if (i == x.n || y.dev[j].first < x.dev[i].first) {
      mpfi_mul(out.push(y.dev[j].first), y.dev[j].second.get(), x.c.get());
      ++j;
    } else {
      mpfi_ptr d = out.push(x.dev[i].first);
      mpfi_mul(d, x.dev[i].second.get(), y.c.get());
      mpfi_mul(t.get(), y.dev[j].second.get(), x.c.get());
      mpfi_add(d, d, t.get());
      ++i, ++j;
    }
  }
  if (x.n > 0 && y.n > 0) {
    Mpfi rx(precision_), ry(precision_);
    radius(x, rx);
    radius(y, ry);
    Mpfr p(precision_);
    mpfr_mul(p.get(), &rx.get()->right, &ry.get()->right, MPFR_RNDU);
    mpfi_set_fr(out.push(next_noise_++), p.get());
  }
  Mpfi image(precision_);
  mpfi_mul(image.get(), x.range.get(), y.range.get());
  finish_range(out, image.get());
}

void AffineEvaluator::linear(const Form& x, mpfi_srcptr alpha, mpfi_srcptr zeta, mpfi_srcptr delta, Form& out) {
  mpfi_mul(out.c.get(), x.c.get(), alpha);
  mpfi_add(out.c.get(), out.c.get(), zeta);
  out.n = 0;
  for (std::size_t k = 0; k < x.n; ++k) mpfi_mul(out.push(x.dev[k].first), x.dev[k].second.get(), alpha);
  if (!mpfr_zero_p(&delta->right)) mpfi_set_fr(out.push(next_noise_++), &delta->right);
}

bool AffineEvaluator::unary(Op op, const Form& x, Form& out) {
  const unsigned long p = precision_;
  mpfi_srcptr X = x.range.get();
  mpfr_srcptr l = &X->left, u = &X->right;
  Mpfi image(p);
  switch (op) {
    case Op::sqr: mpfi_sqr(image.get(), X); break;
    case Op::sqrt:
      if (!mpfi_is_nonneg(X)) return false;
      mpfi_sqrt(image.get(), X);
      break;
    case Op::div:  // 1/x
      if (mpfi_has_zero(X)) return false;
      mpfi_inv(image.get(), X);
      break;
    case Op::abs: mpfi_abs(image.get(), X); break;
    case Op::sin: mpfi_sin(image.get(), X); break;
    case Op::cos: mpfi_cos(image.get(), X); break;
    default: return false;
  }
  if (!bounded(image.get())) return false;
  // f(t) - alpha t over [l, u] encloses in E; then f(x) = alpha x + mid(E) + rad(E) e_new.
  auto fx = [&](mpfi_ptr r, mpfi_srcptr t) {
    switch (op) {
      case Op::sqr: mpfi_sqr(r, t); break;
      case Op::sqrt: mpfi_sqrt(r, t); break;
      case Op::div: mpfi_inv(r, t); break;
      case Op::abs: mpfi_abs(r, t); break;
      case Op::sin: mpfi_sin(r, t); break;
      default: mpfi_cos(r, t); break;
    }
  };
  Mpfi alpha(p), E(p), t(p), v(p), T(p);
  auto e_at = [&](mpfi_ptr r, mpfi_srcptr at) {  // f(at) - alpha*at
    fx(r, at);
    mpfi_mul(v.get(), alpha.get(), at);
    mpfi_sub(r, r, v.get());
  };
  const bool degenerate = mpfr_equal_p(l, u) || x.n == 0;
  bool linearised = false;
  if (!degenerate && (op == Op::sin || op == Op::cos)) {
    // Mean-value remainder about the midpoint m: e(t) in e(m) + (f'(X) - alpha)(X - m).
    Mpfr m(p);
    mpfr_add(m.get(), l, u, MPFR_RNDN);
    mpfr_div_2ui(m.get(), m.get(), 1, MPFR_RNDN);
    Mpfi M(p), d(p);
    mpfi_set_fr(M.get(), m.get());
    if (op == Op::sin) mpfi_cos(d.get(), M.get());
    else {
      mpfi_sin(d.get(), M.get());
      mpfi_neg(d.get(), d.get());
    }
    Mpfr a(p);
    mpfi_mid(a.get(), d.get());
    mpfi_set_fr(alpha.get(), a.get());
    e_at(E.get(), M.get());
    if (op == Op::sin) mpfi_cos(d.get(), X);
    else {
      mpfi_sin(d.get(), X);
      mpfi_neg(d.get(), d.get());
    }
    mpfi_sub(d.get(), d.get(), alpha.get());
    mpfi_sub(t.get(), X, M.get());
    mpfi_mul(d.get(), d.get(), t.get());
    mpfi_add(E.get(), E.get(), d.get());
    linearised = true;
  } else if (!degenerate && (op != Op::abs || (mpfr_sgn(l) < 0 && mpfr_sgn(u) > 0))) {
    // Convex or concave on [l, u]: e = f - alpha t with the secant slope is monotone on each side of
    // its stationary point t*, so its range is the hull of e(l), e(u) and e(T) for T enclosing t*.
    Mpfi L(p), U(p), fl(p), fu(p);
    mpfi_set_fr(L.get(), l);
    mpfi_set_fr(U.get(), u);
    fx(fl.get(), L.get());
    fx(fu.get(), U.get());
    mpfi_sub(t.get(), fu.get(), fl.get());
    mpfi_sub(v.get(), U.get(), L.get());
    mpfi_div(t.get(), t.get(), v.get());
    Mpfr a(p);
    mpfi_mid(a.get(), t.get());
    mpfi_set_fr(alpha.get(), a.get());
    bool have_t = mpfr_number_p(a.get());
    if (have_t) {
      switch (op) {
        case Op::sqr:  // 2t = alpha
          mpfi_div_2ui(T.get(), alpha.get(), 1);
          break;
        case Op::sqrt:  // 1/(2 sqrt t) = alpha
          have_t = mpfr_sgn(a.get()) > 0;
          if (have_t) {
            mpfi_sqr(T.get(), alpha.get());
            mpfi_mul_ui(T.get(), T.get(), 4);
            mpfi_inv(T.get(), T.get());
          }
          break;
        case Op::div:  // -1/t^2 = alpha, t of the sign of [l, u]
          have_t = mpfr_sgn(a.get()) < 0;
          if (have_t) {
            mpfi_neg(T.get(), alpha.get());
            mpfi_inv(T.get(), T.get());
            mpfi_sqrt(T.get(), T.get());
            if (mpfr_sgn(u) < 0) mpfi_neg(T.get(), T.get());
          }
          break;
        default:  // |t|: the kink at 0
          mpfi_set_ui(T.get(), 0);
          break;
      }
    }
    if (have_t) {
      e_at(E.get(), L.get());
      e_at(t.get(), U.get());
      mpfi_union(E.get(), E.get(), t.get());
      Mpfi inside(p);
      mpfi_intersect(inside.get(), T.get(), X);
      if (!mpfi_is_empty(inside.get())) {
        e_at(t.get(), inside.get());
        mpfi_union(E.get(), E.get(), t.get());
      }
      linearised = bounded(E.get());
    }
  }
  if (!linearised && op == Op::abs && !degenerate) {
    // Sign-definite: |x| is x or -x exactly.
    mpfi_set_si(alpha.get(), mpfr_sgn(l) >= 0 ? 1 : -1);
    mpfi_set_ui(E.get(), 0);
    linearised = true;
  }
  if (!linearised) {
    // The interval image alone, as a constant.
    mpfi_set(out.c.get(), image.get());
    out.n = 0;
    mpfi_set(out.range.get(), image.get());
    return true;
  }
  Mpfr zeta(p);
  mpfi_mid(zeta.get(), E.get());
  Mpfi Z(p), D(p);
  mpfi_set_fr(Z.get(), zeta.get());
  mpfi_sub(D.get(), E.get(), Z.get());
  Mpfr delta(p);
  mpfi_mag(delta.get(), D.get());
  mpfi_set_fr(D.get(), delta.get());
  linear(x, alpha.get(), Z.get(), D.get(), out);
  finish_range(out, image.get());
  return true;
}

bool AffineEvaluator::evaluate(const std::vector<Mpfi>& inputs, Mpfi& out) {
  if (!supported_) return false;
  next_noise_ = inputs.size();
  Form inv(precision_);
  for (std::size_t k = 0; k < steps_.size(); ++k) {
    const Step& s = steps_[k];
    Form& f = forms_[k];
    const Form* x = s.args[0] >= 0 ? &forms_[s.args[0]] : nullptr;
    const Form* y = s.args[1] >= 0 ? &forms_[s.args[1]] : nullptr;
    switch (s.op) {
      case Op::constant:
        mpfi_set(f.c.get(), s.constant.get());
        f.n = 0;
        mpfi_set(f.range.get(), s.constant.get());
        break;
      case Op::variable: {
        const Mpfi& in = inputs.at(static_cast<std::size_t>(s.immediate));
        Mpfr m(precision_), r(precision_), r2(precision_);
        mpfi_mid(m.get(), in.get());
        mpfi_set_fr(f.c.get(), m.get());
        f.n = 0;
        // The larger distance from the centre to an end, rounded up, so that c + [-r, r] covers the input.
        mpfr_sub(r.get(), &in.get()->right, m.get(), MPFR_RNDU);
        mpfr_sub(r2.get(), m.get(), &in.get()->left, MPFR_RNDU);
        mpfr_max(r.get(), r.get(), r2.get(), MPFR_RNDU);
        if (!mpfr_zero_p(r.get())) {
          mpfi_set_fr(f.push(static_cast<std::size_t>(s.immediate)), r.get());
        }
        mpfi_set(f.range.get(), in.get());
        break;
      }
      case Op::neg:
        mpfi_neg(f.c.get(), x->c.get());
        f.n = 0;
        for (std::size_t k = 0; k < x->n; ++k) mpfi_neg(f.push(x->dev[k].first), x->dev[k].second.get());
        mpfi_neg(f.range.get(), x->range.get());
        break;
      case Op::add: combine(*x, *y, false, f); break;
      case Op::sub: combine(*x, *y, true, f); break;
      case Op::mul: multiply(*x, *y, f); break;
      case Op::div: {
        if (!unary(Op::div, *y, inv)) return false;
        multiply(*x, inv, f);
        Mpfi image(precision_);
        mpfi_div(image.get(), x->range.get(), y->range.get());
        mpfi_intersect(image.get(), image.get(), f.range.get());
        if (!mpfi_is_empty(image.get())) mpfi_set(f.range.get(), image.get());
        break;
      }
      case Op::pow_int:
        if (s.immediate == 1) {
          mpfi_set(f.c.get(), x->c.get());
          f.n = 0;
          for (std::size_t k = 0; k < x->n; ++k) mpfi_set(f.push(x->dev[k].first), x->dev[k].second.get());
          mpfi_set(f.range.get(), x->range.get());
          break;
        }
        if (!unary(Op::sqr, *x, f)) return false;
        break;
      default:
        if (!unary(s.op, *x, f)) return false;
        break;
    }
    if (!bounded(f.range.get())) return false;
  }
  mpfi_set(out.get(), forms_.back().range.get());
  return true;
}

}  // namespace sliver::check
