// The evaluation behind `sliver eval`: one expression over a box in interval and/or affine arithmetic,
// and one line of the JSON Lines batch format (issue contract; docs/eval.md):
//   in:  {"id": any, "expr": "...", "vars": {"x": [lo, hi], ...}, "arith": "interval"|"affine"|"both"}
//   out: {"id": same, "interval": [lo, hi], "affine": [lo, hi]}  or  {"id": same, "line": N, "error": "..."}
// Bounds go out as JSON numbers in shortest round-trip form ("inf"/"-inf" as strings, "empty" for the
// empty set), so each printed bound is exactly the outward-rounded computed one.
#pragma once

#include <optional>
#include <string>
#include <unordered_map>
#include <vector>

#include "numerics/json_input.hpp"
#include "numerics/tape.hpp"

namespace sliver::app {

enum class Arithmetic { interval, affine, both };
Arithmetic parse_arithmetic(const std::string& s);

struct Variable {
  std::string name;
  Interval range;
};

// Compiled tapes by expression and variable names: batches often repeat an expression.
class TapeCache {
 public:
  const expr::Tape& get(const std::string& text, const std::vector<std::string>& names);

 private:
  std::unordered_map<std::string, expr::Tape> tapes_;
};

struct Enclosures {
  std::optional<Interval> interval, affine;
};

// [lo, hi] from the enclosures of its two bounds; throws on an empty or inverted range.
Interval checked_range(const std::string& name, const Interval& lo, const Interval& hi);

Enclosures evaluate_enclosures(const expr::Tape& tape, const std::vector<Variable>& vars, Arithmetic arith);
Json interval_json(const Interval& x);
Json enclosures_json(const Enclosures& e);
// One batch line in, one JSON object out (never throws). A bad line (malformed JSON, bytes that are
// not UTF-8, an unknown key, a bad range or expression) gives {"id": ..., "line": N, "error": "..."},
// with "line" only when line_number > 0 (1-based position in the batch).
Json evaluate_batch_line(const std::string& line, TapeCache& cache, std::size_t line_number = 0);
Json error_json(const Json& id, std::size_t line_number, const std::string& message);
// The object as one line of text; never throws (invalid UTF-8 in messages is replaced by U+FFFD).
std::string batch_output_line(const Json& out);

}  // namespace sliver::app
