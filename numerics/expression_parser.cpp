// Text -> Expr: number literals (exact decimal text) and a recursive-descent parser with columns.

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>
#include <string>
#include <unordered_map>
#include <utility>

#include "numerics/decimal.hpp"
#include "numerics/expression.hpp"
#include "numerics/expression_internal.hpp"
#include "numerics/rounding.hpp"

namespace sliver::expr {
namespace detail {
namespace {

bool is_digit(char c) { return c >= '0' && c <= '9'; }
bool is_hex_digit(char c) { return is_digit(c) || (c >= 'a' && c <= 'f') || (c >= 'A' && c <= 'F'); }
bool is_ident_start(char c) { return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || c == '_'; }
bool is_ident_char(char c) { return is_ident_start(c) || is_digit(c); }

const double kPowersOfTen[] = {1e0,  1e1,  1e2,  1e3,  1e4,  1e5,  1e6,  1e7,  1e8,  1e9,  1e10, 1e11,
                               1e12, 1e13, 1e14, 1e15, 1e16, 1e17, 1e18, 1e19, 1e20, 1e21, 1e22};

// A positive decimal D * 10^E (D has no leading or trailing zeros) in canonical text.
std::string canonical_decimal(const std::string& digits, long e) {
  const long len = static_cast<long>(digits.size());
  if (e >= 0) {
    if (len + e <= 21) return digits + std::string(static_cast<std::size_t>(e), '0');
  } else {
    const long point = len + e;  // digits before the decimal point
    if (point > 0) return digits.substr(0, static_cast<std::size_t>(point)) + "." + digits.substr(static_cast<std::size_t>(point));
    if (point > -6) return "0." + std::string(static_cast<std::size_t>(-point), '0') + digits;
  }
  std::string s = digits.substr(0, 1);
  if (len > 1) s += "." + digits.substr(1);
  return s + "e" + std::to_string(e + len - 1);
}

ConstantInfo decimal_info(const std::string& text, const std::string& digits, long e, bool negative) {
  ConstantInfo c;
  c.text = text;
  const std::string positive_text = negative ? text.substr(1) : text;
  double lo, hi, mid;
  if (digits.size() <= 15 && e >= -22 && e <= 22) {
    // D < 10^15 and P = 10^|E| are exact doubles; v = D * P or D / P. q, the product or quotient in
    // whatever rounding mode is current, is within one ulp of v, so its remainder (D - q P, or
    // D P - q) is exactly representable and fma computes it exactly: its sign says on which side of
    // v the double q lies, and comparing the remainders of both neighbours picks the nearest.
    const double d = static_cast<double>(std::stoll(digits));
    const double p = kPowersOfTen[e >= 0 ? e : -e];
    const bool multiply = e >= 0;
    // (v - q) scaled by P (division) or exactly (multiplication): positive when q < v.
    auto excess = [&](double q) { return multiply ? std::fma(d, p, -q) : std::fma(-q, p, d); };
    const double q = multiply ? d * p : d / p;
    const double r = excess(q);
    if (r == 0) {
      lo = hi = mid = q;
    } else {
      const double other = std::nextafter(q, r > 0 ? kInf : -kInf);
      lo = r > 0 ? q : other;
      hi = r > 0 ? other : q;
      const double rq = std::fabs(r), ro = std::fabs(excess(other));
      if (rq != ro) {
        mid = rq < ro ? q : other;
      } else {  // a tie: the neighbour with an even last bit
        std::uint64_t bits;
        std::memcpy(&bits, &q, sizeof bits);
        mid = (bits & 1) == 0 ? q : other;
      }
    }
  } else {
    const Interval enc = enclose_decimal(positive_text);
    lo = enc.lower();
    hi = enc.upper();
    mid = std::clamp(decimal_nearest(positive_text), lo, hi);
  }
  if (negative) {
    c.enclosure = Interval(-hi, -lo, true);
    c.nearest = -mid;
  } else {
    c.enclosure = Interval(lo, hi, true);
    c.nearest = mid;
  }
  return c;
}

}  // namespace

std::size_t scan_number(std::string_view s, std::size_t pos, std::string* problem) {
  std::size_t i = pos;
  const bool hex = i + 1 < s.size() && s[i] == '0' && (s[i + 1] == 'x' || s[i + 1] == 'X');
  auto digit = [hex](char c) { return hex ? is_hex_digit(c) : is_digit(c); };
  if (hex) i += 2;
  std::size_t mantissa_digits = 0;
  while (i < s.size() && digit(s[i])) ++i, ++mantissa_digits;
  if (i < s.size() && s[i] == '.') {
    ++i;
    while (i < s.size() && digit(s[i])) ++i, ++mantissa_digits;
  }
  auto malformed = [&](std::size_t end) {
    while (end < s.size() && (is_ident_char(s[end]) || s[end] == '.')) ++end;
    if (problem) *problem = "malformed number '" + std::string(s.substr(pos, end - pos)) + "'";
    return std::size_t{0};
  };
  if (mantissa_digits == 0) return malformed(i);
  if (i < s.size() && (hex ? (s[i] == 'p' || s[i] == 'P') : (s[i] == 'e' || s[i] == 'E'))) {
    ++i;
    if (i < s.size() && (s[i] == '+' || s[i] == '-')) ++i;
    std::size_t exponent_digits = 0;
    while (i < s.size() && is_digit(s[i])) ++i, ++exponent_digits;
    if (exponent_digits == 0) return malformed(i);
    if (exponent_digits > 7) {
      if (problem) *problem = "exponent out of range in '" + std::string(s.substr(pos, i - pos)) + "'";
      return 0;
    }
  }
  // "2x" or "1.5.3" is not a number followed by something: refuse it as one malformed token.
  if (i < s.size() && (is_ident_char(s[i]) || s[i] == '.')) return malformed(i);
  return i - pos;
}

Expr literal_constant(std::string_view literal, bool negative) {
  const bool hex = literal.size() > 1 && literal[0] == '0' && (literal[1] == 'x' || literal[1] == 'X');
  if (hex) {
    std::string lower(literal);
    std::transform(lower.begin(), lower.end(), lower.begin(), [](char c) { return static_cast<char>(std::tolower(static_cast<unsigned char>(c))); });
    const Interval enc = enclose_decimal(lower);
    if (enc.lower() == enc.upper()) {
      const double v = enc.lower();
      if (v == std::floor(v) && v <= static_cast<double>(kMaxExactInteger)) {
        const auto n = static_cast<std::int64_t>(v);
        return integer_constant(negative ? -n : n);
      }
      char buf[64];
      {
        NearestRounding nearest;
        std::snprintf(buf, sizeof buf, "%a", v);
      }
      lower = buf;
    }
    const std::string text = negative ? "-" + lower : lower;
    return intern_constant(text, [&] {
      ConstantInfo c;
      c.text = text;
      const double mid = std::clamp(decimal_nearest(lower), enc.lower(), enc.upper());
      c.enclosure = negative ? Interval(-enc.upper(), -enc.lower(), true) : enc;
      c.nearest = negative ? -mid : mid;
      return c;
    });
  }
  // Decimal: digits D and exponent E with value D * 10^E, D without leading or trailing zeros.
  std::string digits;
  long e = 0;
  std::size_t i = 0;
  long fraction_digits = 0;
  bool in_fraction = false;
  for (; i < literal.size(); ++i) {
    const char c = literal[i];
    if (c == '.') {
      in_fraction = true;
      continue;
    }
    if (!is_digit(c)) break;
    if (!(digits.empty() && c == '0')) digits += c;
    if (in_fraction) ++fraction_digits;
  }
  if (i < literal.size()) e = std::stol(std::string(literal.substr(i + 1)));  // after 'e'
  if (digits.empty()) return integer_constant(0);
  // Leading zeros were skipped; the fraction digits count includes those after the point.
  e -= fraction_digits;
  while (digits.size() > 1 && digits.back() == '0') {
    digits.pop_back();
    ++e;
  }
  if (e >= 0 && static_cast<long>(digits.size()) + e <= 16) {
    std::int64_t v = std::stoll(digits);
    for (long k = 0; k < e; ++k) v *= 10;
    if (v <= kMaxExactInteger) return integer_constant(negative ? -v : v);
  }
  const std::string text = (negative ? "-" : "") + canonical_decimal(digits, e);
  return intern_constant(text, [&] { return decimal_info(text, digits, e, negative); });
}

}  // namespace detail

namespace {

using detail::is_digit;
using detail::is_ident_char;
using detail::is_ident_start;

Expr constant_from_text(std::string_view text) {
  std::size_t b = 0, e = text.size();
  while (b < e && (text[b] == ' ' || text[b] == '\t')) ++b;
  while (e > b && (text[e - 1] == ' ' || text[e - 1] == '\t')) --e;
  std::string_view t = text.substr(b, e - b);
  bool negative = false;
  if (!t.empty() && (t[0] == '-' || t[0] == '+')) {
    negative = t[0] == '-';
    t.remove_prefix(1);
  }
  std::string problem;
  const std::size_t n = t.empty() ? 0 : detail::scan_number(t, 0, &problem);
  if (n == 0 || n != t.size()) throw ExpressionError("not a number: '" + std::string(text) + "'");
  return detail::literal_constant(t, negative);
}

struct FunctionEntry {
  const char* name;
  Op op;
  int arity;
};

constexpr FunctionEntry kFunctions[] = {
    {"sqr", Op::sqr, 1},         {"sqrt", Op::sqrt, 1},   {"exp", Op::exp, 1},          {"log", Op::log, 1},
    {"sin", Op::sin, 1},         {"cos", Op::cos, 1},     {"tan", Op::tan, 1},          {"atan", Op::atan, 1},
    {"tanh", Op::tanh, 1},       {"abs", Op::abs, 1},     {"sign", Op::sign, 1},        {"sigmoid", Op::sigmoid, 1},
    {"min", Op::min, 2},         {"max", Op::max, 2},     {"pow", Op::pow, 2},          {"spow", Op::spow, 2},
    {"select", Op::select, 3},   {"jump", Op::jump, 1},   {"abs_pow", Op::abs_pow, 2},
};

const FunctionEntry* find_function(std::string_view name) {
  for (const FunctionEntry& f : kFunctions)
    if (name == f.name) return &f;
  return nullptr;
}

constexpr int kMaxNesting = 1000;

class Parser {
 public:
  Parser(std::string_view text, const std::vector<std::string>& variables, const std::map<std::string, std::string>& constants)
      : s_(text), variables_(variables), constants_(constants), variable_nodes_(variables.size(), Expr(nullptr)) {}

