#include "check/polynomial_form.hpp"

#include <algorithm>
#include <cstdint>

namespace sliver::check {

namespace {

using expr::Expr;
using expr::Op;

constexpr int kMaxPower = 12;  // x^n with larger n stays an atom

}  // namespace

PolynomialForm::PolynomialForm(const Expr& e, std::size_t num_vars, unsigned long precision, std::size_t max_terms)
    : num_vars_(num_vars), precision_(precision), max_terms_(max_terms), t_(precision), s_(precision),
      lo_(precision), hi_(precision) {
  std::optional<Poly> p = expand(e);
  memo_.clear();
  if (!p || p->size() > max_terms_ || num_vars_ + atoms_.size() > 0xFFFF) return;
  for (auto& [m, c] : *p) terms_.push_back({m, c});
  const std::size_t nz = num_vars_ + atoms_.size();
  partial_.assign(nz, {});
  for (const Term& t : terms_)
    for (std::size_t f = 0; f < t.m.size(); ++f) {
      const auto [index, power] = t.m[f];
      Term d{t.m, Mpfi(precision_)};
      mpfi_mul_ui(d.c.get(), t.c.get(), power);
      if (power == 1) d.m.erase(d.m.begin() + static_cast<long>(f));
      else d.m[f].second = static_cast<std::uint8_t>(power - 1);
      partial_[index].push_back(std::move(d));
    }
  grouped_ = group(terms_);
  for (const auto& list : partial_) grouped_partial_.push_back(group(list));
  atom_values_.emplace(atoms_, precision_);
  std::vector<Expr> derivatives;
  derivative_slot_.assign(atoms_.size(), std::vector<int>(num_vars_, -1));
  for (std::size_t a = 0; a < atoms_.size(); ++a)
    for (std::size_t i = 0; i < num_vars_; ++i)
      if (atoms_[a].depends_on(static_cast<int>(i))) {
        derivative_slot_[a][i] = static_cast<int>(derivatives.size());
        derivatives.push_back(expr::differentiate(atoms_[a], static_cast<int>(i)));
      }
  if (!derivatives.empty()) atom_derivatives_.emplace(derivatives, precision_);
  atom_value_.assign(atoms_.size(), Mpfi(precision_));
  ok_ = true;
}

PolynomialForm::Poly PolynomialForm::atom(const Expr& e) {
  auto [it, fresh] = atom_index_.emplace(e.node(), atoms_.size());
  if (fresh) atoms_.push_back(e);
  Poly p;
  Mpfi one(precision_);
  mpfi_set_ui(one.get(), 1);
  p.emplace(Monomial{{static_cast<std::uint16_t>(num_vars_ + it->second), 1}}, one);
  return p;
}

void PolynomialForm::add_into(Poly& acc, const Poly& b, bool negate) {
  for (const auto& [m, c] : b) {
    auto it = acc.find(m);
    if (it == acc.end()) {
      it = acc.emplace(m, Mpfi(precision_)).first;
      if (negate) mpfi_neg(it->second.get(), c.get());
      else mpfi_set(it->second.get(), c.get());
    } else if (negate) {
      mpfi_sub(it->second.get(), it->second.get(), c.get());
    } else {
      mpfi_add(it->second.get(), it->second.get(), c.get());
    }
  }
}

std::optional<PolynomialForm::Poly> PolynomialForm::multiply(const Poly& a, const Poly& b) {
  if (a.size() * b.size() > 16 * max_terms_) return std::nullopt;
  Poly out;
  Mpfi prod(precision_);
  for (const auto& [ma, ca] : a)
    for (const auto& [mb, cb] : b) {
      Monomial m;
      m.reserve(ma.size() + mb.size());
      std::size_t i = 0, j = 0;
      while (i < ma.size() || j < mb.size()) {
        if (j == mb.size() || (i < ma.size() && ma[i].first < mb[j].first)) m.push_back(ma[i++]);
        else if (i == ma.size() || mb[j].first < ma[i].first) m.push_back(mb[j++]);
        else {
          const int power = ma[i].second + mb[j].second;
          if (power > kMaxPower) return std::nullopt;
          m.emplace_back(ma[i].first, static_cast<std::uint8_t>(power));
          ++i, ++j;
        }
      }
      mpfi_mul(prod.get(), ca.get(), cb.get());
      auto it = out.find(m);
      if (it == out.end()) out.emplace(std::move(m), prod);
      else mpfi_add(it->second.get(), it->second.get(), prod.get());
    }
  if (out.size() > max_terms_) return std::nullopt;
  return out;
}

std::optional<PolynomialForm::Poly> PolynomialForm::expand(const Expr& e) {
  // The derivative DAGs share subexpressions: expand each node once.
  auto it = memo_.find(e.node());
  if (it != memo_.end()) return it->second;
  std::optional<Poly> p = expand_node(e);
  memo_.emplace(e.node(), p);
  return p;
}

std::optional<PolynomialForm::Poly> PolynomialForm::expand_node(const Expr& e) {
  switch (e.op()) {
    case Op::constant: {
      Poly p;
      Mpfi c(precision_);
      enclose_text(c.get(), e.constant_info().text);
      p.emplace(Monomial{}, c);
      return p;
    }
    case Op::variable: {
      Poly p;
      Mpfi one(precision_);
      mpfi_set_ui(one.get(), 1);
      p.emplace(Monomial{{static_cast<std::uint16_t>(e.variable_index()), 1}}, one);
      return p;
    }
    case Op::neg: {
      auto a = expand(e.arg(0));
      if (!a) return std::nullopt;
      for (auto& [m, c] : *a) mpfi_neg(c.get(), c.get());
      return a;
    }
    case Op::add:
    case Op::sub: {
      auto a = expand(e.arg(0));
      if (!a) return std::nullopt;
      auto b = expand(e.arg(1));
      if (!b) return std::nullopt;
      add_into(*a, *b, e.op() == Op::sub);
      if (a->size() > max_terms_) return std::nullopt;
      return a;
    }
    case Op::mul: {
      auto a = expand(e.arg(0));
      if (!a) return std::nullopt;
      auto b = expand(e.arg(1));
      if (!b) return std::nullopt;
      return multiply(*a, *b);
    }
    case Op::sqr: {
      auto a = expand(e.arg(0));
      if (!a) return std::nullopt;
      return multiply(*a, *a);
    }
    case Op::pow_int: {
      const int n = e.exponent();
      if (n < 0 || n > kMaxPower) return atom(e);
      auto a = expand(e.arg(0));
      if (!a) return std::nullopt;
      Poly r;
      Mpfi one(precision_);
      mpfi_set_ui(one.get(), 1);
      r.emplace(Monomial{}, one);
      for (int k = 0; k < n; ++k) {
        auto next = multiply(r, *a);
        if (!next) return std::nullopt;
        r = std::move(*next);
      }
      return r;
    }
    case Op::div: {
      // Division by a constant polynomial whose enclosure excludes 0: multiplication by its inverse.
      auto b = expand(e.arg(1));
      if (b && b->size() == 1 && b->begin()->first.empty() && !mpfi_has_zero(b->begin()->second.get())) {
        auto a = expand(e.arg(0));
        if (!a) return std::nullopt;
        Mpfi inv(precision_);
        mpfi_inv(inv.get(), b->begin()->second.get());
        for (auto& [m, c] : *a) mpfi_mul(c.get(), c.get(), inv.get());
        return a;
      }
      return atom(e);
    }
    default: return atom(e);
  }
}

bool PolynomialForm::evaluate_atoms(const std::vector<Mpfi>& inputs, bool with_derivatives) {
  if (!atoms_.empty()) {
    atom_values_->evaluate(inputs);
    for (std::size_t a = 0; a < atoms_.size(); ++a) {
      if (!atom_values_->valid(a)) return false;
      mpfi_set(atom_value_[a].get(), atom_values_->output(a).get());
    }
  }
  if (with_derivatives && atom_derivatives_) atom_derivatives_->evaluate(inputs);
  return true;
}

std::size_t PolynomialForm::build(Grouped& g, std::vector<const Term*> terms, std::size_t from) {
  // The first variable at or after `from` that some term holds.
  std::size_t var = SIZE_MAX;
  for (const Term* t : terms)
    for (const auto& [index, power] : t->m)
      if (index >= from) {
        var = std::min<std::size_t>(var, index);
        break;
      }
  if (var == SIZE_MAX) {
    GroupNode leaf{0, {}, true, Mpfi(precision_), Mpfi(precision_)};
    mpfi_set_ui(leaf.c.get(), 0);
    for (const Term* t : terms) mpfi_add(leaf.c.get(), leaf.c.get(), t->c.get());
    g.push_back(std::move(leaf));
    return g.size() - 1;
  }
  std::map<int, std::vector<const Term*>> by_power;
  for (const Term* t : terms) {
    int k = 0;
    for (const auto& [index, power] : t->m)
      if (index == var) k = power;
    by_power[k].push_back(t);
  }
  std::vector<std::pair<int, std::size_t>> parts;
  for (auto& [k, group_terms] : by_power) parts.emplace_back(k, build(g, group_terms, var + 1));
  g.push_back(GroupNode{var, std::move(parts), false, Mpfi(precision_), Mpfi(precision_)});
  return g.size() - 1;
}

PolynomialForm::Grouped PolynomialForm::group(const std::vector<Term>& terms) {
  Grouped g;
  std::vector<const Term*> all;
  for (const Term& t : terms) all.push_back(&t);
  build(g, all, 0);
  return g;
}

void PolynomialForm::power(mpfi_srcptr z, int k, Mpfi& out) {
  if (k == 1) {
    mpfi_set(out.get(), z);
    return;
  }
  if (k % 2 == 0) {
    // Even power: of |z|, whose range is [mig, mag], so z^2 over [-1, 1] is [0, 1], not [-1, 1].
    mpfi_abs(out.get(), z);
    mpfr_pow_ui(lo_.get(), &out.get()->left, static_cast<unsigned long>(k), MPFR_RNDD);
    mpfr_pow_ui(hi_.get(), &out.get()->right, static_cast<unsigned long>(k), MPFR_RNDU);
  } else {
    mpfr_pow_ui(lo_.get(), &z->left, static_cast<unsigned long>(k), MPFR_RNDD);
    mpfr_pow_ui(hi_.get(), &z->right, static_cast<unsigned long>(k), MPFR_RNDU);
  }
  mpfi_interv_fr(out.get(), lo_.get(), hi_.get());
}

void PolynomialForm::evaluate_terms(Grouped& g, const std::vector<Mpfi>& inputs, Mpfi& out) {
  if (g.empty()) {
    mpfi_set_ui(out.get(), 0);
    return;
  }
  for (GroupNode& n : g) {
    if (n.leaf) {
      mpfi_set(n.value.get(), n.c.get());
      continue;
    }
    mpfi_srcptr z = n.var < num_vars_ ? inputs[n.var].get() : atom_value_[n.var - num_vars_].get();
    mpfi_set_ui(n.value.get(), 0);
    for (const auto& [k, child] : n.parts) {
      if (k == 0) {
        mpfi_add(n.value.get(), n.value.get(), g[child].value.get());
        continue;
      }
      power(z, k, s_);
      mpfi_mul(t_.get(), s_.get(), g[child].value.get());
      mpfi_add(n.value.get(), n.value.get(), t_.get());
    }
  }
  mpfi_set(out.get(), g.back().value.get());
}

bool PolynomialForm::evaluate(const std::vector<Mpfi>& inputs, Mpfi& out) {
  if (!ok_ || !evaluate_atoms(inputs, false)) return false;
  evaluate_terms(grouped_, inputs, out);
  return !mpfi_nan_p(out.get()) && mpfi_bounded_p(out.get());
}

bool PolynomialForm::evaluate_gradient(const std::vector<Mpfi>& inputs, std::vector<Mpfi>& gradient,
                                       std::vector<char>& valid) {
  valid.assign(num_vars_, 0);
  if (!ok_ || !evaluate_atoms(inputs, true)) return false;
  gradient.assign(num_vars_, Mpfi(precision_));
  std::vector<Mpfi> by_atom(atoms_.size(), Mpfi(precision_));
  for (std::size_t a = 0; a < atoms_.size(); ++a) evaluate_terms(grouped_partial_[num_vars_ + a], inputs, by_atom[a]);
  Mpfi chain(precision_);
  bool any = false;
  for (std::size_t i = 0; i < num_vars_; ++i) {
    evaluate_terms(grouped_partial_[i], inputs, gradient[i]);
    bool ok = true;
    for (std::size_t a = 0; a < atoms_.size() && ok; ++a) {
      const int slot = derivative_slot_[a][i];
      if (slot < 0 || partial_[num_vars_ + a].empty()) continue;
      ok = atom_derivatives_->valid(static_cast<std::size_t>(slot));
      if (!ok) break;
      mpfi_mul(chain.get(), by_atom[a].get(), atom_derivatives_->output(static_cast<std::size_t>(slot)).get());
      mpfi_add(gradient[i].get(), gradient[i].get(), chain.get());
    }
    valid[i] = ok && !mpfi_nan_p(gradient[i].get()) && mpfi_bounded_p(gradient[i].get());
    any = any || valid[i];
  }
  return any;
}

std::optional<unsigned> PolynomialForm::homogeneous_degree() const {
  if (!ok_ || !atoms_.empty()) return std::nullopt;
  std::optional<unsigned> degree;
  for (const Term& t : terms_) {
    if (mpfi_is_zero(t.c.get())) continue;
    unsigned d = 0;
    for (const auto& [index, power] : t.m) d += power;
    if (degree && *degree != d) return std::nullopt;
    degree = d;
  }
  return degree;
}

bool PolynomialForm::is_variable_times(std::size_t i, long numerator, unsigned long denominator) const {
  if (!ok_ || !atoms_.empty() || denominator == 0) return false;
  const Term* only = nullptr;
  for (const Term& t : terms_) {
    if (mpfi_is_zero(t.c.get())) continue;
    if (only) return false;
    only = &t;
  }
  if (!only || only->m.size() != 1 || only->m[0].first != i || only->m[0].second != 1) return false;
  Mpfi scaled(precision_);
  mpfi_mul_ui(scaled.get(), only->c.get(), denominator);  // outward: a point only if exact
  return mpfr_cmp_si(&scaled.get()->left, numerator) == 0 && mpfr_cmp_si(&scaled.get()->right, numerator) == 0;
}

}  // namespace sliver::check
