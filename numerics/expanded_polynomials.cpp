#include "numerics/expanded_polynomials.hpp"

#include <cmath>
#include <map>

#include "numerics/polynomial_form.hpp"
#include "numerics/rounding.hpp"

namespace sliver::expr {

std::optional<ExpandedPolynomials> ExpandedPolynomials::expand(const std::vector<Expr>& outputs, int num_variables,
                                                               std::size_t max_terms) {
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
  // sum_t a_t v_t in one pass, its two rounding errors per term bounded together: with p = a.mid v.mid
  // and s the running sum (both rounded upward), the exact a_t v_t lies within |a.mid| v.rad +
  // (|v.mid| + v.rad) a.rad of a.mid v.mid, which lies within rounding_error(p) of p, and each s
  // within rounding_error(s) of the exact sum of the previous s and p.
  double sum = 0, rad = 0;
  for (std::uint32_t t = begin_[k]; t < begin_[k + 1]; ++t) {
    const MidRad& a = terms_[t].coefficient;
    const MidRad& v = value[terms_[t].monomial];
    const double p = a.mid() * v.mid();
    sum = sum + p;
    const double spread = std::fabs(a.mid()) * v.rad() + (std::fabs(v.mid()) + v.rad()) * a.rad();
    rad = rad + (spread + MidRad::rounding_errors(p, sum));
  }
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
