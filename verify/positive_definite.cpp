#include "verify/positive_definite.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <optional>

#include "numerics/decimal.hpp"
#include "numerics/rounding.hpp"
#include "numerics/tape.hpp"
#include "verify/branch_and_bound.hpp"
#include "verify/domain_guards.hpp"

namespace sliver::verify {

bool interval_cholesky_succeeds(const std::vector<Interval>& a, std::size_t n) {
  if (a.size() != n * n) return false;
  for (const Interval& x : a)
    if (is_empty(x) || !is_bounded(x)) return false;
  std::vector<Interval> l(n * n, Interval(0.0));
  const Interval half(0.5);
  for (std::size_t j = 0; j < n; ++j) {
    Interval d = a[j * n + j];
    for (std::size_t k = 0; k < j; ++k) d -= sqr(l[j * n + k]);
    if (!(d.lower() > 0) || !is_bounded(d)) return false;
    const Interval pivot = sqrt(d);
    l[j * n + j] = pivot;
    for (std::size_t i = j + 1; i < n; ++i) {
      // The symmetric part: the matrices of interest (Hessians, sym(P)) are symmetric.
      Interval s = (a[i * n + j] + a[j * n + i]) * half;
      for (std::size_t k = 0; k < j; ++k) s -= l[i * n + k] * l[j * n + k];
      l[i * n + j] = s / pivot;
      if (is_empty(l[i * n + j]) || !is_bounded(l[i * n + j])) return false;
    }
  }
  return true;
}

namespace {

struct GuardedTape {
  expr::Tape tape;
  std::vector<DomainGuards> guards;  // one per output: simplification of a sum could drop a guard
};

GuardedTape compile_guarded(const std::vector<expr::Expr>& outputs, int num_variables) {
  GuardedTape g;
  g.tape = expr::Tape::compile(outputs, num_variables);
  for (const auto& e : outputs) g.guards.push_back(collect_domain_guards(e, num_variables));
  return g;
}

// The outputs over the box, or nothing when some output is not defined on all of it.
std::optional<std::vector<Interval>> evaluate_defined(const GuardedTape& g, const Box& box) {
  std::vector<Interval> values;
  expr::Workspace<Interval> ws;
  for (const DomainGuards& d : g.guards)
    if (!d.empty() && !domain_holds(d, box, values, ws)) return std::nullopt;
  std::vector<Interval> out(static_cast<std::size_t>(g.tape.num_outputs()));
  g.tape.evaluate(box.data(), out.data(), ws);
  return out;
}

bool is_zero(const Interval& x) { return !is_empty(x) && x.lower() == 0 && x.upper() == 0; }

}  // namespace


struct PositiveDefiniteTapes {
  // What the pieces were compiled from: V (its text or P), the variable names and the constants.
  std::string lyapunov;
  std::vector<std::vector<std::string>> lyapunov_matrix;
  std::vector<std::string> names;
  std::map<std::string, std::string> constants;
  std::size_t num_states = 0;
  bool smooth = false;             // V twice differentiable; nothing below is compiled otherwise
  GuardedTape origin_tape;         // V and dV/dx_i
  GuardedTape hessian_tape;        // d2V/dx_i dx_j, row-major
  CompiledCondition minus_v;       // -V for step 3
};

std::shared_ptr<const PositiveDefiniteTapes> compile_positive_definite(const ItoProblem& problem) {
  const std::size_t n = problem.states.size();
  const int num_vars = static_cast<int>(problem.num_variables());
  const expr::Expr v = lyapunov_expression(problem);
  auto t = std::make_shared<PositiveDefiniteTapes>();
  t->lyapunov = problem.lyapunov;
  t->lyapunov_matrix = problem.lyapunov_matrix;
  t->names = problem.variable_names();
  t->constants = problem.constants;
  t->num_states = n;
  t->smooth = expr::is_smooth(v);
  if (!t->smooth) return t;
  const std::vector<expr::Expr> gradient = expr::gradient(v, static_cast<int>(n));
  const auto hessian = expr::hessian(v, static_cast<int>(n));
  std::vector<expr::Expr> at_origin{v};
  at_origin.insert(at_origin.end(), gradient.begin(), gradient.end());
  t->origin_tape = compile_guarded(at_origin, num_vars);
  std::vector<expr::Expr> entries;
  for (const auto& row : hessian) entries.insert(entries.end(), row.begin(), row.end());
  t->hessian_tape = compile_guarded(entries, num_vars);
  CompiledCondition& minus_v = t->minus_v;
  minus_v.condition = -v;
  minus_v.num_variables = static_cast<std::size_t>(num_vars);
  minus_v.value = expr::Tape::compile({minus_v.condition}, num_vars);
  std::vector<expr::Expr> outputs{minus_v.condition};
  for (int k = 0; k < num_vars; ++k) outputs.push_back(expr::differentiate(minus_v.condition, k));
  minus_v.value_and_gradient = expr::Tape::compile(outputs, num_vars);
  minus_v.domain = collect_domain_guards(minus_v.condition, num_vars);
  return t;
}

PositiveDefiniteResult prove_positive_definite(const ItoProblem& problem, const PositiveDefiniteOptions& options) {
  return prove_positive_definite(problem, options, nullptr);
}

PositiveDefiniteResult prove_positive_definite(const ItoProblem& problem, const PositiveDefiniteOptions& options,
                                               const PositiveDefiniteTapes* compiled) {
  std::shared_ptr<const PositiveDefiniteTapes> own;
  if (!compiled || compiled->num_states != problem.states.size() || compiled->lyapunov != problem.lyapunov ||
      compiled->lyapunov_matrix != problem.lyapunov_matrix || compiled->constants != problem.constants ||
      compiled->names != problem.variable_names()) {
    own = compile_positive_definite(problem);
    compiled = own.get();
  }
  const PositiveDefiniteTapes& t = *compiled;
  const std::size_t n = problem.states.size();
  PositiveDefiniteResult result;
  if (!t.smooth) {
    result.reason = "V is not smooth (abs, sign, min, max, ...): only twice differentiable V are checked";
    return result;
  }
  const GuardedTape& origin_tape = t.origin_tape;
  const GuardedTape& hessian_tape = t.hessian_tape;

  const Box whole = initial_box(problem);
  UpwardRounding up;
  Box box = whole;
  for (std::size_t i = 0; i < n; ++i) box[i] = Interval(0.0);
  const auto origin = evaluate_defined(origin_tape, box);
  if (!origin || !is_zero((*origin)[0])) {
    result.reason = "V(0) is not proved to be 0";
    return result;
  }
  for (std::size_t i = 0; i < n; ++i) {
    if (!is_zero((*origin)[i + 1])) {
      result.reason = "the gradient of V at 0 is not proved to be 0";
      return result;
    }
  }
  auto hessian_positive_on = [&](const Box& b) {
    const auto h = evaluate_defined(hessian_tape, b);
    return h && interval_cholesky_succeeds(*h, n);
  };
  if (!hessian_positive_on(box)) {
    result.reason = "the Hessian of V at 0 is not proved positive definite";
    return result;
  }
  // B0: first the hull of the state box and 0 (then no branch and bound is needed), then ever
  // smaller boxes symmetric about 0.
  Box hull = whole;
  std::vector<double> reach(n);
  for (std::size_t i = 0; i < n; ++i) {
    hull[i] = Interval(std::min(whole[i].lower(), 0.0), std::max(whole[i].upper(), 0.0), true);
    reach[i] = mag(hull[i]);
  }
  if (hessian_positive_on(hull)) {
    result.proved = true;
    return result;
  }
  std::optional<Box> b0;
  box = whole;
  for (int k = 1; k <= 40 && !b0; ++k) {
    const double s = std::ldexp(1.0, -k);
    for (std::size_t i = 0; i < n; ++i) box[i] = Interval(-reach[i] * s, reach[i] * s, true);
    if (hessian_positive_on(box)) b0 = box;
  }
  if (!b0) {
    result.reason = "the Hessian of V is not proved positive definite on any box around 0";
    return result;
  }
  // Step 3: -V < 0 on the state box minus the interior of B0, by the verifier's own branch and bound.
  ItoProblem outer;
  outer.states = problem.states;
  outer.params = problem.params;
  outer.constants = problem.constants;
  for (std::size_t i = 0; i < n; ++i) outer.exclude.push_back(ExcludeRange{(*b0)[i], (*b0)[i]});
  const CompiledCondition& minus_v = t.minus_v;
  CertifyOptions o;
  o.min_width = options.min_width;
  o.max_boxes = options.max_boxes;
  o.threads = options.threads;
  o.quiet = true;
  o.prove_positive_definite = false;
  const CertifyResult r = certify_ito_condition(outer, minus_v, o);
  if (r.status == CertificateStatus::proved || r.status == CertificateStatus::vacuous) {
    result.proved = true;
    return result;
  }
  if (r.status == CertificateStatus::refuted) {
    result.reason = "V <= 0 at a point of the state box away from 0";
    if (r.witness) {
      result.reason += " (";
      for (std::size_t i = 0; i < n; ++i)
        result.reason += (i ? ", " : "") + problem.states[i].name + " = " + format_double(r.witness->point[i]);
      result.reason += ")";
    }
  } else {
    result.reason = "V > 0 away from 0 is not proved within " + std::to_string(options.max_boxes) + " boxes";
  }
  return result;
}

}  // namespace sliver::verify
