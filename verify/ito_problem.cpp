#include "verify/ito_problem.hpp"

#include <stdexcept>

#include "numerics/polynomial_form.hpp"
#include "verify/positive_definite.hpp"
#include "verify/region_contractor.hpp"
#include "verify/taylor_form.hpp"

namespace sliver::verify {

std::vector<std::string> ItoProblem::variable_names() const {
  std::vector<std::string> names;
  for (const auto& s : states) names.push_back(s.name);
  for (const auto& p : params) names.push_back(p.name);
  return names;
}

namespace {

expr::Expr parse_in(const ItoProblem& problem, const std::string& text, const std::string& what) {
  try {
    return expr::parse_expression(text, problem.variable_names(), problem.constants);
  } catch (const std::exception& e) {
    throw std::invalid_argument(what + ": " + e.what());
  }
}

// Counts the occurrences of each variable in the tree that the DAG stands for (a shared
// subexpression counts once per use); false as soon as one occurs twice or the walk exceeds its budget.
bool each_variable_once(const expr::Expr& e, std::vector<int>& count, std::size_t& budget) {
  if (e.is_constant_expression()) return true;
  if (budget == 0) return false;
  --budget;
  if (e.is_variable()) return ++count[static_cast<std::size_t>(e.variable_index())] <= 1;
  for (int i = 0; i < e.num_args(); ++i)
    if (!each_variable_once(e.arg(i), count, budget)) return false;
  return true;
}

}  // namespace

expr::Expr lyapunov_expression(const ItoProblem& problem) {
  const std::size_t n = problem.states.size();
  if (!problem.lyapunov.empty()) return parse_in(problem, problem.lyapunov, "V");
  const auto& p = problem.lyapunov_matrix;
  expr::Expr v = expr::constant(0L);
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t j = 0; j < n; ++j) {
      const expr::Expr xi = expr::variable(static_cast<int>(i), problem.states[i].name);
      const expr::Expr xj = expr::variable(static_cast<int>(j), problem.states[j].name);
      const expr::Expr pij = parse_in(problem, p[i][j], "P");
      v = v + (i == j ? pij * expr::pow_int(xi, 2) : pij * xi * xj);
    }
  }
  return expr::constant("0.5") * v;
}

CompiledCondition compile_condition(const ItoProblem& problem) {
  const std::size_t n = problem.states.size();
  const int num_vars = static_cast<int>(problem.num_variables());
  if (n == 0) throw std::invalid_argument("no states");
  if (problem.drift.size() != n)
    throw std::invalid_argument("drift has " + std::to_string(problem.drift.size()) + " entries, expected " +
                                std::to_string(n));
  if (!problem.diffusion.empty() && problem.diffusion.size() != n)
    throw std::invalid_argument("diffusion has " + std::to_string(problem.diffusion.size()) + " rows, expected " +
                                std::to_string(n));
  if (!problem.rates.empty() && problem.rates.size() != n)
    throw std::invalid_argument("q has " + std::to_string(problem.rates.size()) + " entries, expected " +
                                std::to_string(n));

  const expr::Expr v = lyapunov_expression(problem);
  std::vector<expr::Expr> dv(n);
  for (std::size_t i = 0; i < n; ++i) dv[i] = expr::differentiate(v, static_cast<int>(i));

  expr::Expr f = expr::constant(0L);
  // dV/dt when t is a parameter.
  for (std::size_t k = 0; k < problem.params.size(); ++k)
    if (problem.params[k].name == "t") f = f + expr::differentiate(v, static_cast<int>(n + k));
  for (std::size_t i = 0; i < n; ++i) f = f + dv[i] * parse_in(problem, problem.drift[i], "drift[" + std::to_string(i) + "]");
  if (!problem.diffusion.empty()) {
    const std::size_t m = problem.diffusion[0].size();
    std::vector<std::vector<expr::Expr>> g(n, std::vector<expr::Expr>(m));
    for (std::size_t i = 0; i < n; ++i) {
      if (problem.diffusion[i].size() != m) throw std::invalid_argument("diffusion rows differ in length");
      for (std::size_t k = 0; k < m; ++k)
        g[i][k] = parse_in(problem, problem.diffusion[i][k],
                           "diffusion[" + std::to_string(i) + "][" + std::to_string(k) + "]");
    }
    // 1/2 tr(g^T H g) = 1/2 sum_k sum_ij g_ik H_ij g_jk.
    expr::Expr trace = expr::constant(0L);
    for (std::size_t i = 0; i < n; ++i) {
      for (std::size_t j = 0; j < n; ++j) {
        const expr::Expr hij = expr::differentiate(dv[i], static_cast<int>(j));
        for (std::size_t k = 0; k < m; ++k) trace = trace + g[i][k] * hij * g[j][k];
      }
    }
    f = f + expr::constant("0.5") * trace;
  }
  for (std::size_t i = 0; i < problem.rates.size(); ++i)
    f = f + parse_in(problem, problem.rates[i], "q[" + std::to_string(i) + "]") *
                expr::abs(expr::variable(static_cast<int>(i), problem.states[i].name));

  // Expanded and grouped by state monomials, F loses the dependency that interval arithmetic would
  // pay for: the Itô example's -x^2 + 0.5 p^2 x^2 becomes x^2 (-1 + 0.5 p^2).
  std::vector<bool> is_state(static_cast<std::size_t>(num_vars), false);
  for (std::size_t i = 0; i < n; ++i) is_state[i] = true;
  const expr::Expr original = f;
  f = expr::collect_polynomial(f, is_state);

  CompiledCondition c;
  c.condition = f;
  c.num_variables = static_cast<std::size_t>(num_vars);
  c.smooth = !expr::has_discontinuity(original);
  std::vector<int> occurrences(static_cast<std::size_t>(num_vars), 0);
  std::size_t walk_budget = 10'000;
  c.single_use = each_variable_once(f, occurrences, walk_budget);
  c.value = expr::Tape::compile({f}, num_vars);
  c.domain = collect_domain_guards(original, num_vars);
  std::vector<expr::Expr> outputs{f};
  for (int k = 0; k < num_vars; ++k) outputs.push_back(expr::differentiate(f, k));
  c.value_and_gradient = expr::Tape::compile(outputs, num_vars);
  std::vector<expr::Expr> constraints;
  for (std::size_t k = 0; k < problem.constraints.size(); ++k) {
    constraints.push_back(parse_in(problem, problem.constraints[k], "constraints[" + std::to_string(k) + "]"));
    c.constraints.push_back(expr::Tape::compile({constraints.back()}, num_vars));
  }
  c.region = std::make_shared<const RegionContractor>(problem);
  c.positive_definite = compile_positive_definite(problem);
  c.taylor = std::make_shared<const SharedTaylorForm>(c.condition, c.num_variables, std::move(constraints));
  return c;
}

}  // namespace sliver::verify
