#include "numerics/polynomial_form.hpp"

#include "numerics/decimal.hpp"
#include "numerics/rounding.hpp"

#include <boost/multiprecision/cpp_int.hpp>

#include <algorithm>
#include <map>
#include <optional>
#include <unordered_map>

namespace sliver::expr {
namespace {

using Rational = boost::multiprecision::cpp_rational;
using boost::multiprecision::cpp_int;

// A factor of a monomial: a variable (id = index) or an opaque subexpression (id = kAtomBase + k).
constexpr int kAtomBase = 1 << 24;
using Monomial = std::vector<std::pair<int, int>>;  // (factor id, exponent > 0), sorted by id
using Polynomial = std::map<Monomial, Rational>;

struct TooLarge {};

// The exact rational value of a decimal or hex constant, if it is one.
std::optional<Rational> rational_value(const ConstantInfo& c) {
  if (c.is_pi) return std::nullopt;
  if (c.is_integer) return Rational(c.integer);
  if (c.enclosure.lower() == c.enclosure.upper()) return Rational(c.enclosure.lower());  // exact double
  // Decimal text: [-]digits[.digits][e[+-]digits]
  const std::string& t = c.text;
  std::size_t i = 0;
  bool negative = false;
  if (i < t.size() && (t[i] == '-' || t[i] == '+')) negative = t[i++] == '-';
  cpp_int mantissa = 0;
  long exponent = 0;
  bool digits = false;
  for (; i < t.size() && std::isdigit(static_cast<unsigned char>(t[i])); ++i, digits = true) mantissa = mantissa * 10 + (t[i] - '0');
  if (i < t.size() && t[i] == '.') {
    for (++i; i < t.size() && std::isdigit(static_cast<unsigned char>(t[i])); ++i, digits = true) {
      mantissa = mantissa * 10 + (t[i] - '0');
      --exponent;
    }
  }
  if (!digits) return std::nullopt;
  if (i < t.size() && (t[i] == 'e' || t[i] == 'E')) {
    ++i;
    bool eneg = false;
    if (i < t.size() && (t[i] == '-' || t[i] == '+')) eneg = t[i++] == '-';
    long e = 0;
    for (; i < t.size() && std::isdigit(static_cast<unsigned char>(t[i])); ++i) {
      e = e * 10 + (t[i] - '0');
      if (e > 100000) return std::nullopt;
    }
    exponent += eneg ? -e : e;
  }
  if (i != t.size() || exponent > 4000 || exponent < -4000) return std::nullopt;
  Rational r(mantissa);
  const cpp_int scale = boost::multiprecision::pow(cpp_int(10), static_cast<unsigned>(std::abs(exponent)));
  r = exponent >= 0 ? r * Rational(scale) : r / Rational(scale);
  return negative ? Rational(-r) : r;
}

class Expander {
 public:
  explicit Expander(std::size_t max_terms) : max_terms_(max_terms) {}

  const Polynomial& expand(const Expr& e) {
    auto it = memo_.find(e.id());
    if (it != memo_.end()) return it->second;
    Polynomial p = compute(e);
    if (p.size() > max_terms_) throw TooLarge{};
    return memo_.emplace(e.id(), std::move(p)).first->second;
  }

  const std::vector<Expr>& atoms() const { return atoms_; }
  const Expr& variable_node(int index) const { return variables_.at(index); }

 private:
  static Polynomial constant(const Rational& r) {
    Polynomial p;
    if (r != 0) p[{}] = r;
    return p;
  }
  Polynomial factor(int id) {
    Polynomial p;
    p[{{id, 1}}] = 1;
    return p;
  }
  Polynomial atom(const Expr& e) {
    for (std::size_t k = 0; k < atoms_.size(); ++k)
      if (atoms_[k] == e) return factor(kAtomBase + static_cast<int>(k));
    atoms_.push_back(e);
    return factor(kAtomBase + static_cast<int>(atoms_.size() - 1));
  }
  static Polynomial add(const Polynomial& a, const Polynomial& b, int sign) {
    Polynomial r = a;
    for (const auto& [m, c] : b) {
      Rational& v = r[m];
      v += sign > 0 ? c : Rational(-c);
      if (v == 0) r.erase(m);
    }
    return r;
  }
  Polynomial multiply(const Polynomial& a, const Polynomial& b) {
    Polynomial r;
    for (const auto& [ma, ca] : a) {
      for (const auto& [mb, cb] : b) {
        Monomial m;
        std::size_t i = 0, j = 0;
        while (i < ma.size() || j < mb.size()) {
          if (j == mb.size() || (i < ma.size() && ma[i].first < mb[j].first)) m.push_back(ma[i++]);
          else if (i == ma.size() || mb[j].first < ma[i].first) m.push_back(mb[j++]);
          else {
            m.emplace_back(ma[i].first, ma[i].second + mb[j].second);
            ++i;
            ++j;
          }
        }
        Rational& v = r[m];
        v += ca * cb;
        if (v == 0) r.erase(m);
        if (r.size() > max_terms_) throw TooLarge{};
      }
    }
    return r;
  }