  Expr parse() {
    Expr e = expression();
    skip_space();
    if (pos_ < s_.size()) fail(pos_, unexpected(pos_));
    return e;
  }

 private:
  [[noreturn]] void fail(std::size_t at, const std::string& message) const {
    const int column = static_cast<int>(at) + 1;
    throw ExpressionError("column " + std::to_string(column) + ": " + message, column);
  }

  // Describes the token at `at` for an "unexpected ..." message.
  std::string unexpected(std::size_t at) const {
    if (at >= s_.size()) return "unexpected end of expression";
    const char c = s_[at];
    if (is_ident_start(c)) {
      std::size_t e = at;
      while (e < s_.size() && is_ident_char(s_[e])) ++e;
      return "unexpected '" + std::string(s_.substr(at, e - at)) + "'";
    }
    if (is_digit(c) || c == '.') {
      std::size_t e = at;
      while (e < s_.size() && (is_ident_char(s_[e]) || s_[e] == '.')) ++e;
      return "unexpected number '" + std::string(s_.substr(at, e - at)) + "'";
    }
    if (static_cast<unsigned char>(c) < 0x20 || static_cast<unsigned char>(c) >= 0x7f) {
      char buf[16];
      std::snprintf(buf, sizeof buf, "0x%02x", static_cast<unsigned char>(c));
      return std::string("unexpected character ") + buf;
    }
    if (std::string_view("+-*/^(),").find(c) != std::string_view::npos) return std::string("unexpected '") + c + "'";
    return std::string("unexpected character '") + c + "'";
  }

