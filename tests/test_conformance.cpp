// IEEE 1788 conformance (ITF1788 libieeep1788 vectors, ../shared/conformance/itf1788/cases.jsonl)
// through the same code path as `sliver eval --batch`: every result must contain the tightest
// interval; the overestimation in ulps is recorded per operation and bounded.
#include <catch2/catch.hpp>

#include <algorithm>
#include <bit>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>

#include "app/eval_batch.hpp"
#include "numerics/decimal.hpp"

using namespace sliver;

namespace {

// Position of a double on the number line of doubles (monotone; -0 and +0 coincide).
std::int64_t ordinal(double v) {
  if (v == 0) return 0;
  const auto bits = std::bit_cast<std::int64_t>(v);
  return bits < 0 ? -(bits & 0x7fffffffffffffff) : bits;
}

double bound_value(const Json& b) {
  if (b.is_string()) return b.get<std::string>() == "inf" ? kInf : -kInf;
  return b.get<double>();
}

std::string operation_of(const std::string& expr) {
  if (expr.rfind("pow(", 0) == 0) return "pow";
  if (expr.find('^') != std::string::npos) return "pown";
  const auto paren = expr.find('(');
  if (paren != std::string::npos && paren > 0) return expr.substr(0, paren);
  if (expr == "-(x)") return "neg";
  for (const char* op : {"+", "-", "*", "/"})
    if (expr.find(op) != std::string::npos) return op;
  return expr;
}

}  // namespace

TEST_CASE("ITF1788 conformance: containment and ulps of overestimation") {
  const std::filesystem::path path =
      std::filesystem::path(SLIVER_SOURCE_DIR) / ".." / "shared" / "conformance" / "itf1788" / "cases.jsonl";
  if (!std::filesystem::exists(path)) {
    if (std::getenv("CI")) FAIL("missing " << path.string());
    WARN("skipped: " << path.string() << " not found");
    return;
  }
  std::ifstream in(path);
  app::TapeCache cache;
  std::map<std::string, std::int64_t> worst, worst_inexact;
  std::map<std::string, int> counts, counts_inexact;
  int cases = 0;
  for (std::string line; std::getline(in, line);) {
    if (line.empty()) continue;
    const Json input = parse_json_keeping_decimals(line);
    // The batch reader refuses unknown keys: the case goes in without its "expect" (the last key).
    const auto expect_at = line.rfind(", \"expect\"");
    REQUIRE(expect_at != std::string::npos);
    const Json out = app::evaluate_batch_line(line.substr(0, expect_at) + "}", cache);
    INFO(line << "\n -> " << out.dump());
    REQUIRE_FALSE(out.contains("error"));
    const double expect_lo = decimal_lower(json_decimal_string(input["expect"][0]));
    const double expect_hi = decimal_upper(json_decimal_string(input["expect"][1]));
    REQUIRE(out["interval"].is_array());
    const double lo = bound_value(out["interval"][0]), hi = bound_value(out["interval"][1]);
    REQUIRE(lo <= expect_lo);
    REQUIRE(hi >= expect_hi);
    const std::string op = operation_of(json_decimal_string(input["expr"]));
    const std::int64_t ulps = std::max(ordinal(expect_lo) - ordinal(lo), ordinal(hi) - ordinal(expect_hi));
    // A decimal input that is not a double (13.1) is enclosed by two doubles, which widens any result
    // beyond the expected one (computed from the nearest double): the ulp targets count exact inputs.
    bool exact_input = true;
    for (const auto& [name, range] : input["vars"].items())
      for (const auto& bound : range) {
        const Interval b = enclose_decimal(json_decimal_string(bound));
        exact_input = exact_input && b.lower() == b.upper();
      }
    (exact_input ? worst : worst_inexact)[op] = std::max((exact_input ? worst : worst_inexact)[op], ulps);
    ++(exact_input ? counts : counts_inexact)[op];
    // The affine result must be sound too (it may be wider).
    if (out["affine"].is_array()) {
      REQUIRE(bound_value(out["affine"][0]) <= expect_lo);
      REQUIRE(bound_value(out["affine"][1]) >= expect_hi);
    }
    ++cases;
  }
  REQUIRE(cases > 700);
  std::ostringstream report;
  for (const auto& [op, ulps] : worst) report << op << ": " << counts[op] << " exact-input cases, max " << ulps << " ulps\n";
  for (const auto& [op, ulps] : worst_inexact)
    report << op << ": " << counts_inexact[op] << " decimal-input cases, max " << ulps << " ulps (input enclosure included)\n";
  WARN(report.str());
  // Targets: tightest for the basic operations, at most 4 ulps for the elementary functions.
  for (const char* op : {"+", "-", "*", "/", "sqr", "sqrt", "neg", "abs", "min", "max"}) {
    INFO(op);
    REQUIRE(worst[op] == 0);
  }
  for (const char* op : {"exp", "log", "sin", "cos", "tan", "atan", "tanh", "pow", "pown"}) {
    INFO(op);
    REQUIRE(worst[op] <= 4);
  }
}

