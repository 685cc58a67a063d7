#include "app/eval_batch.hpp"

#include <algorithm>

#include "numerics/json_decimal.hpp"

#include "numerics/affine.hpp"
#include "numerics/decimal.hpp"
#include "numerics/expression.hpp"

namespace sliver::app {

Arithmetic parse_arithmetic(const std::string& s) {
  if (s == "interval") return Arithmetic::interval;
  if (s == "affine") return Arithmetic::affine;
  if (s == "both") return Arithmetic::both;
  throw std::invalid_argument("arith must be interval, affine or both, not '" + s + "'");
}

namespace {

// Deepest nesting of arrays and objects in a JSON text (brackets inside strings do not count); a scan
// of the raw bytes, so that a hostile line is refused before any recursive copy or dump of it.
std::size_t json_nesting_depth(const std::string& text) {
  std::size_t depth = 0, deepest = 0;
  bool in_string = false, escaped = false;
  for (const char c : text) {
    if (in_string) {
      if (escaped) escaped = false;
      else if (c == '\\') escaped = true;
      else if (c == '"') in_string = false;
    } else if (c == '"') {
      in_string = true;
    } else if (c == '[' || c == '{') {
      deepest = std::max(deepest, ++depth);
    } else if ((c == ']' || c == '}') && depth > 0) {
      --depth;
    }
  }
  return deepest;
}

constexpr std::size_t kMaxNesting = 64;

}  // namespace

Interval checked_range(const std::string& name, const Interval& lo, const Interval& hi) {
  if (lo.lower() > hi.upper()) throw std::invalid_argument("variable '" + name + "': empty or inverted interval");
  // An interval is a set of reals: [inf, inf] and [-inf, -inf] contain no number.
  if (lo.lower() == kInf || hi.upper() == -kInf)
    throw std::invalid_argument("variable '" + name + "': [inf, inf] and [-inf, -inf] contain no real number");
  return Interval(lo.lower(), hi.upper(), true);
}

const expr::Tape& TapeCache::get(const std::string& text, const std::vector<std::string>& names) {
  std::string key = text;
  for (const auto& n : names) key += '\n' + n;
  auto it = tapes_.find(key);
  if (it != tapes_.end()) return it->second;
  if (tapes_.size() >= 4096) tapes_.clear();
  expr::Tape tape = expr::Tape::compile({expr::parse_expression(text, names)}, static_cast<int>(names.size()));
  return tapes_.emplace(std::move(key), std::move(tape)).first->second;
}

Enclosures evaluate_enclosures(const expr::Tape& tape, const std::vector<Variable>& vars, Arithmetic arith) {
  thread_local expr::Workspace<Interval> interval_ws;
  thread_local expr::Workspace<Affine> affine_ws;
  Enclosures out;
  UpwardRounding up;
  if (arith != Arithmetic::affine) {
    std::vector<Interval> box(vars.size());
    for (std::size_t i = 0; i < vars.size(); ++i) box[i] = vars[i].range;
    Interval r;
    tape.evaluate(box.data(), &r, interval_ws);
    out.interval = r;
  }
  if (arith != Arithmetic::interval) {
    AffineNoiseScope scope(vars.size() + 1);
    std::vector<Affine> inputs(vars.size());
    for (std::size_t i = 0; i < vars.size(); ++i) inputs[i] = Affine::from_interval(vars[i].range, i + 1);
    Affine r;
    tape.evaluate(inputs.data(), &r, affine_ws);
    out.affine = r.to_interval();
  }
  return out;
}

Json interval_json(const Interval& x) {
  if (is_empty(x)) return "empty";
  return Json::array({json_from_double(x.lower()), json_from_double(x.upper())});
}

Json enclosures_json(const Enclosures& e) {
  Json out = Json::object();
  if (e.interval) out["interval"] = interval_json(*e.interval);
  if (e.affine) out["affine"] = interval_json(*e.affine);
  return out;
}

Json evaluate_batch_line(const std::string& line, TapeCache& cache, std::size_t line_number) {
  Json id = nullptr;
  try {
    if (json_nesting_depth(line) > kMaxNesting)
      throw std::invalid_argument("JSON nested deeper than " + std::to_string(kMaxNesting) + " levels");
    const Json in = parse_json_keeping_decimals(line);
    if (!in.is_object()) throw std::invalid_argument("each line must be a JSON object");
    if (in.contains("id")) id = restore_numbers(in.at("id"));
    require_known_keys(in, {"id", "expr", "vars", "arith"});
    if (!in.contains("expr") || !in.at("expr").is_string() || is_decimal_number(in.at("expr")))
      throw std::invalid_argument("'expr' must be a string");
    Arithmetic arith = Arithmetic::both;
    if (in.contains("arith")) {
      if (!in.at("arith").is_string()) throw std::invalid_argument("'arith' must be a string");
      arith = parse_arithmetic(json_decimal_string(in.at("arith")));
    }
    std::vector<Variable> vars;
    std::vector<std::string> names;
    if (in.contains("vars")) {
      const Json& vs = in.at("vars");
      if (!vs.is_object()) throw std::invalid_argument("'vars' must be an object");
      for (const auto& [name, value] : vs.items()) {
        if (!value.is_array() || value.size() != 2)
          throw std::invalid_argument("variable '" + name + "': expected [lo, hi]");
        const Interval lo = json_enclosure(value[0], "variable '" + name + "'");
        const Interval hi = json_enclosure(value[1], "variable '" + name + "'");
        vars.push_back({name, checked_range(name, lo, hi)});
        names.push_back(name);
      }
    }
    const expr::Tape& tape = cache.get(json_decimal_string(in.at("expr")), names);
    Json out = Json::object();
    out["id"] = id;
    const Json result = enclosures_json(evaluate_enclosures(tape, vars, arith));
    for (const auto& [k, v] : result.items()) out[k] = v;
    return out;
  } catch (const std::exception& e) {
    return error_json(id, line_number, e.what());
  } catch (...) {
    return error_json(id, line_number, "unexpected error");
  }
}

Json error_json(const Json& id, std::size_t line_number, const std::string& message) {
  Json out = Json::object();
  out["id"] = id;
  if (line_number > 0) out["line"] = line_number;
  out["error"] = message;
  return out;
}

std::string batch_output_line(const Json& out) {
  // Messages may quote raw input bytes (a parse error shows what it read): invalid UTF-8 becomes
  // U+FFFD instead of making dump() throw.
  return out.dump(-1, ' ', false, Json::error_handler_t::replace);
}

}  // namespace sliver::app
