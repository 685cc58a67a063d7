// IEEE 1788 conformance (ITF1788 libieeep1788 vectors, ../shared/conformance/itf1788/cases.jsonl)
// through the same code path as `sliver eval --batch`: every result must contain the tightest
// interval; the overestimation in ulps is recorded per operation and bounded.
#include <catch2/catch.hpp>

#include <bit>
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
    const Json out = app::evaluate_batch_line(line, cache);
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