  void skip_space() {
    while (pos_ < s_.size() && (s_[pos_] == ' ' || s_[pos_] == '\t' || s_[pos_] == '\n' || s_[pos_] == '\r')) ++pos_;
  }
  bool accept(char c) {
    skip_space();
    if (pos_ < s_.size() && s_[pos_] == c) {
      ++pos_;
      return true;
    }
    return false;
  }

  struct Nest {
    explicit Nest(Parser& p) : parser(p) {
      if (++parser.depth_ > kMaxNesting) parser.fail(parser.pos_, "expression nested too deeply (limit " + std::to_string(kMaxNesting) + ")");
    }
    ~Nest() { --parser.depth_; }
    Parser& parser;
  };

  // expression := term (('+' | '-') term)*
  Expr expression() {
    Expr e = term();
    for (;;) {
      if (accept('+')) {
        e = e + term();
      } else if (accept('-')) {
        e = e - term();
      } else {
        return e;
      }
    }
  }

  // term := unary (('*' | '/') unary)*
  Expr term() {
    Expr e = unary();
    for (;;) {
      if (accept('*')) {
        e = e * unary();
      } else if (accept('/')) {
        e = e / unary();
      } else {
        return e;
      }
    }
  }

  // unary := ('-' | '+') unary | power
  Expr unary() {
    Nest nest(*this);
    if (accept('-')) return -unary();
    if (accept('+')) return unary();
    return power();
  }

