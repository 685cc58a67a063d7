#include "app/synth_robust_lyap.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <iostream>
#include <map>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

#include "app/subcommands.hpp"
#include "numerics/decimal.hpp"
#include "numerics/json_decimal.hpp"
#include "synthesis/robust_lyapunov.hpp"
#include "verify/spec_json.hpp"

namespace sliver::app {
namespace {

constexpr int kExitNotProved = 20;

struct Parameters {
  std::vector<std::string> names;
  std::vector<Interval> box;
  std::map<std::string, std::string> constants;
};

void check_name(const std::string& name, const std::string& where, std::set<std::string>& seen) {
  try {
    verify::check_variable_name(name, seen);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(where + ": " + e.what());
  }
}

Parameters read_parameters(const Json& spec) {
  Parameters p;
  std::set<std::string> seen;
  if (spec.contains("params")) {
    const Json& params = spec.at("params");
    if (!params.is_object()) throw std::invalid_argument("params: must be an object {name: [lo, hi]}");
    for (const auto& [name, value] : params.items()) {
      check_name(name, "params", seen);
      p.names.push_back(name);
      p.box.push_back(verify::read_range(name, value).outer);
    }
  }
  if (spec.contains("constants")) {
    const Json& constants = spec.at("constants");
    if (!constants.is_object()) throw std::invalid_argument("constants: must be an object {name: number}");
    for (const auto& [name, value] : constants.items()) {
      check_name(name, "constants", seen);
      p.constants[name] = decimal_text(value, "constant '" + name + "'");
    }
  }
  return p;
}

expr::Expr read_entry(const Json& value, const std::string& what, const Parameters& p) {
  std::string text;
  if (value.is_string())
    text = json_decimal_string(value);
  else if (value.is_number())
    text = decimal_text(value, what);
  else
    throw std::invalid_argument(what + ": expected a number or an expression string");
  expr::Expr e;
  try {
    e = expr::parse_expression(text, p.names, p.constants);
  } catch (const expr::ExpressionError& err) {
    throw std::invalid_argument(what + ": " + err.what());
  }
  require_affine(e, static_cast<int>(p.names.size()), what);
  return e;
}

// A list of rows; a flat list is a column (as_column) or a row.
ExprMatrix read_matrix(const Json& value, const std::string& name, const Parameters& p, bool as_column) {
  if (!value.is_array() || value.empty()) throw std::invalid_argument(name + ": expected a matrix (a list of rows)");
  ExprMatrix m;
  if (!value.front().is_array()) {
    for (std::size_t k = 0; k < value.size(); ++k) {
      const expr::Expr e = read_entry(value[k], name + "[" + std::to_string(k) + "]", p);
      if (as_column)
        m.push_back({e});
      else
        (m.empty() ? m.emplace_back() : m.back()).push_back(e);
    }
    return m;
  }
  for (std::size_t i = 0; i < value.size(); ++i) {
    const Json& row = value[i];
    if (row.is_array() && row.empty()) throw std::invalid_argument(name + ": row " + std::to_string(i) + " is empty");
    if (!row.is_array() || row.size() != value.front().size())
      throw std::invalid_argument(name + ": row " + std::to_string(i) + " does not have " +
                                  std::to_string(value.front().size()) + " entries");
    m.emplace_back();
    for (std::size_t j = 0; j < row.size(); ++j)
      m.back().push_back(read_entry(row[j], name + "[" + std::to_string(i) + "][" + std::to_string(j) + "]", p));
  }
  return m;
}

// A solver setting (not part of any claim): the nearest double of the written number.
double nonnegative_number(const Json& value, const std::string& what) {
  const double v = midpoint(json_enclosure(value, what));
  if (!std::isfinite(v) || v < 0.0) throw std::invalid_argument(what + ": must be a finite number >= 0");
  return v;
}

std::string matrix_text(const Eigen::MatrixXd& m) {
  std::string s;
  for (Eigen::Index i = 0; i < m.rows(); ++i) {
    s += "  [";
    for (Eigen::Index j = 0; j < m.cols(); ++j) s += (j ? ", " : "") + format_double(m(i, j));
    s += "]\n";
  }
  return s;
}

}  // namespace

RobustLyapSpecResult solve_robust_lyap_spec(const Json& spec) {
  require_known_keys(spec, {"A", "B", "C", "Q", "params", "constants", "gain_weight", "q_inflation", "name",
                            "description"});
  if (!spec.contains("A")) throw std::invalid_argument("missing field \"A\"");
  if (spec.contains("B") && spec.contains("C"))
    throw std::invalid_argument("B and C: give B (state feedback) or C (observer), not both");
  const Parameters params = read_parameters(spec);
  const ExprMatrix a = read_matrix(spec.at("A"), "A", params, false);
  const std::size_t n = a.size();
  if (a.front().size() != n)
    throw std::invalid_argument("A: must be square (" + std::to_string(n) + " x " + std::to_string(a.front().size()) + ")");
  RobustLyapunovProblem problem;
  problem.a = affine_vertices(a, params.box, "A");
  if (spec.contains("B")) {
    const ExprMatrix b = read_matrix(spec.at("B"), "B", params, true);
    if (b.size() != n) throw std::invalid_argument("B: must have " + std::to_string(n) + " rows");
    problem.b = affine_vertices(b, params.box, "B");
  }
  if (spec.contains("C")) {
    const ExprMatrix c = read_matrix(spec.at("C"), "C", params, false);
    if (c.front().size() != n) throw std::invalid_argument("C: must have " + std::to_string(n) + " columns");
    problem.c = affine_vertices(c, params.box, "C");
  }
  if (spec.contains("Q")) {
    const Json& qv = spec.at("Q");
    if (qv.is_array()) {
      problem.q = json_to_interval_matrix(qv, "Q");
    } else {
      const Interval s = json_enclosure(qv, "Q");
      problem.q = IntervalMatrix::Constant(static_cast<Eigen::Index>(n), static_cast<Eigen::Index>(n), Interval(0.0));
      for (std::size_t i = 0; i < n; ++i) problem.q(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(i)) = s;
    }
  }
  RobustLyapunovOptions options;
  if (spec.contains("gain_weight")) options.gain_weight = nonnegative_number(spec.at("gain_weight"), "gain_weight");
  if (spec.contains("q_inflation")) options.q_inflation = nonnegative_number(spec.at("q_inflation"), "q_inflation");
  if (!(options.q_inflation > 0.0)) throw std::invalid_argument("q_inflation: must be > 0");
  return {robust_lyapunov(problem, options), problem.a.size()};
}

int run_synth_robust_lyap(const Json& spec, bool json) {
  const RobustLyapSpecResult solved = solve_robust_lyap_spec(spec);
  const RobustLyapunovResult& r = solved.result;

  const char* gain_name = r.variant == RobustLyapunovVariant::state_feedback ? "k"
                          : r.variant == RobustLyapunovVariant::observer     ? "H_p"
                                                                             : nullptr;
  const char* variant = r.variant == RobustLyapunovVariant::state_feedback ? "state_feedback"
                        : r.variant == RobustLyapunovVariant::observer     ? "observer"
                                                                           : "lyapunov";
  if (json) {
    Json out = Json::object();
    out["proved"] = r.proved;
    out["status"] = r.status;
    if (!r.reason.empty()) out["reason"] = r.reason;
    out["variant"] = variant;
    out["vertices"] = solved.vertices;
    out["P"] = r.p.size() ? json_from_matrix(r.p) : Json::array();
    if (gain_name) out[gain_name] = r.gain.size() ? json_from_matrix(r.gain) : Json::array();
    out["margin"] = json_from_double(r.margin);
    out["P_min_eigenvalue"] = json_from_double(r.p_min_eigenvalue);
    if (r.worst_vertex >= 0) out["worst_vertex"] = r.worst_vertex;
    out["solver"] = Json{{"name", "DSDP"}, {"status", r.solver_status}, {"iterations", r.solver_iterations}};
    std::cout << dump_json(out) << "\n";
  } else {
    std::string s = std::string("robust-lyap (") + variant + ", " + std::to_string(solved.vertices) +
                    " vertices): " + r.status + (r.reason.empty() ? "" : ": " + r.reason) + "\n";
    if (r.p.size()) s += "P =\n" + matrix_text(r.p);
    if (gain_name && r.gain.size()) s += std::string(gain_name) + " =\n" + matrix_text(r.gain);
    s += "margin: min over vertices of lambda_min(-(F^T P + P F + Q)) >= " + format_double(r.margin) + "\n";
    s += "lambda_min(P) >= " + format_double(r.p_min_eigenvalue) + "\n";
    std::cout << s;
  }
  return r.proved ? kExitOk : kExitNotProved;
}

}  // namespace sliver::app