  Polynomial compute(const Expr& e) {
    switch (e.op()) {
      case Op::constant: {
        if (auto r = rational_value(e.constant_info())) return constant(*r);
        return atom(e);
      }
      case Op::variable:
        variables_.emplace(e.variable_index(), e);
        return factor(e.variable_index());
      case Op::neg: return add({}, expand(e.arg(0)), -1);
      case Op::add: return add(expand(e.arg(0)), expand(e.arg(1)), 1);
      case Op::sub: return add(expand(e.arg(0)), expand(e.arg(1)), -1);
      case Op::mul: {
        const Polynomial a = expand(e.arg(0));
        return multiply(a, expand(e.arg(1)));
      }
      case Op::sqr: {
        const Polynomial a = expand(e.arg(0));
        return multiply(a, a);
      }
      case Op::pow_int: {
        const int n = e.exponent();
        if (n < 0 || n > 12) return atom(e);
        Polynomial result = constant(1);
        const Polynomial base = expand(e.arg(0));
        for (int k = 0; k < n; ++k) result = multiply(result, base);
        return result;
      }
      case Op::div: {
        // Division by an exact nonzero rational constant stays polynomial.
        if (e.arg(1).is_constant()) {
          if (auto r = rational_value(e.arg(1).constant_info()); r && *r != 0) {
            return multiply(expand(e.arg(0)), constant(Rational(1) / *r));
          }
        }
        return atom(e);
      }
      default: return atom(e);
    }
  }

  std::size_t max_terms_;
  std::unordered_map<const void*, Polynomial> memo_;
  std::vector<Expr> atoms_;
  std::map<int, Expr> variables_;
};

Expr rational_constant(const Rational& r) {
  const cpp_int num = boost::multiprecision::numerator(r), den = boost::multiprecision::denominator(r);
  // A finite decimal when the denominator is 2^a 5^b: exact text.
  cpp_int d = den;
  unsigned twos = 0, fives = 0;
  while (d % 2 == 0) { d /= 2; ++twos; }
  while (d % 5 == 0) { d /= 5; ++fives; }
  if (d == 1) {
    const unsigned k = std::max(twos, fives);
    const cpp_int scaled = num * (boost::multiprecision::pow(cpp_int(10), k) / den);
    if (k == 0) return constant(scaled.str());
    return constant(scaled.str() + "e-" + std::to_string(k));
  }
  return constant(num.str()) / constant(den.str());
}

}  // namespace

Expr collect_polynomial(const Expr& e, const std::vector<bool>& main_variables, std::size_t max_terms) {
  try {
    Expander expander(max_terms);
    const Polynomial poly = expander.expand(e);
    auto factor_expr = [&](int id, int power) {
      const Expr base = id >= kAtomBase ? expander.atoms()[static_cast<std::size_t>(id - kAtomBase)]
                                        : expander.variable_node(id);
      return power == 1 ? base : pow_int(base, power);
    };
    auto is_main = [&](int id) {
      if (id >= kAtomBase) {
        // An opaque factor belongs with the main variables if it depends on any of them.
        const Expr& a = expander.atoms()[static_cast<std::size_t>(id - kAtomBase)];
        for (std::size_t v = 0; v < main_variables.size(); ++v)
          if (main_variables[v] && a.depends_on(static_cast<int>(v))) return true;
        return false;
      }
      return static_cast<std::size_t>(id) < main_variables.size() && main_variables[static_cast<std::size_t>(id)];
    };
    // Group the terms by their main monomial.
    std::map<Monomial, std::vector<std::pair<Monomial, Rational>>> groups;
    for (const auto& [m, c] : poly) {
      Monomial main, rest;
      for (const auto& f : m) (is_main(f.first) ? main : rest).push_back(f);
      groups[main].emplace_back(rest, c);
    }
    Expr result = constant(0L);
    for (const auto& [main, terms] : groups) {
      Expr coefficient = constant(0L);
      for (const auto& [rest, c] : terms) {
        Expr term = rational_constant(c);
        for (const auto& [id, power] : rest) term = term * factor_expr(id, power);
        coefficient = coefficient + term;
      }
      Expr monomial = constant(1L);
      for (const auto& [id, power] : main) monomial = monomial * factor_expr(id, power);
      result = result + monomial * coefficient;
    }
    return result;
  } catch (const TooLarge&) {
    return e;
  }
}

std::optional<std::vector<MonomialTerm>> expand_monomials(const Expr& e, std::size_t max_terms) {
  try {
    Expander expander(max_terms);
    const Polynomial poly = expander.expand(e);
    std::vector<MonomialTerm> terms;
    terms.reserve(poly.size());
    for (const auto& [m, c] : poly) {
      MonomialTerm t;
      for (const auto& [id, power] : m) {
        if (id >= kAtomBase) return std::nullopt;  // an opaque factor
        t.powers.emplace_back(id, power);
      }
      const cpp_int num = boost::multiprecision::numerator(c), den = boost::multiprecision::denominator(c);
      const Interval n = enclose_decimal(num.str()), d = enclose_decimal(den.str());
      UpwardRounding up;
      t.coefficient = den == 1 ? n : n / d;
      terms.push_back(std::move(t));
    }
    return terms;
  } catch (const TooLarge&) {
    return std::nullopt;
  }
}

}  // namespace sliver::expr