namespace {

// An ITL interval literal: "[empty]", "[entire]", "[lo, hi]" with decimal, hex or "infinity" bounds;
// decimal bounds mean the tightest double interval around them.
Interval itl_interval(std::string text) {
  for (char& c : text) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  text.erase(std::remove(text.begin(), text.end(), ' '), text.end());
  REQUIRE(text.size() >= 2);
  const std::string inside = text.substr(1, text.size() - 2);
  if (inside == "empty") return empty_interval();
  if (inside == "entire") return entire_interval();
  const auto comma = inside.find(',');
  REQUIRE(comma != std::string::npos);
  auto bound = [](const std::string& b, bool lower) {
    if (b == "infinity" || b == "+infinity") return kInf;
    if (b == "-infinity") return -kInf;
    return lower ? decimal_lower(b) : decimal_upper(b);
  };
  return Interval(bound(inside.substr(0, comma), true), bound(inside.substr(comma + 1), false), true);
}

// The lines "op A [B] = R;" of one testcase block of the ITL file.
std::vector<std::vector<std::string>> itl_cases(const std::string& testcase, const std::string& op) {
  const std::filesystem::path path = std::filesystem::path(SLIVER_SOURCE_DIR) / ".." / "shared" / "conformance" /
                                     "itf1788" / "libieeep1788_elem.itl";
  std::vector<std::vector<std::string>> cases;
  std::ifstream in(path);
  bool inside = false;
  for (std::string line; std::getline(in, line);) {
    if (line.rfind("testcase " + testcase + " ", 0) == 0) inside = true;
    else if (inside && line.rfind("}", 0) == 0) break;
    else if (inside) {
      const auto start = line.find_first_not_of(' ');
      if (start == std::string::npos || line.compare(start, op.size() + 1, op + " ") != 0) continue;
      std::vector<std::string> intervals;
      for (std::size_t open = line.find('['); open != std::string::npos; open = line.find('[', open + 1))
        intervals.push_back(line.substr(open, line.find(']', open) - open + 1));
      cases.push_back(intervals);
    }
  }
  return cases;
}

bool same_interval(const Interval& a, const Interval& b) {
  if (is_empty(a) || is_empty(b)) return is_empty(a) && is_empty(b);
  return a.lower() == b.lower() && a.upper() == b.upper();
}

}  // namespace

// The batch cases above keep bounded results only; division by intervals touching 0 (rays, the entire
// line, the empty set) is checked here against every case of the ITL division and reciprocal tests,
// and must be the tightest result.
TEST_CASE("ITF1788 division and reciprocal, unbounded and empty results included: tightest") {
  const std::filesystem::path path = std::filesystem::path(SLIVER_SOURCE_DIR) / ".." / "shared" / "conformance" /
                                     "itf1788" / "libieeep1788_elem.itl";
  if (!std::filesystem::exists(path)) {
    if (std::getenv("CI")) FAIL("missing " << path.string());
    WARN("skipped: " << path.string() << " not found");
    return;
  }
  UpwardRounding up;
  const auto div = itl_cases("minimal_div_test", "div");
  REQUIRE(div.size() > 300);
  for (const auto& c : div) {
    REQUIRE(c.size() == 3);
    INFO(c[0] << " / " << c[1] << " = " << c[2]);
    const Interval got = itl_interval(c[0]) / itl_interval(c[1]);
    INFO("got " << format_interval(got));
    REQUIRE(same_interval(got, itl_interval(c[2])));
  }
  const auto recip = itl_cases("minimal_recip_test", "recip");
  REQUIRE(recip.size() > 15);
  for (const auto& c : recip) {
    REQUIRE(c.size() == 2);
    INFO("1 / " << c[0] << " = " << c[1]);
    const Interval got = Interval(1.0) / itl_interval(c[0]);
    INFO("got " << format_interval(got));
    REQUIRE(same_interval(got, itl_interval(c[1])));
  }
}

TEST_CASE("division with a zero bound of the numerator is a ray, not the entire line") {
  UpwardRounding up;
  const Interval a = Interval(-1.0, 0.0) / Interval(0.0, 1.0);
  REQUIRE(a.lower() == -kInf);
  REQUIRE(a.upper() == 0.0);
  const Interval b = Interval(-1.0, 0.0) / Interval(-1.0, 0.0);
  REQUIRE(b.lower() == 0.0);
  REQUIRE(b.upper() == kInf);
  const Interval c = Interval(0.0, 1.0) / Interval(-1.0, 0.0);
  REQUIRE(c.lower() == -kInf);
  REQUIRE(c.upper() == 0.0);
  const Interval d = Interval(0.0, 1.0) / Interval(0.0, 1.0);
  REQUIRE(d.lower() == 0.0);
  REQUIRE(d.upper() == kInf);
  const Interval e = Interval(-1.0, 0.0) / Interval(-1.0, 1.0);
  REQUIRE(e.lower() == -kInf);
  REQUIRE(e.upper() == kInf);
  REQUIRE(is_empty(Interval(0.0) / Interval(0.0)));
  REQUIRE(is_empty(Interval(-1.0, 1.0) / Interval(0.0)));
  const Interval z = Interval(0.0) / Interval(-1.0, 1.0);
  REQUIRE(z.lower() == 0.0);
  REQUIRE(z.upper() == 0.0);
}