  // power := primary ('^' unary)?      (right associative through unary -> power)
  Expr power() {
    Expr base = primary();
    if (!accept('^')) return base;
    skip_space();
    const std::size_t at = pos_;
    const Expr exponent = unary();
    if (auto n = exponent.integer_value()) {
      if (*n > std::numeric_limits<int>::max() || *n < -std::numeric_limits<int>::max())
        fail(at, "integer exponent " + std::to_string(*n) + " out of range");
      return pow_int(base, static_cast<int>(*n));
    }
    return pow(base, exponent);
  }

  // primary := number | name | name '(' arguments ')' | '(' expression ')'
  Expr primary() {
    Nest nest(*this);
    skip_space();
    if (pos_ >= s_.size()) fail(pos_, "unexpected end of expression");
    const char c = s_[pos_];
    if (is_digit(c) || (c == '.' && pos_ + 1 < s_.size() && is_digit(s_[pos_ + 1]))) {
      std::string problem;
      const std::size_t n = detail::scan_number(s_, pos_, &problem);
      if (n == 0) fail(pos_, problem);
      const std::size_t at = pos_;
      pos_ += n;
      return literal(s_.substr(at, n), at);
    }
    if (is_ident_start(c)) {
      const std::size_t at = pos_;
      while (pos_ < s_.size() && is_ident_char(s_[pos_])) ++pos_;
      const std::string_view name = s_.substr(at, pos_ - at);
      skip_space();
      if (pos_ < s_.size() && s_[pos_] == '(') {
        ++pos_;
        return call(name, at);
      }
      return name_value(name, at);
    }
    if (c == '(') {
      ++pos_;
      Expr e = expression();
      skip_space();
      if (pos_ >= s_.size() || s_[pos_] != ')') fail(pos_, expected_close());
      ++pos_;
      return e;
    }
    fail(pos_, unexpected(pos_));
  }

  std::string expected_close() const {
    if (pos_ >= s_.size()) return "unexpected end of expression (missing ')')";
    return "expected ')', found " + unexpected(pos_).substr(std::string("unexpected ").size());
  }

  Expr literal(std::string_view text, std::size_t at) const {
    try {
      return detail::literal_constant(text, false);
    } catch (const std::exception& e) {
      fail(at, std::string("invalid number: ") + e.what());
    }
  }

