#include "numerics/expanded_polynomials.hpp"

#include <algorithm>
#include <cmath>
#include <map>

#include "numerics/polynomial_form.hpp"
#include "numerics/rounding.hpp"

namespace sliver::expr {

std::optional<ExpandedPolynomials> ExpandedPolynomials::expand(const std::vector<Expr>& outputs, int num_variables,
                                                               std::size_t max_terms) {
  // sum_terms' error bound holds for at most 2^25 terms per output; beyond that the output is
  // refused like any other that has too many terms.
  max_terms = std::min<std::size_t>(max_terms, std::size_t{1} << 25);
  ExpandedPolynomials p;
  std::map<std::vector<int>, std::uint32_t> index;  // exponents by variable -> monomial
  const std::vector<int> one(static_cast<std::size_t>(num_variables), 0);
  index.emplace(one, 0);
  p.monomials_.push_back({});
  // The monomial's index, made (with its chain of parents) if new: the parent lowers the power of
  // the last variable present by one.
  auto monomial = [&](auto& self, const std::vector<int>& exponents) -> std::uint32_t {
    if (auto it = index.find(exponents); it != index.end()) return it->second;
    std::vector<int> parent = exponents;
    std::size_t v = parent.size();
    while (parent[v - 1] == 0) --v;
    --parent[v - 1];
    const std::uint32_t parent_index = self(self, parent);
    const auto at = static_cast<std::uint32_t>(p.monomials_.size());
    p.monomials_.push_back({parent_index, static_cast<std::uint32_t>(v - 1)});
    index.emplace(exponents, at);
    return at;
  };
  std::vector<std::pair<std::uint32_t, Interval>> terms;
  for (const Expr& e : outputs) {
    const auto expanded = expand_monomials(e, max_terms);
    if (!expanded) return std::nullopt;
    p.begin_.push_back(static_cast<std::uint32_t>(terms.size()));
    for (const MonomialTerm& t : *expanded) {
      std::vector<int> exponents = one;
      for (const auto& [v, k] : t.powers) {
        if (v < 0 || v >= num_variables) return std::nullopt;
        exponents[static_cast<std::size_t>(v)] = k;
      }
      terms.emplace_back(monomial(monomial, exponents), t.coefficient);
    }
  }
  p.begin_.push_back(static_cast<std::uint32_t>(terms.size()));
  UpwardRounding up;  // MidRad::from_interval rounds the radius upward
  for (const auto& [m, c] : terms) p.terms_.push_back({m, MidRad::from_interval(c)});
  for (std::uint32_t k = 0; k + 1 < p.begin_.size(); ++k) {
    // Exact: small integers times powers of 2 (the second a subnormal, made here once: a product
    // that underflows is slow on some CPUs).
    const double terms = static_cast<double>(p.begin_[k + 1] - p.begin_[k]);
    p.error_factors_.push_back({(terms + 2) * 0x1p-51, (2 * terms + 1) * 0x1p-1074});
  }
  const MidRad unit(1.0);  // monomial 0, all that a constant output reads
  for (std::uint32_t k = 0; k + 1 < p.begin_.size(); ++k) {
    bool constant = true;
    for (std::uint32_t t = p.begin_[k]; t < p.begin_[k + 1]; ++t) constant = constant && p.terms_[t].monomial == 0;
    if (constant) p.constants_.emplace_back(k, p.sum_terms(k, &unit));
    else p.varying_.push_back(k);
  }
  return p;
}

bool ExpandedPolynomials::is_constant(std::size_t k) const {
  for (const auto& c : constants_)
    if (c.first == k) return true;
  return false;
}

Interval ExpandedPolynomials::sum_terms(std::size_t k, const MidRad* value) const {
  // sum_t a_t v_t over T terms in one pass, with u = 2^-51 and eta = 2^-1074 bounding an upward
  // rounding's error (below u |result| + eta):
  //  * a_t v_t lies within spread_t = |a.mid| v.rad + (|v.mid| + v.rad) a.rad of a.mid v.mid, and
  //    that within u |p_t| + eta of its rounded p_t;
  //  * with A >= sum |p_t| and s_t the running sum, each |s_t| <= A + E_t, where E_t, the error
  //    accumulated by the sums, satisfies E_t <= E_{t-1} + u (A + E_t) + eta; so
  //    E_T <= T (u A + eta) / (1 - u)^T <= (T + 1)(u A + eta) while 2 T^2 u <= 1 (T <= 2^25; here
  //    T <= max_terms).
  // In all, |sum - exact| <= sum_t spread_t + (T + 2) u A + (2 T + 1) eta: three running sums, one
  // error bound per output instead of one per term.
  const std::uint32_t first = begin_[k], last = begin_[k + 1];
  double sum = 0, magnitude = 0, spread = 0;
  for (std::uint32_t t = first; t < last; ++t) {
    const MidRad& a = terms_[t].coefficient;
    const MidRad& v = value[terms_[t].monomial];
    const double p = a.mid() * v.mid();
    sum = sum + p;
    magnitude = magnitude + std::fabs(p);
    spread = spread + (std::fabs(a.mid()) * v.rad() + (std::fabs(v.mid()) + v.rad()) * a.rad());
  }
  const ErrorFactors& f = error_factors_[k];
  const double rad = spread + (f.relative * magnitude + f.absolute);
  return MidRad(sum, rad).to_interval();
}

void ExpandedPolynomials::evaluate_at(const double* point, Interval* outputs, std::vector<MidRad>& monomials) const {
  monomials.resize(monomials_.size());
  MidRad* value = monomials.data();
  value[0] = MidRad(1.0);
  for (std::size_t i = 1; i < monomials_.size(); ++i)
    value[i] = times_point(value[monomials_[i].parent], point[monomials_[i].variable]);
  for (std::uint32_t k : varying_) outputs[k] = sum_terms(k, value);
  for (const auto& [k, c] : constants_) outputs[k] = c;
}

}  // namespace sliver::expr
