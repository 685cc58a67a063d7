#include "verify/region_contractor.hpp"

#include <cmath>
#include <unordered_map>

#include "numerics/polynomial_form.hpp"

namespace sliver::verify {

namespace {

using expr::Expr;
using expr::Op;

bool usable_op(Op op) {
  switch (op) {
    case Op::constant: case Op::variable: case Op::neg: case Op::add: case Op::sub: case Op::mul:
    case Op::sqr: case Op::pow_int: case Op::exp:
      return true;
    default:
      return false;
  }
}

// A double r >= 0 with r^n >= v (v >= 0), proved in interval arithmetic; +inf when none is found.
double root_upper(double v, int n) {
  if (v <= 0) return 0;
  if (!std::isfinite(v)) return kInf;
  double r = std::pow(v, 1.0 / n);  // a guess only: the loop proves the bound
  for (int k = 0; k < 8 && std::isfinite(r); ++k) {
    if (pow_int(Interval(r), n).lower() >= v) return r;
    r = std::nextafter(r, kInf) + r * 0x1p-50;
  }
  return kInf;
}

// A double r >= 0 with r^n <= v (v >= 0); 0 when none is found.
double root_lower(double v, int n) {
  if (v <= 0) return 0;
  if (!std::isfinite(v)) return 0;
  double r = std::pow(v, 1.0 / n);
  for (int k = 0; k < 8 && r > 0; ++k) {
    if (pow_int(Interval(r), n).upper() <= v) return r;
    r = std::nextafter(r, 0.0) - r * 0x1p-50;
  }
  return 0;
}

// Points a with a^n in z (n >= 1), intersected with a.
Interval power_preimage(const Interval& a, const Interval& z, int n) {
  if (n == 1) return intersect(a, z);
  if (n % 2 == 0) {
    if (z.upper() < 0) return empty_interval();
    const double hi = root_upper(z.upper(), n), lo = z.lower() > 0 ? root_lower(z.lower(), n) : 0.0;
    const Interval neg = intersect(a, Interval(-hi, -lo)), pos = intersect(a, Interval(lo, hi));
    if (is_empty(neg)) return pos;
    if (is_empty(pos)) return neg;
    return hull(neg, pos);
  }
  // Odd powers are increasing: the preimage of [zl, zu] is [root(zl), root(zu)].
  const double lo = z.lower() >= 0 ? root_lower(z.lower(), n) : -root_upper(-z.lower(), n);
  const double hi = z.upper() >= 0 ? root_upper(z.upper(), n) : -root_lower(-z.upper(), n);
  return intersect(a, Interval(lo, hi));
}

}  // namespace

// h's coefficients when h is a polynomial of total degree <= 2 (its second derivatives constants);
// null otherwise. Each coefficient is a constant expression, enclosed in interval arithmetic.
std::shared_ptr<const RegionContractor::QuadraticForm> RegionContractor::quadratic_form(const Expr& h,
                                                                                        std::size_t n) {
  auto form = std::make_shared<QuadraticForm>();
  for (std::size_t v = 0; v < n; ++v)
    if (h.depends_on(static_cast<int>(v))) form->vars.push_back(static_cast<std::uint32_t>(v));
  const std::size_t m = form->vars.size();
  std::vector<Expr> outputs{h};
  std::vector<Expr> first(m);
  for (std::size_t j = 0; j < m; ++j) {
    first[j] = expr::differentiate(h, static_cast<int>(form->vars[j]));
    outputs.push_back(first[j]);
  }
  for (std::size_t j = 0; j < m; ++j) {
    for (std::size_t k = j; k < m; ++k) {
      const Expr d2 = expr::differentiate(first[j], static_cast<int>(form->vars[k]));
      if (!d2.is_constant_expression()) return nullptr;
      outputs.push_back(j == k ? expr::constant("0.5") * d2 : d2);
    }
  }
  // At x = 0: h(0) = c0, dh/dx_j(0) = l_j; the second derivatives are constants.
  const std::vector<Interval> values = expr::evaluate_intervals(expr::Tape::compile(outputs, static_cast<int>(n)),
                                                                std::vector<Interval>(n, Interval(0.0)));
  for (const Interval& v : values)
    if (is_empty(v) || !std::isfinite(v.lower()) || !std::isfinite(v.upper())) return nullptr;
  form->c0 = values[0];
  form->linear.assign(values.begin() + 1, values.begin() + 1 + static_cast<std::ptrdiff_t>(m));
  form->quadratic.assign(m * m, Interval(0.0));
  std::size_t at = 1 + m;
  for (std::size_t j = 0; j < m; ++j)
    for (std::size_t k = j; k < m; ++k) form->quadratic[j * m + k] = values[at++];
  form->solves_every_side = true;
  for (std::size_t j = 0; j < m; ++j) form->solves_every_side &= form->quadratic[j * m + j].lower() > 0;
  return form;
}

// Flattens e into nodes (post-order, each shared node once); false when e uses an op not built here.
bool RegionContractor::flatten(const Expr& e, Nodes& nodes) {
  std::unordered_map<const void*, std::uint32_t> index;
  // Iterative post-order walk of the DAG, each shared node once.
  std::vector<std::pair<Expr, bool>> stack{{e, false}};
  while (!stack.empty()) {
    auto [x, expanded] = stack.back();
    stack.pop_back();
    if (index.count(x.id())) continue;
    if (!usable_op(x.op())) return false;
    if (!expanded) {
      stack.push_back({x, true});
      for (int i = x.num_args() - 1; i >= 0; --i)
        if (!index.count(x.arg(i).id())) stack.push_back({x.arg(i), false});
      continue;
    }
    Node node;
    node.op = x.op();
    if (x.op() == Op::constant) node.constant = x.constant_info().enclosure;
    if (x.op() == Op::variable) node.var = static_cast<std::uint32_t>(x.variable_index());
    if (x.op() == Op::pow_int) node.exponent = x.exponent();
    if (x.num_args() > 0) node.a = index.at(x.arg(0).id());
    if (x.num_args() > 1) node.b = index.at(x.arg(1).id());
    index.emplace(x.id(), static_cast<std::uint32_t>(nodes.size()));
    nodes.push_back(node);
  }
  return !nodes.empty();
}

RegionContractor::RegionContractor(const ItoProblem& problem, int max_rounds)
    : exclude_(problem.exclude), num_states_(problem.states.size()), max_rounds_(max_rounds) {
  const std::vector<std::string> names = problem.variable_names();
  const std::vector<bool> all(names.size(), true);
  auto constraints = std::make_shared<std::vector<Constraint>>();
  for (const std::string& text : problem.constraints) {
    Expr e;
    try {
      e = expr::collect_polynomial(expr::parse_expression(text, names, problem.constants), all);
    } catch (const std::exception&) {
      continue;  // the problem's compilation reports malformed constraints; nothing to contract with
    }
    if (!e.is_total()) continue;
    Constraint c;
    if (!flatten(e, c.nodes) || c.nodes.back().op == Op::constant) continue;
    c.form = quadratic_form(e, names.size());
    for (std::size_t v = 0; v < names.size() && !c.form; ++v) {
      const int iv = static_cast<int>(v);
      if (!e.depends_on(iv)) continue;
      const Expr d1 = expr::collect_polynomial(expr::differentiate(e, iv), all);
      const Expr d2 = expr::collect_polynomial(expr::differentiate(d1, iv), all);
      const Expr d3 = expr::collect_polynomial(expr::differentiate(d2, iv), all);
      if (!d3.is_zero() || d2.is_zero()) continue;
      Quadratic q;
      q.var = static_cast<std::uint32_t>(v);
      if (flatten(d1, q.first) && flatten(d2, q.second)) c.quadratics.push_back(std::move(q));
    }
    constraints->push_back(std::move(c));
  }
  constraints_ = std::move(constraints);
  source_ = std::make_shared<const Source>(Source{problem.constraints, names, problem.constants});
}

RegionContractor RegionContractor::for_problem(const RegionContractor* compiled, const ItoProblem& problem) {
  if (compiled && compiled->source_ && compiled->num_states_ == problem.states.size() &&
      compiled->source_->constraints == problem.constraints && compiled->source_->constants == problem.constants &&
      compiled->source_->names == problem.variable_names()) {
    RegionContractor c(*compiled);
    c.exclude_ = problem.exclude;
    return c;
  }
  return RegionContractor(problem, compiled ? compiled->max_rounds_ : 2);
}

Interval RegionContractor::forward(const Nodes& nodes, const Box& box) {
  const std::size_t m = nodes.size();
  values_.resize(m);
  std::vector<Interval>& v = values_;
  for (std::size_t k = 0; k < m; ++k) {
    const Node& n = nodes[k];
    switch (n.op) {
      case Op::constant: v[k] = n.constant; break;
      case Op::variable: v[k] = box[n.var]; break;
      case Op::neg: v[k] = -v[n.a]; break;
      case Op::add: v[k] = v[n.a] + v[n.b]; break;
      case Op::sub: v[k] = v[n.a] - v[n.b]; break;
      case Op::mul: v[k] = v[n.a] * v[n.b]; break;
      case Op::sqr: v[k] = sqr(v[n.a]); break;
      case Op::pow_int: v[k] = pow_int(v[n.a], n.exponent); break;
      case Op::exp: v[k] = exp(v[n.a]); break;
      default: v[k] = entire_interval(); break;  // never built (flatten refuses other ops)
    }
    if (is_empty(v[k])) return empty_interval();
  }
  return v[m - 1];
}

RegionContractor::Revise RegionContractor::revise(const Constraint& c, Box& box) {
  const std::size_t m = c.nodes.size();
  const Interval h = forward(c.nodes, box);
  if (is_empty(h)) return Revise::empty;  // some side of the box is empty
  if (h.upper() <= 0) return Revise::satisfied;
  std::vector<Interval>& v = values_;
  v[m - 1] = intersect(v[m - 1], Interval(-kInf, 0.0));
  if (is_empty(v[m - 1])) return Revise::empty;
  // Backward: users come after their operands, so walking down visits every user of a node (each
  // narrowing it) before the node projects onto its own operands.
  for (std::size_t k = m; k-- > 0;) {
    const Node& n = c.nodes[k];
    const Interval z = v[k];
    switch (n.op) {
      case Op::neg: v[n.a] = intersect(v[n.a], -z); break;
      case Op::add:
        v[n.a] = intersect(v[n.a], z - v[n.b]);
        v[n.b] = intersect(v[n.b], z - v[n.a]);
        break;
      case Op::sub:
        v[n.a] = intersect(v[n.a], z + v[n.b]);
        v[n.b] = intersect(v[n.b], v[n.a] - z);
        break;
      case Op::mul:
        // z / b holds every a with a * b in z only when b excludes 0 (otherwise: no information).
        if (!zero_in(v[n.b])) v[n.a] = intersect(v[n.a], z / v[n.b]);
        if (!zero_in(v[n.a])) v[n.b] = intersect(v[n.b], z / v[n.a]);
        break;
      case Op::sqr: v[n.a] = power_preimage(v[n.a], z, 2); break;
      case Op::pow_int:
        if (n.exponent >= 1) v[n.a] = power_preimage(v[n.a], z, n.exponent);
        break;
      case Op::exp:
        if (!(z.upper() > 0)) return Revise::empty;
        v[n.a] = intersect(v[n.a], Interval(z.lower() > 0 ? log(Interval(z.lower())).lower() : -kInf,
                                            log(Interval(z.upper())).upper()));
        break;
      default: break;
    }
    const int arity = expr::op_arity(n.op);
    if ((arity >= 1 && is_empty(v[n.a])) || (arity >= 2 && is_empty(v[n.b]))) return Revise::empty;
  }
  for (std::size_t k = 0; k < m; ++k) {
    const Node& n = c.nodes[k];
    if (n.op != Op::variable) continue;
    box[n.var] = intersect(box[n.var], v[k]);
    if (is_empty(box[n.var])) return Revise::empty;
  }
  return Revise::narrowed;
}

bool RegionContractor::cut_side(const Interval& a, const Interval& b, const Interval& r, Interval& side) {
  // For x >= 0 the smallest value of a x^2 + b x + r over the coefficient boxes is
  // a.lo x^2 + b.lo x + r.lo (b.hi for x <= 0): a point of the region makes it <= 0.
  if (!(a.lower() > 0) || !std::isfinite(a.lower()) || !std::isfinite(b.lower()) || !std::isfinite(b.upper()) ||
      !std::isfinite(r.lower()))
    return true;
  const double A = a.lower(), R = r.lower();
  if (!(A <= 1e300)) return true;  // 2 A below is exact
  // Roots of A x^2 + B x + R, enclosed: the solutions of <= 0 lie between them. Each bound is one
  // chain of doubles rounded upward (the CPU rounds upward here; IEEE sqrt is correctly rounded):
  // the discriminant's upper bound, its square root's, then (-B -+ sqrt) / (2 A) outward.
  auto between_roots = [&](double B) {
    const double disc = B * B + (-4.0 * A) * R;  // >= B^2 - 4 A R
    if (std::isnan(disc)) return entire_interval();
    if (disc < 0) return empty_interval();
    const double s = std::sqrt(disc);
    return Interval(-((B + s) / (2.0 * A)), (s - B) / (2.0 * A));
  };
  const Interval pos = intersect(intersect(side, Interval(0.0, kInf)), between_roots(b.lower()));
  const Interval neg = intersect(intersect(side, Interval(-kInf, 0.0)), between_roots(b.upper()));
  if (is_empty(pos) && is_empty(neg)) return false;
  side = is_empty(pos) ? neg : is_empty(neg) ? pos : hull(pos, neg);
  return true;
}

bool RegionContractor::solve_quadratic(const Constraint& c, const Quadratic& q, Box& box) {
  scratch_ = box;
  scratch_[q.var] = Interval(0.0);
  const Interval r = forward(c.nodes, scratch_);
  const Interval b = forward(q.first, scratch_);
  const Interval a2 = forward(q.second, scratch_);
  if (is_empty(r) || is_empty(b) || is_empty(a2)) return true;
  return cut_side(a2 * Interval(0.5), b, r, box[q.var]);
}

RegionContractor::Revise RegionContractor::solve_quadratic_form(const QuadraticForm& form, Box& box) {
  const std::size_t m = form.vars.size();
  auto x = [&](std::size_t j) -> Interval& { return box[form.vars[j]]; };
  // terms_[j * m + k] = q_jk x_j x_k (q_jj x_j^2 for j = k), terms_[m * m + j] = l_j x_j.
  terms_.resize(m * m + m);
  auto update = [&](std::size_t j) {
    for (std::size_t k = 0; k < m; ++k) {
      const std::size_t lo = std::min(j, k), hi = std::max(j, k);
      const Interval& q = form.quadratic[lo * m + hi];
      terms_[lo * m + hi] = lo == hi ? q * sqr(x(j)) : q * (x(lo) * x(hi));
    }
    terms_[m * m + j] = form.linear[j] * x(j);
  };
  for (std::size_t j = 0; j < m; ++j) {
    if (is_empty(x(j))) return Revise::narrowed;
    update(j);
  }
  // h over the box, the sum of its monomials' values (what the forward pass of a revise gives).
  Interval h = form.c0;
  for (std::size_t j = 0; j < m; ++j) {
    h += terms_[m * m + j];
    for (std::size_t k = j; k < m; ++k) h += terms_[j * m + k];
  }
  if (is_empty(h)) return Revise::narrowed;
  if (h.upper() <= 0) return Revise::satisfied;
  if (h.lower() > 0) return Revise::empty;
  for (std::size_t i = 0; i < m; ++i) {
    const Interval& a = form.quadratic[i * m + i];
    if (!(a.lower() > 0)) continue;
    // h = a x_i^2 + b x_i + r with b, r over the other sides.
    Interval b = form.linear[i], r = form.c0;
    for (std::size_t j = 0; j < m; ++j) {
      if (j == i) continue;
      b += form.quadratic[std::min(i, j) * m + std::max(i, j)] * x(j);
      r += terms_[m * m + j];
      for (std::size_t k = j; k < m; ++k)
        if (k != i) r += terms_[j * m + k];
    }
    if (is_empty(b) || is_empty(r)) continue;
    const Interval before = x(i);
    if (!cut_side(a, b, r, x(i))) return Revise::empty;
    if (x(i).lower() != before.lower() || x(i).upper() != before.upper()) update(i);
  }
  return Revise::narrowed;
}

RegionContractor::ExcludeCut RegionContractor::exclude_cut(const Box& box, std::size_t& side, Interval& to) const {
  if (exclude_.empty()) return ExcludeCut::none;
  // Sides not strictly inside the exclude interior: with none, the box lies in the open exclude box;
  // with one (side i), a point of the region must have its i-th state outside the interior.
  std::size_t outside = 0;
  for (std::size_t j = 0; j < num_states_ && outside < 2; ++j) {
    const Interval& e = exclude_[j].interior;
    if (!(box[j].lower() > e.lower() && box[j].upper() < e.upper())) ++outside, side = j;
  }
  if (outside == 0) return ExcludeCut::empty;
  if (outside > 1) return ExcludeCut::none;
  const Interval& e = exclude_[side].interior;
  const Interval& s = box[side];
  const bool has_lower = s.lower() <= e.lower(), has_upper = s.upper() >= e.upper();
  if (!has_lower && !has_upper) return ExcludeCut::empty;
  if (has_lower && has_upper) return ExcludeCut::none;
  to = has_lower ? Interval(s.lower(), std::min(s.upper(), e.lower())) : Interval(std::max(s.lower(), e.upper()), s.upper());
  return ExcludeCut::narrowed;
}

bool RegionContractor::revise_exclude(Box& box) const {
  std::size_t side = 0;
  Interval to;
  switch (exclude_cut(box, side, to)) {
    case ExcludeCut::empty: return false;
    case ExcludeCut::narrowed: box[side] = to; return true;
    case ExcludeCut::none: return true;
  }
  return true;
}

bool RegionContractor::contract(Box& box) {
  // The exclude revise alone is idempotent (its cut leaves the side outside the interior, where a
  // second revise finds the same side and the same cut): one pass is its fixed point.
  if (constraints_->empty()) return revise_exclude(box);
  for (int round = 0; round < max_rounds_; ++round) {
    bool shrunk = false;
    for (const Constraint& c : *constraints_) {
      widths_.resize(box.size());
      for (std::size_t i = 0; i < box.size(); ++i) widths_[i] = width(box[i]);
      // A quadratic h with every x_i^2 coefficient > 0 (a positive definite V) is solved for each
      // side in turn, which keeps the x_i terms together and cuts at least as much as the
      // projections of a revise through its sum (each x_i term alone); a revise adds nothing there.
      const bool form_only = c.form && c.form->solves_every_side;
      const Revise r = form_only ? solve_quadratic_form(*c.form, box) : revise(c, box);
      if (r == Revise::empty) return false;
      // A constraint met on the whole box cuts nothing off.
      if (r == Revise::narrowed && !form_only) {
        if (c.form) {
          if (solve_quadratic_form(*c.form, box) == Revise::empty) return false;
        } else {
          for (const Quadratic& q : c.quadratics)
            if (!solve_quadratic(c, q, box)) return false;
        }
      }
      for (std::size_t i = 0; i < box.size(); ++i) shrunk = shrunk || width(box[i]) < 0.9 * widths_[i];
    }
    widths_.resize(box.size());
    for (std::size_t i = 0; i < box.size(); ++i) widths_[i] = width(box[i]);
    if (!revise_exclude(box)) return false;
    for (std::size_t i = 0; i < box.size(); ++i) shrunk = shrunk || width(box[i]) < 0.9 * widths_[i];
    if (!shrunk) break;
  }
  return true;
}

}  // namespace sliver::verify
