#include "numerics/decimal.hpp"

#include <mpfr.h>

#include <charconv>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace sliver {
namespace {

std::string trimmed(std::string_view text) {
  size_t b = 0, e = text.size();
  while (b < e && (text[b] == ' ' || text[b] == '\t')) ++b;
  while (e > b && (text[e - 1] == ' ' || text[e - 1] == '\t')) --e;
  return std::string(text.substr(b, e - b));
}

// Syntax check: [sign] (digits [. digits] | . digits) [e|E [sign] digits], or hex float, or inf.
bool valid_syntax(const std::string& s) {
  size_t i = 0;
  if (i < s.size() && (s[i] == '+' || s[i] == '-')) ++i;
  std::string rest = s.substr(i);
  if (rest == "inf" || rest == "infinity" || rest == "Inf" || rest == "INF") return true;
  const bool hex = rest.size() > 2 && rest[0] == '0' && (rest[1] == 'x' || rest[1] == 'X');
  if (hex) i += 2;
  auto is_digit = [hex](char c) { return hex ? std::isxdigit(static_cast<unsigned char>(c)) != 0 : (c >= '0' && c <= '9'); };
  size_t digits = 0;
  while (i < s.size() && is_digit(s[i])) { ++i; ++digits; }
  if (i < s.size() && s[i] == '.') {
    ++i;
    while (i < s.size() && is_digit(s[i])) { ++i; ++digits; }
  }
  if (digits == 0) return false;
  if (i < s.size() && (hex ? (s[i] == 'p' || s[i] == 'P') : (s[i] == 'e' || s[i] == 'E'))) {
    ++i;
    if (i < s.size() && (s[i] == '+' || s[i] == '-')) ++i;
    size_t exp_digits = 0;
    while (i < s.size() && s[i] >= '0' && s[i] <= '9') { ++i; ++exp_digits; }
    if (exp_digits == 0) return false;
  }
  return i == s.size();
}

double round_text(const std::string& s, mpfr_rnd_t rnd) {
  NearestRounding nearest;
  mpfr_t v;
  mpfr_init2(v, 53);
  // Base 0: decimal, or hexadecimal with a 0x prefix and a binary 'p' exponent.
  mpfr_strtofr(v, s.c_str(), nullptr, 0, rnd);
  const double d = mpfr_get_d(v, rnd);
  mpfr_clear(v);
  return d;
}

}  // namespace

bool is_number_text(std::string_view text) { return valid_syntax(trimmed(text)); }

Interval enclose_decimal(std::string_view text) {
  const std::string s = trimmed(text);
  if (!valid_syntax(s)) throw std::invalid_argument("not a number: '" + std::string(text) + "'");
  const double lo = round_text(s, MPFR_RNDD);
  const double hi = round_text(s, MPFR_RNDU);
  return Interval(lo, hi, true);
}

double decimal_nearest(std::string_view text) { return round_text(std::string(text), MPFR_RNDN); }

double decimal_lower(std::string_view text) { return enclose_decimal(text).lower(); }
double decimal_upper(std::string_view text) { return enclose_decimal(text).upper(); }

std::string format_double(double v) {
  if (std::isnan(v)) return "nan";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  NearestRounding nearest;
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

std::string format_interval(const Interval& x) {
  if (is_empty(x)) return "empty";
  return "[" + format_double(x.lower()) + ", " + format_double(x.upper()) + "]";
}

}  // namespace sliver
