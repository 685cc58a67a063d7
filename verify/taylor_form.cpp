#include "verify/taylor_form.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <string>
#include <stdexcept>

#include "numerics/polynomial_form.hpp"

namespace sliver::verify {

namespace {

constexpr double kInfinity = std::numeric_limits<double>::infinity();

// sup over e in [0, r] of a e + 1/2 h e^2, rounded upward (finite a, h, r with r >= 0). Every step
// is monotone in the operand that is itself an upper bound, so upward rounding keeps it one.
double one_sided_sup(double a, double h, double r) {
  if (h >= 0) return std::max(0.0, a * r + h * r * r * 0.5);  // convex: an end of the side
  if (a <= 0) return 0.0;                                     // decreasing from e = 0
  // Concave with its vertex at e* = a / |h| > 0. When a >= |h| r (checked with |h| r rounded up,
  // so it holds exactly), e* >= r and the parabola increases on the whole side.
  if (a >= -h * r) return a * r + h * r * r * 0.5;
  return a * a / -h * 0.5;  // the vertex value a^2 / (2 |h|), an upper bound wherever e* lies
}

// Straddle products: the extremes of [-m, p] [-m', p'] are the largest product of unlike signs (below
// 0) and of like signs (above 0). Every product is rounded upward (the caller's UpwardRounding
// scope), so each magnitude stays an upper bound.
// NaN: with finite coefficients (TaylorForm::bound checks) a product is NaN only as 0 times an
// overflowed bound, whose true factor is finite: the true product is 0, below the other candidate of
// its max (>= 0, see below), so std::max may keep either.
inline Straddle operator*(const Straddle& x, const Straddle& y) {
  return {std::max(x.m * y.p, x.p * y.m), std::max(x.m * y.m, x.p * y.p)};
}
// a [-m, p] for any interval a = [l, h]: its corners are -l m, l p, -h m, h p, and since l <= h the
// extremes are min(l p, -h m) and max(-l m, h p). It holds 0 too. One of -l, h is >= 0, and its
// product, an upper bound of its corner, is the larger of each pair whenever the other factor is < 0
// (then that product is <= 0): so each max is an upper bound.
inline Straddle operator*(const Interval& a, const Straddle& x) {
  const double minus_l = -a.lower(), h = a.upper();
  return {std::max(minus_l * x.p, h * x.m), std::max(minus_l * x.m, h * x.p)};
}

double binomial(int n, int k) {
  double b = 1;
  for (int i = 1; i <= k; ++i) b = b * (n - k + i) / i;  // exact: small integers
  return b;
}

// weights(degree)[j * kWeightStride + k] = C(j, k) / C(degree, k) enclosed (k <= j <= degree), made
// once (inside the caller's upward-rounding scope). One lookup per bound, not per weight: the
// table's initialisation guard is checked once.
constexpr int kWeightStride = TaylorForm::kMaxOrder + 1;
const Interval* bernstein_weights(int degree) {
  constexpr int K = kWeightStride;
  static const std::vector<Interval> table = [] {
    std::vector<Interval> t(K * K * K, Interval(0.0));
    for (int d = 1; d < K; ++d)
      for (int j = 0; j <= d; ++j)
        for (int k = 0; k <= j; ++k) t[(d * K + j) * K + k] = Interval(binomial(j, k)) / Interval(binomial(d, k));
    return t;
  }();
  return &table[degree * K * K];
}

// Pascal's rule along the first axis of the (K + 1) x (K + 1) table u (u[k1 * (K + 1) + k0]), or
// of its first row only, and with `both` along the second axis too: afterwards each entry is
// sum_j C(k0, j0) C(k1, j1) times the entry j before (f[k] += f[k - 1] for k = K .. i, i = 1 .. K).
// Sums of upper bounds rounded upward stay upper bounds.
template <int K>
void pascal_rule(double* u, bool both) {
  constexpr int S = K + 1;
  for (int row = 0; row < (both ? S : 1); ++row) {
    double* f = u + row * S;
    for (int i = 1; i <= K; ++i)
      for (int k = K; k >= i; --k) f[k] += f[k - 1];
  }
  if (!both) return;
  for (int i = 1; i <= K; ++i)
    for (int k = K; k >= i; --k)
      for (int j = 0; j < S; ++j) u[k * S + j] += u[(k - 1) * S + j];
}

}  // namespace

double parabola_sup(double a_lo, double a_hi, double h, double minus, double plus) {
  if (!std::isfinite(a_lo) || !std::isfinite(a_hi) || !std::isfinite(h) || !std::isfinite(minus) ||
      !std::isfinite(plus))
    return kInfinity;
  // d >= 0 is worst with the largest slope, d = -e <= 0 with the smallest.
  return std::max(one_sided_sup(a_hi, h, plus), one_sided_sup(-a_lo, h, minus));
}

double bernstein_sup(const Interval* coefficients, int degree, double s) {
  if (!(s >= 0) || !std::isfinite(s) || degree < 1 || degree > TaylorForm::kMaxOrder) return kInfinity;
  if (s == 0) return 0.0;
  // q(s u) = sum_k c_k u^k on u in [0, 1] with c_k = a_k s^k; its Bernstein coefficients are
  // b_j = sum_{k <= j} C(j, k) / C(degree, k) c_k, and q lies below max_j b_j (b_0 = q(0) = 0).
  // Only upper bounds are needed, so each is one upward-rounded product of doubles (the CPU rounds
  // upward here) instead of an interval product: sup (a s^k) is a.hi times an upper bound of s^k when
  // a.hi >= 0, else times a lower bound; sup (w c) over a positive weight w is w.hi c.hi or w.lo c.hi.
  std::array<double, TaylorForm::kMaxOrder + 1> c_hi;
  double power_hi = 1.0, minus_power_lo = -1.0;  // s^k <= power_hi, s^k >= -minus_power_lo
  for (int k = 1; k <= degree; ++k) {
    const Interval& a = coefficients[k - 1];
    if (is_empty(a)) return kInfinity;
    power_hi *= s;
    minus_power_lo *= s;  // rounded up: -minus_power_lo is rounded down
    const double hi = a.upper();
    c_hi[k] = hi >= 0 ? hi * power_hi : hi * -minus_power_lo;
  }
  double best = 0.0;
  const Interval* weights = bernstein_weights(degree);
  for (int j = 1; j <= degree; ++j) {
    double b = 0.0;
    for (int k = 1; k <= j; ++k) {
      const Interval& w = weights[j * kWeightStride + k];
      b += c_hi[k] >= 0 ? w.upper() * c_hi[k] : w.lower() * c_hi[k];
    }
    if (std::isnan(b)) return kInfinity;
    best = std::max(best, b);
  }
  return best;
}

namespace {

// Every nonzero derivative D^a f of order 1..order of f (a polynomial), each multi-index made once:
// from a parent whose variables are all <= the one differentiated (x0 x1 from x0, never from x1).
// A derivative of order `order` that is not constant goes to box_outputs (taken over the box, in its
// normal form) unless `exact_only`, which then fails; so do more than max_terms derivatives.
template <class TermT>
bool enumerate_derivatives(const expr::Expr& f, int n, int order, std::size_t max_terms, bool exact_only,
                           std::vector<TermT>& terms, std::vector<expr::Expr>& center_outputs,
                           std::vector<expr::Expr>& box_outputs) {
  struct Pending {
    TermT term;
    expr::Expr derivative;
    int last = 0;  // largest variable in the multi-index
  };
  const std::vector<bool> all(static_cast<std::size_t>(n), true);
  std::vector<Pending> level{{TermT{}, f, 0}};
  for (int k = 1; k <= order && !level.empty(); ++k) {
    std::vector<Pending> next;
    for (const Pending& p : level) {
      for (int j = p.last; j < n; ++j) {
        expr::Expr d = expr::differentiate(p.derivative, j);
        if (d.is_zero()) continue;
        // Of order K and not constant: f has degree > K, and D^a f is taken over the box, where
        // its normal form is tighter. Point values need no normal form (and making it costs).
        const bool over_box = k == order && !d.is_constant_expression();
        if (over_box) {
          if (exact_only) return false;
          d = expr::collect_polynomial(d, all);
          if (d.is_zero()) continue;
        }
        Pending q{p.term, d, j};
        TermT& t = q.term;
        if (t.count > 0 && t.variable[t.count - 1] == j) {
          ++t.exponent[t.count - 1];
        } else {
          t.variable[t.count] = static_cast<std::uint16_t>(j);
          t.exponent[t.count] = 1;
          ++t.count;
        }
        t.factorial *= t.exponent[t.count - 1];
        t.at_center = !over_box;
        std::vector<expr::Expr>& outputs = t.at_center ? center_outputs : box_outputs;
        t.output = static_cast<std::uint32_t>(outputs.size());
        outputs.push_back(d);
        terms.push_back(t);
        if (terms.size() > max_terms) return false;
        next.push_back(std::move(q));
      }
    }
    level = std::move(next);
  }
  return true;
}

}  // namespace

TaylorForm::TaylorForm(const expr::Expr& f, std::size_t num_variables, TaylorFormOptions options,
                       const std::vector<expr::Expr>& constraints)
    : n_(num_variables) {
  // A term stores its variables as 16-bit indices.
  if (num_variables > std::numeric_limits<std::uint16_t>::max())
    throw std::invalid_argument("Taylor form: more than 65535 variables");
  const int n = static_cast<int>(num_variables);
  std::vector<expr::Expr> center_outputs, box_outputs;
  for (int order = std::min(options.max_order, kMaxOrder); order >= 2; --order) {
    terms_.clear();
    center_outputs.clear();
    box_outputs.clear();
    if (!enumerate_derivatives(f, n, order, options.max_terms, false, terms_, center_outputs, box_outputs)) continue;
    order_ = order;
    break;
  }
  if (order_ == 0) throw std::invalid_argument("Taylor form: too many derivatives for order 2");
  exact_ = box_outputs.empty();
  // The constraints of degree <= K, expanded at the same point: h_k itself, then its derivatives.
  std::vector<std::vector<Term>> constraint_terms;
  for (std::size_t k = 0; k < constraints.size() && exact_; ++k) {
    std::vector<Term> terms;
    std::vector<expr::Expr> outputs{constraints[k]}, unused;
    if (!enumerate_derivatives(constraints[k], n, order_, options.max_terms, true, terms, outputs, unused)) continue;
    Multiplier m;
    m.value_output = static_cast<std::uint32_t>(center_outputs.size());
    for (Term& t : terms) t.output += m.value_output;  // after h_k itself, in the shared tape
    center_outputs.insert(center_outputs.end(), outputs.begin(), outputs.end());
    multipliers_.push_back(m);
    constraint_terms.push_back(std::move(terms));
  }
  center_polynomials_ = expr::ExpandedPolynomials::expand(center_outputs, n);
  if (!center_polynomials_) center_tape_ = expr::Tape::compile(center_outputs, n);
  value_polynomial_ = expr::ExpandedPolynomials::expand({f}, n);
  box_tape_ = expr::Tape::compile(box_outputs, n);
  num_center_outputs_ = center_outputs.size();
  num_box_outputs_ = box_outputs.size();
  // The slots: the terms, the constraints' multi-indices, then every multi-index reached from one by
  // dropping variables (where a fixed side's powers go when the form is restricted to a face).
  std::map<std::string, int> index;  // exponents by variable, one char each
  auto key = [&](const Term& t) {
    std::string k(num_variables, '\0');
    for (int v = 0; v < t.count; ++v) k[t.variable[v]] = static_cast<char>(t.exponent[v]);
    return k;
  };
  slots_ = terms_;
  for (std::size_t t = 0; t < slots_.size(); ++t) index.emplace(key(slots_[t]), static_cast<int>(t));
  for (std::size_t m = 0; m < multipliers_.size(); ++m) {
    for (const Term& t : constraint_terms[m]) {
      const auto [it, inserted] = index.emplace(key(t), static_cast<int>(slots_.size()));
      if (inserted) {
        Term slot = t;
        slot.has_output = false;
        slots_.push_back(slot);
      }
      multipliers_[m].terms.push_back({static_cast<std::uint32_t>(it->second), t.output});
    }
  }
  for (std::size_t t = 0; t < slots_.size(); ++t) {  // slots_ grows inside the loop
    for (int v = 0; v < slots_[t].count; ++v) {
      Term r;
      for (int w = 0; w < slots_[t].count; ++w) {
        if (w == v) continue;
        r.variable[r.count] = slots_[t].variable[w];
        r.exponent[r.count] = slots_[t].exponent[w];
        ++r.count;
      }
      int target = -1;  // the constant
      if (r.count > 0) {
        const auto [it, inserted] = index.emplace(key(r), static_cast<int>(slots_.size()));
        if (inserted) {
          r.has_output = false;
          slots_.push_back(r);
        }
        target = it->second;
      }
      slots_[t].dropped[v] = target;
    }
  }
  for (std::size_t s = 0; s < slots_.size(); ++s) {
    const Term& t = slots_[s];
    for (int v = 0; v < t.count; ++v) {
      SlopeTerm st;
      st.slot = static_cast<std::uint32_t>(s);
      st.variable = t.variable[v];
      st.factor = t.exponent[v];
      Term lowered;  // the multi-index with d_v's exponent one less
      for (int w = 0; w < t.count; ++w) {
        const int e = w == v ? t.exponent[w] - 1 : t.exponent[w];
        if (e == 0) continue;
        lowered.variable[lowered.count] = t.variable[w];
        lowered.exponent[lowered.count] = static_cast<std::uint8_t>(e);
        ++lowered.count;
      }
      if (lowered.count > 0) {
        const auto it = index.find(key(lowered));
        if (it == index.end()) throw std::logic_error("Taylor form: a slope term's monomial is not a slot");
        st.monomial = it->second;
      }
      slope_terms_.push_back(st);
    }
  }
  occurrences_.assign(num_variables, {});
  for (std::size_t s = 0; s < slots_.size(); ++s)
    for (int v = 0; v < slots_[s].count; ++v)
      occurrences_[slots_[s].variable[v]].push_back({static_cast<std::uint32_t>(s), v});
  // The slots by number of variables, so that each slot's monomial follows the one it extends.
  for (std::size_t s = 0; s < slots_.size(); ++s) monomial_order_.push_back(static_cast<std::uint32_t>(s));
  std::stable_sort(monomial_order_.begin(), monomial_order_.end(),
                   [&](std::uint32_t a, std::uint32_t b) { return slots_[a].count < slots_[b].count; });
  // Grouped by variable (slot order kept within each), so that each slope is summed in registers.
  std::stable_sort(slope_terms_.begin(), slope_terms_.end(),
                   [](const SlopeTerm& a, const SlopeTerm& b) { return a.variable < b.variable; });
  slope_begin_.assign(num_variables + 1, 0);
  for (const SlopeTerm& st : slope_terms_) ++slope_begin_[st.variable + 1];
  for (std::size_t i = 0; i < num_variables; ++i) slope_begin_[i + 1] += slope_begin_[i];
  univariate_.assign(num_variables * (order_ + 1), -1);
  for (std::size_t t = 0; t < slots_.size(); ++t) {
    if (slots_[t].count == 1)
      univariate_[slots_[t].variable[0] * (order_ + 1) + slots_[t].exponent[0]] = static_cast<int>(t);
    else
      mixed_.push_back(t);
  }
  UpwardRounding up;
  for (Term& t : slots_) t.inverse_factorial = Interval(1.0) / Interval(t.factorial);
  constant_slot_.assign(slots_.size(), 0);
  constant_base_.assign(slots_.size(), Interval(0.0));
  if (center_polynomials_) {
    // Their enclosure at any point is the one evaluate_at writes at every point.
    std::vector<Interval> outputs(num_center_outputs_);
    std::vector<MidRad> monomials;
    const std::vector<double> origin(n_, 0.0);
    center_polynomials_->evaluate_at(origin.data(), outputs.data(), monomials);
    for (std::size_t s = 0; s < slots_.size(); ++s) {
      const Term& t = slots_[s];
      if (!t.has_output || !t.at_center || !center_polynomials_->is_constant(t.output)) continue;
      constant_slot_[s] = 1;
      constant_base_[s] = divided_by_factorial(t, outputs[t.output]);
    }
  }
}

Interval TaylorForm::divided_by_factorial(const Term& t, const Interval& derivative) {
  return t.factorial == 1 ? derivative : derivative * t.inverse_factorial;
}

bool TaylorForm::load(const Box& box, const std::vector<double>& center, Scratch& scratch) const {
  const std::size_t n = n_;
  if (box.size() != n || center.size() != n) return false;
  for (std::size_t i = 0; i < n; ++i)
    if (!(box[i].upper() - center[i] >= 0) || !(center[i] - box[i].lower() >= 0)) return false;
  scratch.base.resize(slots_.size());
  scratch.center_out.resize(num_center_outputs_);
  scratch.box_out.resize(num_box_outputs_);
  if (center_polynomials_) {
    center_polynomials_->evaluate_at(center.data(), scratch.center_out.data(), scratch.monomials);
  } else if (!scratch.center_out.empty()) {
    scratch.point.resize(n);
    for (std::size_t i = 0; i < n; ++i) scratch.point[i] = Interval(center[i]);
    center_tape_.evaluate(scratch.point.data(), scratch.center_out.data(), scratch.center_ws);
  }
  if (!scratch.box_out.empty()) box_tape_.evaluate(box.data(), scratch.box_out.data(), scratch.box_ws);
  for (std::size_t s = 0; s < slots_.size(); ++s) {
    const Term& t = slots_[s];
    if (!t.has_output) {
      scratch.base[s] = Interval(0.0);
      continue;
    }
    if (constant_slot_[s]) {
      scratch.base[s] = constant_base_[s];
      continue;
    }
    const Interval& d = t.at_center ? scratch.center_out[t.output] : scratch.box_out[t.output];
    scratch.base[s] = divided_by_factorial(t, d);
  }
  return true;
}

std::size_t TaylorForm::center_cost() const {
  return center_polynomials_ ? center_polynomials_->num_terms() : center_tape_.num_instructions();
}

bool TaylorForm::value_at(const std::vector<double>& point, Interval& out, Scratch& scratch) const {
  if (!value_polynomial_ || point.size() != n_) return false;
  value_polynomial_->evaluate_at(point.data(), &out, scratch.monomials);
  return true;
}

double TaylorForm::upper_bound(const Box& box, const std::vector<double>& center, const Interval& center_value,
                               Scratch& scratch, std::vector<Interval>* gradient) const {
  if (is_empty(center_value) || !load(box, center, scratch)) return kInfinity;
  scratch.coefficient = scratch.base;
  return bound(box, center, center_value, scratch, true, gradient);
}

double TaylorForm::region_upper_bound(const Box& box, const std::vector<double>& center,
                                      const Interval& center_value, Scratch& scratch,
                                      std::vector<Interval>* gradient) const {
  if (is_empty(center_value) || !load(box, center, scratch)) return kInfinity;
  // G = F - lambda h_k into scratch.coefficient; returns G(c) enclosed.
  auto make_g = [&](const Multiplier* m, double lambda) {
    scratch.coefficient = scratch.base;
    if (!m) return center_value;
    const Interval l(lambda);
    for (const auto& [slot, output] : m->terms) {
      const Term& t = slots_[slot];
      const Interval& d = scratch.center_out[output];
      scratch.coefficient[slot] -= l * divided_by_factorial(t, d);
    }
    return center_value - l * scratch.center_out[m->value_output];
  };
  double best = bound(box, center, make_g(nullptr, 0), scratch, true, gradient);
  if (best < 0) return best;
  for (const Multiplier& m : multipliers_) {
    // The first multiplier from the gradients at c: at a maximum of F on the boundary h_k = 0,
    // grad F = lambda grad h_k with lambda >= 0, and G = F - lambda h_k is stationary there.
    double dot = 0, norm = 0;
    for (const auto& [slot, output] : m.terms) {
      const Term& t = slots_[slot];
      if (t.count != 1 || t.exponent[0] != 1) continue;
      const double g_h = midpoint(scratch.center_out[output]), g_f = midpoint(scratch.base[slot]);
      dot += g_f * g_h;
      norm += g_h * g_h;
    }
    double lambda = norm > 0 ? dot / norm : 0.0;
    if (!(lambda > 0) || !std::isfinite(lambda)) continue;
    // Then larger ones (a larger multiplier makes G more concave, which the vertex bounds reward)
    // while the bound can still fall below 0. It is convex in lambda (a sum of suprema of functions
    // affine in lambda), so its slope between two tries bounds how much it can fall further; once
    // it grows it has passed its minimum. Any lambda >= 0 is sound: this only picks one.
    const double last = lambda * std::pow(kMultiplierStep, kMultiplierTries - 1);
    double previous = kInfinity, previous_lambda = 0;
    for (int attempt = 0; attempt < kMultiplierTries && std::isfinite(lambda); ++attempt, lambda *= kMultiplierStep) {
      const Interval constant = make_g(&m, lambda);
      if (is_empty(constant)) break;
      const double u = bound(box, center, constant, scratch, true);
      best = std::min(best, u);
      if (best < 0) return best;
      if (!(u < previous)) break;
      if (std::isfinite(previous)) {
        const double slope = (previous - u) / (lambda - previous_lambda);
        if (!(u - slope * (last - lambda) < 0)) break;
      }
      previous = u;
      previous_lambda = lambda;
    }
  }
  return best;
}

double TaylorForm::bound(const Box& box, const std::vector<double>& center, const Interval& center_value,
                         Scratch& scratch, bool tensor, std::vector<Interval>* gradient) const {
  const std::size_t n = n_;
  // Per-call storage lives in the caller's scratch, so that one compiled form is shared read-only.
  std::vector<Interval>& side_ = scratch.side;
  std::vector<double>& extra_ = scratch.extra;
  std::vector<unsigned char>& fixed_ = scratch.fixed;
  std::vector<Interval>& slope_ = scratch.slope;
  std::vector<Interval>& coefficient_ = scratch.coefficient;
  std::vector<Straddle>& straddles_ = scratch.straddles;
  std::vector<Straddle>& monomials_ = scratch.monomial_straddles;
  side_.resize(n);
  extra_.resize(n);
  fixed_.resize(n);
  slope_.resize(n);
  straddles_.resize(n * (order_ + 1));
  monomials_.resize(slots_.size());
  // The Straddle products below need finite coefficients (and a NaN bound must not be dropped).
  for (const Interval& a : coefficient_)
    if (!(std::isfinite(a.lower()) && std::isfinite(a.upper()))) return kInfinity;
  Interval constant = center_value;
  for (std::size_t i = 0; i < n; ++i) {
    const double plus = box[i].upper() - center[i];  // rounded up: >= the true extent
    const double minus = center[i] - box[i].lower();
    side_[i] = Interval(-minus, plus, true);
    fixed_[i] = false;
  }
  // Monotone sides (only where the expansion is F itself, so that its derivative is F's): where
  // dF/dx_i has a sign on the box, sup F is on one face; d_i is fixed there and its powers move into
  // the coefficients of the other monomials, which keeps their sign (a d_i d_j becomes the slope
  // a d_i of d_j, added to the slope of d_j). Repeated while a round fixes a side.
  const int K = order_;
  auto make_powers = [&] {
    for (std::size_t i = 0; i < n; ++i) {
      Straddle* q = &straddles_[i * (K + 1)];
      q[0] = Straddle{0.0, 1.0};  // unused: every product term has exponents >= 1
      // The hull of d_i^e and 0 (a free side holds 0, so this is the power's range itself): with
      // [-m, p] that hull for d_i, [-m^e, p^e] for odd e and [0, max(m, p)^e] for even e, the
      // magnitudes' powers rounded upward. A fixed side's powers are not read here: its monomials'
      // coefficients were moved and are 0.
      const double m = std::max(0.0, -side_[i].lower()), p = std::max(0.0, side_[i].upper()), r = std::max(m, p);
      double m_e = 1, p_e = 1, r_e = 1;
      for (int e = 1; e <= K; ++e) {
        m_e *= m;
        p_e *= p;
        r_e *= r;
        q[e] = e % 2 == 1 ? Straddle{m_e, p_e} : Straddle{0.0, r_e};
      }
    }
    // Each slot's monomial d^a over the sides: the one without its last variable times that
    // variable's power (the same products, in the same order, as a product along the variables).
    for (std::uint32_t s : monomial_order_) {
      const Term& t = slots_[s];
      const Straddle& last = straddles_[t.variable[t.count - 1] * (K + 1) + t.exponent[t.count - 1]];
      monomials_[s] = t.count == 1 ? last : monomials_[t.dropped[t.count - 1]] * last;
    }
  };
  auto power = [&](std::size_t i, int e) -> const Straddle& { return straddles_[i * (K + 1) + e]; };
  // Made once: fixing a side changes only that side's powers, and every monomial in a fixed side has
  // coefficient 0 from then on (its coefficient moved to the monomial without it), so none of them is
  // read again.
  make_powers();
  for (int round = 0; exact_ && round < 3; ++round) {
    // dF/dd_i = the coefficient of d_i + terms with powers of the sides, each holding 0 (their sum
    // too).
    for (std::size_t i = 0; i < n; ++i) {
      if (fixed_[i]) continue;
      Interval linear(0.0);
      Straddle rest;
      for (std::uint32_t k = slope_begin_[i]; k < slope_begin_[i + 1]; ++k) {
        const SlopeTerm& st = slope_terms_[k];
        const Interval& a = coefficient_[st.slot];
        if (a.lower() == 0 && a.upper() == 0) continue;
        if (st.monomial < 0) {
          linear += st.factor == 1 ? a : a * Interval(static_cast<double>(st.factor));
          continue;
        }
        const Straddle& g = monomials_[st.monomial];
        const double factor = st.factor;  // a small integer: exact
        const Straddle term = a * Straddle{g.m * factor, g.p * factor};
        rest.m += term.m;
        rest.p += term.p;
      }
      slope_[i] = linear + Interval(-rest.m, rest.p, true);  // NaN: empty, no sign
    }
    if (round == 0 && gradient) gradient->assign(slope_.begin(), slope_.end());  // nothing fixed yet
    bool changed = false;
    for (std::size_t i = 0; i < n; ++i) {
      if (fixed_[i] || is_empty(slope_[i]) || width(box[i]) == 0) continue;
      const bool up = slope_[i].lower() >= 0, down = slope_[i].upper() <= 0;
      if (!up && !down) continue;
      // d_i on the face: hi - c or lo - c, enclosed.
      const Interval at = (up ? Interval(box[i].upper()) : Interval(box[i].lower())) - Interval(center[i]);
      std::array<Interval, kMaxOrder + 1> at_power;
      for (int e = 1; e <= K; ++e) at_power[e] = e == 1 ? at : pow_int(at, e);
      fixed_[i] = true;
      side_[i] = at;
      changed = true;
      for (const auto& [s, v] : occurrences_[i]) {
        Interval& a = coefficient_[s];
        if (a.lower() == 0 && a.upper() == 0) continue;  // moves nothing
        const Term& t = slots_[s];
        const Interval moved = a * at_power[t.exponent[v]];
        if (t.dropped[v] < 0) constant += moved;
        else coefficient_[t.dropped[v]] += moved;
        a = Interval(0.0);
      }
    }
    if (!changed) break;
  }
  for (std::size_t i = 0; i < n; ++i) {
    if (fixed_[i]) side_[i] = Interval(0.0);  // its powers are in the other coefficients now
    extra_[i] = 0;
  }
  // The one-variable parts: p_i(d) = sum_k a_ik d^k, with `extra` added to a_i2.
  auto univariate_sup = [&](std::size_t i, double extra) {
    std::array<Interval, kMaxOrder> a, reflected;
    int degree = extra > 0 ? 2 : 0;
    for (int k = 1; k <= K; ++k) {
      const int t = univariate_[i * (K + 1) + k];
      a[k - 1] = t < 0 ? Interval(0.0) : coefficient_[t];
      if (t >= 0 && !(a[k - 1].lower() == 0 && a[k - 1].upper() == 0)) degree = std::max(degree, k);
    }
    if (degree == 0) return 0.0;
    if (extra > 0) a[1] += Interval(extra);
    for (int k = 1; k <= degree; ++k) reflected[k - 1] = k % 2 == 1 ? -a[k - 1] : a[k - 1];
    const double plus = side_[i].upper(), minus = -side_[i].lower();
    // p_i(d) on [0, plus] and, with d = -e, on e in [0, minus].
    double sup = std::max(bernstein_sup(a.data(), degree, plus), bernstein_sup(reflected.data(), degree, minus));
    // Or the exact maximum of the quadratic part plus the higher powers' interval bounds.
    if (degree >= 2 && !is_empty(a[0]) && !is_empty(a[1])) {
      double other = parabola_sup(a[0].lower(), a[0].upper(), 2 * a[1].upper(), minus, plus);
      for (int k = 3; k <= degree; ++k) other += (a[k - 1] * power(i, k)).p;
      if (!std::isnan(other)) sup = std::min(sup, other);
    }
    return sup;
  };
  // Mixed terms by interval products (an even power of a side holding 0 is >= 0). A product term
  // a d_i d_j is also bounded by |a| (w d_i^2 + d_j^2 / w) / 2 for any w > 0 (w = r_j / r_i: equal
  // at the corners), which moves it into the curvature of p_i and p_j: where those are concave with
  // their vertex inside the side, that is tighter than the constant |a| r_i r_j.
  double pairs = 0, others = 0;
  bool absorbed = false;
  for (std::size_t m : mixed_) {
    const Term& t = slots_[m];
    const Interval& a = coefficient_[m];
    if (a.lower() == 0 && a.upper() == 0) continue;
    // Every side holds 0 now (fixed ones are [0, 0]), so the product is a Straddle; its upper bound is p.
    const double product_upper = (a * monomials_[m]).p;
    if (t.count == 2 && t.exponent[0] == 1 && t.exponent[1] == 1) {
      pairs += product_upper;
      const std::size_t i = t.variable[0], j = t.variable[1];
      const double r_i = mag(side_[i]), r_j = mag(side_[j]);
      if (r_i > 0 && r_j > 0 && !is_empty(a)) {
        const double w = r_j / r_i;
        extra_[i] += mag(a) * w * 0.5;
        extra_[j] += mag(a) / w * 0.5;
        absorbed = true;
      } else {
        others += product_upper;
      }
    } else {
      others += product_upper;
    }
  }
  double kept = constant.upper() + others + pairs;
  double moved = constant.upper() + others;
  for (std::size_t i = 0; i < n; ++i) {
    const double sup = univariate_sup(i, 0.0);
    kept += sup;
    moved += absorbed ? (extra_[i] > 0 ? univariate_sup(i, extra_[i]) : sup) : 0.0;
  }
  double bound = absorbed ? std::min(kept, moved) : kept;
  if (std::isnan(bound) || std::isnan(kept)) bound = kInfinity;
  if (tensor && !(bound < 0)) bound = std::min(bound, tensor_bernstein_sup(constant, scratch, bound));
  return bound;
}

double TaylorForm::tensor_bernstein_sup(const Interval& constant, Scratch& scratch, double cutoff) const {
  // The sides still free (fixed sides are [0, 0] now: their monomials vanish).
  std::array<std::size_t, kTensorMaxVariables> free{};
  int nf = 0;
  std::vector<int>& axis = scratch.axis;
  axis.assign(n_, -1);
  for (std::size_t i = 0; i < n_; ++i) {
    if (scratch.side[i].lower() == 0 && scratch.side[i].upper() == 0) continue;
    if (nf == kTensorMaxVariables) return kInfinity;
    axis[i] = nf;
    free[nf++] = i;
  }
  if (nf == 0) return kInfinity;
  const int K = order_, stride = K + 1;
  std::size_t size = 1;
  for (int a = 0; a < nf; ++a) size *= stride;
  // Only upper bounds are needed below (see there): of each coefficient and of its negation (an odd
  // power of a negative half flips its sign), summed rounded upward.
  constexpr std::size_t kMaxSize = (kMaxOrder + 1) * (kMaxOrder + 1);
  std::array<double, kMaxSize> plus{}, minus{}, U{};
  if (is_empty(constant)) return kInfinity;
  plus[0] = constant.upper();
  minus[0] = -constant.lower();
  for (std::size_t s = 0; s < slots_.size(); ++s) {
    const Interval& a = scratch.coefficient[s];
    if (a.lower() == 0 && a.upper() == 0) continue;
    if (is_empty(a)) return kInfinity;
    const Term& t = slots_[s];
    std::size_t at = 0;
    bool vanishes = false;
    for (int v = 0; v < t.count; ++v) {
      const int ax = axis[t.variable[v]];
      if (ax < 0) {
        vanishes = true;
        break;
      }
      at += ax == 0 ? t.exponent[v] : t.exponent[v] * static_cast<std::size_t>(stride);
    }
    if (vanishes) continue;
    plus[at] += a.upper();
    minus[at] += -a.lower();
  }
  // The box is cut at the center into 2^free orthants, each [0, r] or [-r, 0] along a free side;
  // there d = +-r u with u in [0, 1], and the polynomial in u lies below the largest of its
  // Bernstein coefficients of degree K per side (the subdivision property: no larger than those of
  // the whole box, and no Taylor shift is needed). With c~ the coefficients in u divided by
  // C(K, k) per side, b_j = sum_k C(j, k) c~_k is a sum with positive integer weights, made by
  // Pascal's rule with additions only. Only upper bounds are needed from there on, so each is one
  // double rounded upward (the CPU rounds upward here): sup c~ first, then sums of those.
  static_assert(kTensorMaxVariables == 2, "the orthant loops below are written for two sides");
  // r^k / C(K, k) per side and half (0: [0, r], 1: [-r, 0]), enclosed in [-minus_lo, hi]; the
  // sides beyond nf scale by 1 (an axis with one entry).
  std::array<std::array<std::array<double, kMaxOrder + 1>, 2>, 2> scale_hi, scale_minus_lo;
  const Interval* weights = bernstein_weights(K);  // weights[k * kWeightStride + k] = 1 / C(K, k)
  for (int a = 0; a < 2; ++a) {
    for (int h = 0; h < 2; ++h) {
      const double r = a >= nf ? 1.0 : h == 0 ? scratch.side[free[a]].upper() : -scratch.side[free[a]].lower();
      double hi = 1.0, minus_lo = -1.0;
      for (int k = 0; k <= K; ++k) {
        if (k > 0) {
          hi *= r;
          minus_lo *= r;  // rounded up: -minus_lo is rounded down
        }
        const Interval& inverse = weights[k * kWeightStride + k];
        scale_hi[a][h][k] = hi * inverse.upper();
        scale_minus_lo[a][h][k] = minus_lo * inverse.lower();
      }
    }
  }
  const int top1 = nf == 2 ? K : 0;  // the last index along the second axis
  double sup = -kInfinity;
  // The orthant the gradient at the center points into first: it is the likeliest to hold the
  // maximum, and one orthant at or above the cutoff ends the search.
  unsigned first = 0;
  for (int a = 0; a < nf; ++a) {
    const int slot = univariate_[free[a] * stride + 1];
    if (slot >= 0 && scratch.coefficient[slot].upper() < 0) first |= 1u << a;
  }
  for (unsigned count = 0; count < (1u << nf); ++count) {
    const unsigned orthant = count ^ first;
    const unsigned h0 = orthant & 1u, h1 = (orthant >> 1) & 1u;
    // A half of length 0 is the center, which the other half holds.
    if (scale_hi[0][h0][1] == 0 || (nf == 2 && scale_hi[1][h1][1] == 0)) continue;
    for (int k1 = 0; k1 <= top1; ++k1) {
      for (int k0 = 0; k0 <= K; ++k0) {
        const std::size_t idx = static_cast<std::size_t>(k0 + stride * k1);
        // sup (e q) over e <= e_hi (e = c or -c) and the positive scale q in [q_lo, q_hi].
        const bool negate = (((h0 & static_cast<unsigned>(k0)) ^ (h1 & static_cast<unsigned>(k1))) & 1u) != 0;
        const double e_hi = negate ? minus[idx] : plus[idx];
        if (e_hi == 0 && (negate ? plus[idx] : minus[idx]) == 0) {
          U[idx] = 0;  // a zero coefficient
          continue;
        }
        const double q_hi = scale_hi[0][h0][k0] * scale_hi[1][h1][k1];
        const double q_lo = -(scale_minus_lo[0][h0][k0] * -scale_minus_lo[1][h1][k1]);
        U[idx] = e_hi >= 0 ? e_hi * q_hi : e_hi * q_lo;
      }
    }
    static_assert(kMaxOrder == 4, "one case per order 2 .. kMaxOrder");
    switch (K) {
      case 2: pascal_rule<2>(U.data(), nf == 2); break;
      case 3: pascal_rule<3>(U.data(), nf == 2); break;
      default: pascal_rule<4>(U.data(), nf == 2); break;
    }
    bool nan = false;
    for (std::size_t idx = 0; idx < size; ++idx) {
      nan |= std::isnan(U[idx]);
      sup = std::max(sup, U[idx]);
    }
    if (nan) return kInfinity;
    if (!(sup < cutoff)) return kInfinity;
  }
  return sup;
}

bool TaylorStep::enclose_alone(const Box& box, const std::vector<double>& center, const Interval& center_value,
                               Interval& value, std::vector<Interval>& gradient) {
  tried_ = false;
  if (!compiled() || !compiled_->exact() || is_empty(center_value) || !(center_value.upper() < 0)) return false;
  gradient.clear();  // bound() fills it unless it gives up first
  const double u = region_ && compiled_->num_multipliers() > 0
                       ? compiled_->region_upper_bound(box, center, center_value, scratch_, &gradient)
                       : compiled_->upper_bound(box, center, center_value, scratch_, &gradient);
  if (gradient.size() != box.size()) return false;
  tried_ = true;
  value = Interval(-kInfinity, std::max(-kInfinity, u), true);  // u may be NaN-free +inf: the whole line
  return true;
}

bool TaylorStep::prefer_alone(std::size_t natural_instructions) {
  return compiled() && compiled_->exact() && compiled_->center_cost() <= natural_instructions;
}

const TaylorForm* SharedTaylorForm::get() const {
  std::call_once(once_, [&] {
    try {
      // Expanding and compiling makes decimal constants, which needs round-to-nearest.
      NearestRounding nearest;
      form_ = std::make_unique<const TaylorForm>(f_, num_variables_, TaylorFormOptions{}, constraints_);
    } catch (const std::invalid_argument&) {
      form_.reset();  // too many derivatives: the step stays off
    }
  });
  return form_.get();
}

TaylorStep::TaylorStep(std::shared_ptr<const SharedTaylorForm> form, bool eligible, bool region)
    : form_(std::move(form)), eligible_(eligible && form_ != nullptr), region_(region) {}

bool TaylorStep::compiled() {
  if (!eligible_) return false;
  if (!compiled_) {
    compiled_ = form_->get();
    eligible_ = compiled_ != nullptr;
  }
  return eligible_;
}

bool TaylorStep::value_at(const std::vector<double>& point, Interval& out) {
  return compiled() && compiled_->value_at(point, out, scratch_);
}

void TaylorStep::refine(const Box& box, const std::vector<double>& center, const Interval& center_value,
                        Interval& value) {
  tried_ = false;
  if (!eligible_ || is_empty(value) || value.upper() < 0 || is_empty(center_value) || !(center_value.upper() < 0))
    return;
  // The form's bound u_t lies above F(c) too; on the polynomial conditions measured (the scaling
  // family n = 2..6, Van der Pol) it never shrank the excess u - F(c) of the bound known so far
  // below 0.22 of it when it proved the box. A proof that needs more than kReach-fold is not tried.
  const double at_center = center_value.upper();
  if (value.upper() - at_center > kReach * -at_center) return;
  if (!compiled()) return;
  tried_ = true;
  const double u = region_ && compiled_->num_multipliers() > 0
                       ? compiled_->region_upper_bound(box, center, center_value, scratch_)
                       : compiled_->upper_bound(box, center, center_value, scratch_);
  if (u < value.upper()) value = Interval(value.lower(), std::max(value.lower(), u), true);
}

}  // namespace sliver::verify