  // The first position of `name` among the variables (or npos) and whether it is listed again.
  std::pair<std::size_t, bool> find_variable(std::string_view name) {
    // A scan is fastest for a few variables; a hash index (built on the first lookup) keeps a long
    // list linear in the number of names used, not quadratic.
    if (variables_.size() <= 16) {
      for (std::size_t i = 0; i < variables_.size(); ++i) {
        if (variables_[i] != name) continue;
        for (std::size_t j = i + 1; j < variables_.size(); ++j)
          if (variables_[j] == name) return {i, true};
        return {i, false};
      }
      return {std::string_view::npos, false};
    }
    if (variable_index_.empty()) {
      variable_index_.reserve(variables_.size());
      for (std::size_t i = 0; i < variables_.size(); ++i) {
        auto [it, inserted] = variable_index_.try_emplace(variables_[i], i, false);
        if (!inserted) it->second.second = true;
      }
    }
    const auto it = variable_index_.find(name);
    if (it == variable_index_.end()) return {std::string_view::npos, false};
    return it->second;
  }

  Expr name_value(std::string_view name, std::size_t at) {
    if (const auto [i, twice] = find_variable(name); i != std::string_view::npos) {
      if (twice) fail(at, "variable '" + std::string(name) + "' is listed twice");
      if (!constants_.empty() && constants_.count(std::string(name)))
        fail(at, "'" + std::string(name) + "' is both a variable and a constant");
      if (!variable_nodes_[i].node()) variable_nodes_[i] = variable(static_cast<int>(i), std::string(name));
      return variable_nodes_[i];
    }
    if (!constants_.empty()) {
      auto it = constants_.find(std::string(name));
      if (it != constants_.end()) {
        try {
          return constant_from_text(it->second);
        } catch (const ExpressionError&) {
          fail(at, "constant '" + std::string(name) + "' is not a number: '" + it->second + "'");
        }
      }
    }
    if (name == "pi") return pi_constant();
    if (find_function(name)) fail(at, "'" + std::string(name) + "' is a function: expected '(' after it");
    fail(at, "unknown variable '" + std::string(name) + "'");
  }

  Expr call(std::string_view name, std::size_t at) {
    const FunctionEntry* f = find_function(name);
    if (!f) fail(at, "unknown function '" + std::string(name) + "'");
    Expr args[3] = {Expr(nullptr), Expr(nullptr), Expr(nullptr)};
    std::size_t arg_pos[3] = {0, 0, 0};
    int count = 0;
    skip_space();
    if (pos_ < s_.size() && s_[pos_] == ')') {
      ++pos_;
    } else {
      for (;;) {
        skip_space();
        const std::size_t here = pos_;
        Expr a = expression();
        if (count < 3) {
          args[count] = std::move(a);
          arg_pos[count] = here;
        }
        ++count;
        skip_space();
        if (pos_ < s_.size() && s_[pos_] == ',') {
          ++pos_;
          continue;
        }
        if (pos_ < s_.size() && s_[pos_] == ')') {
          ++pos_;
          break;
        }
        if (pos_ >= s_.size()) fail(pos_, "unexpected end of expression (missing ')')");
        fail(pos_, "expected ',' or ')', found " + unexpected(pos_).substr(std::string("unexpected ").size()));
      }
    }
    if (count != f->arity)
      fail(at, "'" + std::string(name) + "' takes " + std::to_string(f->arity) + (f->arity == 1 ? " argument" : " arguments") +
                   ", got " + std::to_string(count));
    if (f->op == Op::spow && !args[1].is_constant_expression())
      fail(arg_pos[1], "the exponent of 'spow' must be a constant expression");
    return apply(f->op, args, f->arity);
  }

  std::string_view s_;
  std::size_t pos_ = 0;
  int depth_ = 0;
  const std::vector<std::string>& variables_;
  const std::map<std::string, std::string>& constants_;
  std::vector<Expr> variable_nodes_;
  std::unordered_map<std::string_view, std::pair<std::size_t, bool>> variable_index_;
};

}  // namespace

Expr parse_expression(std::string_view text, const std::vector<std::string>& variables,
                      const std::map<std::string, std::string>& constants) {
  return Parser(text, variables, constants).parse();
}

bool is_reserved_name(std::string_view name) { return name == "pi" || find_function(name) != nullptr; }

Expr constant(std::string_view decimal_text) { return constant_from_text(decimal_text); }
Expr constant(const char* decimal_text) { return constant_from_text(decimal_text); }
Expr constant(const std::string& decimal_text) { return constant_from_text(decimal_text); }

}  // namespace sliver::expr
