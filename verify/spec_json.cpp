#include "verify/spec_json.hpp"

#include <cstdio>
#include <set>
#include <stdexcept>

#include "numerics/decimal.hpp"
#include "numerics/json_input.hpp"

namespace sliver::verify {

using json = Json;

VariableRange read_range(const std::string& name, const json& value) {
  if (!value.is_array() || value.size() != 2)
    throw std::invalid_argument("'" + name + "': expected [lo, hi]");
  const Interval lo = enclose_decimal(decimal_text(value[0], "'" + name + "' lower bound"));
  const Interval hi = enclose_decimal(decimal_text(value[1], "'" + name + "' upper bound"));
  if (lo.lower() > hi.upper()) throw std::invalid_argument("'" + name + "': empty or inverted interval");
  if (!std::isfinite(lo.lower()) || !std::isfinite(hi.upper()))
    throw std::invalid_argument("'" + name + "': bounds must be finite");
  VariableRange r;
  r.name = name;
  r.outer = Interval(lo.lower(), hi.upper(), true);
  r.inner = lo.upper() <= hi.lower() ? Interval(lo.upper(), hi.lower(), true) : empty_interval();
  return r;
}

namespace {

std::string expression_text(const json& value, const std::string& what) {
  if (value.is_string()) return json_decimal_string(value);
  if (value.is_number()) return decimal_text(value, what);
  throw std::invalid_argument(what + ": expected an expression string");
}

const json& require_array(const json& spec, const char* key) {
  const json& v = spec.at(key);
  if (!v.is_array()) throw std::invalid_argument(std::string("'") + key + "' must be an array");
  return v;
}

}  // namespace

void check_variable_name(const std::string& name, std::set<std::string>& seen) {
  if (name.empty()) throw std::invalid_argument("empty variable name");
  const bool identifier = (std::isalpha(static_cast<unsigned char>(name[0])) || name[0] == '_') &&
                          std::all_of(name.begin(), name.end(), [](char c) {
                            return std::isalnum(static_cast<unsigned char>(c)) || c == '_';
                          });
  if (!identifier) throw std::invalid_argument("'" + name + "' is not a valid name");
  if (expr::is_reserved_name(name)) throw std::invalid_argument("'" + name + "' is a reserved name");
  if (!seen.insert(name).second) throw std::invalid_argument("'" + name + "' is defined twice");
}

ItoProblem problem_from_json(const json& spec) {
  if (!spec.is_object()) throw std::invalid_argument("spec must be a JSON object");
  static const std::set<std::string> known = {"states", "exclude", "params", "constants", "drift",
                                              "diffusion", "V", "P", "q", "constraints", "min_width",
                                              "name", "description"};
  require_known_keys(spec, known);
  for (const char* key : {"states", "drift"})
    if (!spec.contains(key)) throw std::invalid_argument(std::string("missing '") + key + "'");
  if (spec.contains("V") == spec.contains("P")) throw std::invalid_argument("give exactly one of 'V' and 'P'");

  ItoProblem p;
  std::set<std::string> names;
  const json& states = spec.at("states");
  if (!states.is_object() || states.empty()) throw std::invalid_argument("'states' must be a non-empty object");
  for (const auto& [name, value] : states.items()) {
    check_variable_name(name, names);
    p.states.push_back(read_range(name, value));
  }
  if (spec.contains("params")) {
    const json& params = spec.at("params");
    if (!params.is_object()) throw std::invalid_argument("'params' must be an object");
    for (const auto& [name, value] : params.items()) {
      check_variable_name(name, names);
      p.params.push_back(read_range(name, value));
    }
  }
  if (spec.contains("constants")) {
    const json& constants = spec.at("constants");
    if (!constants.is_object()) throw std::invalid_argument("'constants' must be an object");
    for (const auto& [name, value] : constants.items()) {
      check_variable_name(name, names);
      p.constants[name] = decimal_text(value, "constant '" + name + "'");
    }
  }
  const std::size_t n = p.states.size();
  if (spec.contains("exclude")) {
    const json& exclude = spec.at("exclude");
    if (!exclude.is_object()) throw std::invalid_argument("'exclude' must be an object");
    for (const auto& [name, value] : exclude.items()) {
      bool is_state = false;
      for (const auto& s : p.states) is_state = is_state || s.name == name;
      if (!is_state) throw std::invalid_argument("exclude: '" + name + "' is not a state");
    }
    for (const auto& s : p.states) {
      if (!exclude.contains(s.name)) throw std::invalid_argument("exclude: missing a range for state '" + s.name + "'");
      const VariableRange r = read_range(s.name, exclude.at(s.name));
      // Written bounds rounded inward give the removed interior; it must lie strictly inside the
      // state range (then every boundary point of the exclude box is covered by kept boxes).
      if (!(r.outer.lower() > s.inner.lower() && r.outer.upper() < s.inner.upper()))
        throw std::invalid_argument("exclude: the range of '" + s.name + "' is not strictly inside the state range");
      ExcludeRange e;
      e.interior = is_empty(r.inner) ? Interval(midpoint(r.outer)) : r.inner;
      e.outer = r.outer;
      p.exclude.push_back(e);
    }
  }
  const json& drift = require_array(spec, "drift");
  if (drift.size() != n)
    throw std::invalid_argument("'drift' has " + std::to_string(drift.size()) + " entries for " + std::to_string(n) + " states");
  for (std::size_t i = 0; i < n; ++i) p.drift.push_back(expression_text(drift[i], "drift[" + std::to_string(i) + "]"));
  if (spec.contains("diffusion")) {
    const json& g = require_array(spec, "diffusion");
    if (g.size() != n)
      throw std::invalid_argument("'diffusion' has " + std::to_string(g.size()) + " rows for " + std::to_string(n) + " states");
    for (std::size_t i = 0; i < n; ++i) {
      if (!g[i].is_array() || g[i].empty() || g[i].size() != g[0].size())
        throw std::invalid_argument("'diffusion' rows must be non-empty arrays of equal length");
      std::vector<std::string> row;
      for (std::size_t k = 0; k < g[i].size(); ++k)
        row.push_back(expression_text(g[i][k], "diffusion[" + std::to_string(i) + "][" + std::to_string(k) + "]"));
      p.diffusion.push_back(std::move(row));
    }
  }
  if (spec.contains("V")) {
    p.lyapunov = expression_text(spec.at("V"), "V");
    // An empty text would read as "no V given" further on (the P form).
    if (p.lyapunov.find_first_not_of(" \t\r\n") == std::string::npos) throw std::invalid_argument("'V' is empty");
  } else {
    const json& m = require_array(spec, "P");
    if (m.size() != n) throw std::invalid_argument("'P' must be " + std::to_string(n) + "x" + std::to_string(n));
    for (std::size_t i = 0; i < n; ++i) {
      if (!m[i].is_array() || m[i].size() != n)
        throw std::invalid_argument("'P' must be square (" + std::to_string(n) + "x" + std::to_string(n) + ")");
      std::vector<std::string> row;
      for (std::size_t j = 0; j < n; ++j) row.push_back(decimal_text(m[i][j], "P[" + std::to_string(i) + "][" + std::to_string(j) + "]"));
      p.lyapunov_matrix.push_back(std::move(row));
    }
    for (std::size_t i = 0; i < n; ++i)
      for (std::size_t j = i + 1; j < n; ++j) {
        const Interval a = enclose_decimal(p.lyapunov_matrix[i][j]), b = enclose_decimal(p.lyapunov_matrix[j][i]);
        if (a.lower() != b.lower() || a.upper() != b.upper())
          throw std::invalid_argument("'P' is not symmetric (P[" + std::to_string(i) + "][" + std::to_string(j) + "])");
      }
  }
  if (spec.contains("q")) {
    const json& q = require_array(spec, "q");
    if (q.size() != n) throw std::invalid_argument("'q' has " + std::to_string(q.size()) + " entries for " + std::to_string(n) + " states");
    for (std::size_t i = 0; i < n; ++i) {
      const std::string t = decimal_text(q[i], "q[" + std::to_string(i) + "]");
      const Interval qi = enclose_decimal(t);
      if (!(qi.lower() >= 0) || !std::isfinite(qi.upper()))
        throw std::invalid_argument("q[" + std::to_string(i) + "] must be finite and >= 0");
      p.rates.push_back(t);
    }
  }
  if (spec.contains("constraints")) {
    const json& c = require_array(spec, "constraints");
    for (std::size_t k = 0; k < c.size(); ++k)
      p.constraints.push_back(expression_text(c[k], "constraints[" + std::to_string(k) + "]"));
  }
  if (spec.contains("min_width")) {
    const double w = enclose_decimal(decimal_text(spec.at("min_width"), "min_width")).upper();
    if (!(w > 0) || !std::isfinite(w)) throw std::invalid_argument("'min_width' must be a positive number");
    p.min_width = w;
  }
  return p;
}

namespace {

// A double as JSON that reads back as exactly that double.
Json exact_number(double v) {
  const std::string shortest = format_double(v);
  const Interval back = enclose_decimal(shortest);
  if (back.lower() == v && back.upper() == v) return Json(v);
  char buf[64];
  std::snprintf(buf, sizeof buf, "%a", v);
  return Json(std::string(buf));
}

Json exact_range(const Interval& x) { return Json::array({exact_number(x.lower()), exact_number(x.upper())}); }

// Decimal text as written: a JSON number when nlohmann reads it back to the same text's double and the
// text is the double itself; otherwise the text as a string (decimal_text accepts both).
Json number_text(const std::string& text) {
  const Interval e = enclose_decimal(text);
  if (e.lower() == e.upper()) return exact_number(e.lower());
  return Json(text);
}

}  // namespace

Json problem_to_json(const ItoProblem& p) {
  Json spec = Json::object();
  spec["states"] = Json::object();
  for (const auto& s : p.states) spec["states"][s.name] = exact_range(s.outer);
  if (!p.exclude.empty()) {
    spec["exclude"] = Json::object();
    for (std::size_t i = 0; i < p.states.size(); ++i) spec["exclude"][p.states[i].name] = exact_range(p.exclude[i].interior);
  }
  if (!p.params.empty()) {
    spec["params"] = Json::object();
    for (const auto& r : p.params) spec["params"][r.name] = exact_range(r.outer);
  }
  if (!p.constants.empty()) {
    spec["constants"] = Json::object();
    for (const auto& [name, text] : p.constants) spec["constants"][name] = number_text(text);
  }
  spec["drift"] = p.drift;
  if (!p.diffusion.empty()) spec["diffusion"] = p.diffusion;
  if (!p.lyapunov.empty()) {
    spec["V"] = p.lyapunov;
  } else {
    Json m = Json::array();
    for (const auto& row : p.lyapunov_matrix) {
      Json r = Json::array();
      for (const auto& v : row) r.push_back(number_text(v));
      m.push_back(r);
    }
    spec["P"] = m;
  }
  if (!p.rates.empty()) {
    Json q = Json::array();
    for (const auto& v : p.rates) q.push_back(number_text(v));
    spec["q"] = q;
  }
  if (!p.constraints.empty()) spec["constraints"] = p.constraints;
  spec["min_width"] = exact_number(p.min_width);
  return spec;
}

}  // namespace sliver::verify
