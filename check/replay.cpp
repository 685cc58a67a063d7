#include "check/replay.hpp"

#include <zlib.h>

#include <array>
#include <cfenv>
#include <chrono>
#include <cmath>
#include <cstring>
#include <map>
#include <optional>
#include <set>
#include <vector>

#include "check/affine_form.hpp"
#include "check/certificate_fields.hpp"
#include "check/mpfi_evaluator.hpp"
#include "check/polynomial_form.hpp"
#include "numerics/expression.hpp"

namespace sliver::check {

namespace {

using expr::Expr;

// A rejection: the certificate is well formed but a claim does not hold.
struct Rejected {
  std::string message;
};

// A double written as a hex float (or decimal that is exactly a double): parsed with MPFR at 53 bits
// and required to be exact.
double exact_double(const Json& j, const std::string& where) {
  const std::string t = text_of(j, where);
  mpfr_t v;
  mpfr_init2(v, 53);
  char* end = nullptr;
  const int inexact = mpfr_strtofr(v, t.c_str(), &end, 0, MPFR_RNDN);
  const bool ok = !t.empty() && end && *end == '\0' && inexact == 0 && mpfr_number_p(v);
  const double d = mpfr_get_d(v, MPFR_RNDN);
  mpfr_clear(v);
  if (!ok) malformed(where + ": '" + t + "' is not a double written exactly");
  return d;
}

struct Side {
  double lo = 0, hi = 0;
};
using CBox = std::vector<Side>;

struct Range {
  std::string name, lo_text, hi_text;
  Side enclosure;
};

// Exact comparisons of a double with a written number, through the number's MPFI enclosure.
bool double_le_text(double d, const std::string& text, unsigned long prec) {  // d <= value(text), proved
  Mpfi t(prec);
  enclose_text(t.get(), text);
  return mpfr_cmp_d(&t.get()->left, d) >= 0;
}
bool double_ge_text(double d, const std::string& text, unsigned long prec) {
  Mpfi t(prec);
  enclose_text(t.get(), text);
  return mpfr_cmp_d(&t.get()->right, d) <= 0;
}
bool enclosure_holds(const Side& e, const std::string& text, unsigned long prec) {
  return double_le_text(e.lo, text, prec) && double_ge_text(e.hi, text, prec);
}

Side read_pair(const Json& j, const std::string& where) {
  if (!j.is_array() || j.size() != 2) malformed(where + ": expected a pair");
  Side s{exact_double(j[0], where), exact_double(j[1], where)};
  if (!(s.lo <= s.hi)) malformed(where + ": inverted pair");
  return s;
}

std::vector<Range> read_ranges(const Json& p, const char* key, unsigned long prec) {
  std::vector<Range> out;
  if (!p.contains(key)) return out;
  const Json& a = p.at(key);
  if (!a.is_array()) malformed(std::string(key) + ": expected an array");
  for (std::size_t i = 0; i < a.size(); ++i) {
    const std::string where = std::string(key) + "[" + std::to_string(i) + "]";
    Range r;
    r.name = text_of(field(a[i], "name", where), where + ".name");
    const Json& range = field(a[i], "range", where);
    if (!range.is_array() || range.size() != 2) malformed(where + ".range: expected [lo, hi]");
    r.lo_text = text_of(range[0], where + ".range");
    r.hi_text = text_of(range[1], where + ".range");
    r.enclosure = read_pair(field(a[i], "enclosure", where), where + ".enclosure");
    try {
      if (!double_le_text(r.enclosure.lo, r.lo_text, prec))
        throw Rejected{std::string(key) + " '" + r.name + "': the enclosure's lower bound is above the written " +
                       r.lo_text};
      if (!double_ge_text(r.enclosure.hi, r.hi_text, prec))
        throw Rejected{std::string(key) + " '" + r.name + "': the enclosure's upper bound is below the written " +
                       r.hi_text};
    } catch (const std::invalid_argument& e) {
      malformed(where + ": " + e.what());
    }
    out.push_back(r);
  }
  return out;
}

// A decimal input {"value": text, "enclosure": [lo, hi]}: checked, text returned.
std::string read_number(const Json& j, const std::string& where, unsigned long prec) {
  const std::string text = text_of(field(j, "value", where), where + ".value");
  const Side e = read_pair(field(j, "enclosure", where), where + ".enclosure");
  bool holds = false;
  try {
    holds = enclosure_holds(e, text, prec);
  } catch (const std::invalid_argument& ex) {
    malformed(where + ": " + ex.what());
  }
  if (!holds) throw Rejected{where + ": the recorded enclosure does not contain " + text};
  return text;
}

std::string format_side(const Side& s) {
  char buf[128];
  std::snprintf(buf, sizeof buf, "[%.17g, %.17g]", s.lo, s.hi);
  return buf;
}

const char kBase64[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";

class Checker {
 public:
  Checker(const Json& cert, const ReplayOptions& options)
      : options_(options), prec_(options.precision), eval_prec_(options.box_precision) {
    read_problem(cert);
  }

  ReplayReport run(const Json& cert);

 private:
  void read_problem(const Json& cert);
  std::vector<Mpfi> to_mpfi(const CBox& box) const {
    std::vector<Mpfi> v;
    v.reserve(box.size());
    for (const Side& s : box) {
      v.emplace_back(eval_prec_);
      mpfi_interv_d(v.back().get(), s.lo, s.hi);
    }
    return v;
  }
  bool excluded(const CBox& box) const {
    if (exclude_.empty()) return false;
    for (std::size_t i = 0; i < states_.size(); ++i)
      if (!(box[i].lo >= exclude_[i].lo && box[i].hi <= exclude_[i].hi)) return false;
    return true;
  }
  bool violates_constraint(const CBox& box) {
    if (constraints_.empty()) return false;
    const auto in = to_mpfi(box);
    for (auto& c : constraints_) {
      c.evaluate(in);
      if (c.valid(0) && mpfr_sgn(&c.output(0).get()->left) > 0) return true;
    }
    return false;
  }
  // F < 0 on the box (where it meets the region), or the box misses the region: by the checker's
  // enclosures, bisecting up to the per-leaf budget. `need_outside`: only "misses the region" counts.
  bool confirm(const CBox& leaf, bool need_outside, std::size_t& boxes_used);
  // Decides one box: 1 confirmed, 0 not, and the side to split in `split`.
  int decide(const CBox& box, bool need_outside, std::size_t& split);
  // Enclosures of F and grad F over a box: the expression tree's and the regrouped polynomial's,
  // intersected; false when neither is proved defined there.
  bool enclose_value(const std::vector<Mpfi>& in, Mpfi& out);
  bool enclose_gradient(const std::vector<Mpfi>& in, std::vector<Mpfi>& g, std::vector<char>& ok);
  bool mean_value(const std::vector<Mpfi>& in, const std::vector<Mpfi>& g, const std::vector<char>& ok, Mpfi& out);
  bool mean_value_negative(const std::vector<Mpfi>& in, const std::vector<Mpfi>& g, const std::vector<char>& ok);
  // F < 0 on the box by the affine-arithmetic enclosure (false where it is unsupported or undefined).
  bool affine_negative(const std::vector<Mpfi>& in) {
    Mpfi a(eval_prec_);
    return affine_ && affine_->evaluate(in, a) && mpfr_sgn(&a.get()->right) < 0;
  }
  // F >= 0 at every point of `in` (a point, or a pave leaf's paved sides kept whole).
  bool nonnegative(const std::vector<Mpfi>& in, const std::vector<bool>& kept);
  void check_witness(std::size_t leaf, const CBox& box, const std::vector<double>& point, bool whole,
                     const std::vector<bool>& kept);

  ReplayOptions options_;
  unsigned long prec_;       // the inputs' enclosures and the witnesses
  unsigned long eval_prec_;  // the leaves' boxes
  std::string command_;
  std::vector<Range> states_, params_;
  std::vector<Side> exclude_;  // interiors (validated inside the written exclude ranges)
  std::vector<Range> exclude_written_;
  std::vector<Mpfi> exclude_lo_, exclude_hi_;  // enclosures of the written exclude bounds
  std::vector<std::string> names_;
  std::vector<std::size_t> paved_;
  std::optional<MpfiEvaluator> value_, gradient_, witness_value_;
  std::vector<MpfiEvaluator> witness_constraints_;
  std::optional<PolynomialForm> poly_;
  std::optional<AffineEvaluator> affine_;
  std::vector<Mpfi> poly_gradient_;
  std::vector<char> poly_valid_;
  std::vector<MpfiEvaluator> constraints_;
  std::size_t num_vars_ = 0;
  std::size_t checker_boxes_ = 0;
};

void Checker::read_problem(const Json& cert) {
  const Json& p = field(cert, "problem", "certificate");
  states_ = read_ranges(p, "states", prec_);
  params_ = read_ranges(p, "params", prec_);
  if (states_.empty()) malformed("problem.states: empty");
  for (const auto& r : states_) names_.push_back(r.name);
  for (const auto& r : params_) names_.push_back(r.name);
  num_vars_ = names_.size();
  const std::size_t n = states_.size();
  if (p.contains("exclude")) {
    exclude_written_ = {};
    const Json& ex = p.at("exclude");
    if (!ex.is_array() || ex.size() != n) malformed("problem.exclude: expected one entry per state");
    for (std::size_t i = 0; i < n; ++i) {
      const std::string where = "exclude[" + std::to_string(i) + "]";
      Range r;
      r.name = text_of(field(ex[i], "name", where), where);
      if (r.name != states_[i].name) malformed(where + ": expected state '" + states_[i].name + "'");
      const Json& range = field(ex[i], "range", where);
      if (!range.is_array() || range.size() != 2) malformed(where + ".range: expected [lo, hi]");
      r.lo_text = text_of(range[0], where);
      r.hi_text = text_of(range[1], where);
      const Side in = read_pair(field(ex[i], "interior", where), where + ".interior");
      try {
        // The interior must lie in the closed written box, which must lie strictly inside the state box
        // (so that every boundary point of the exclude box is also in a leaf outside it).
        if (!double_ge_text(in.lo, r.lo_text, prec_) || !double_le_text(in.hi, r.hi_text, prec_))
          throw Rejected{where + ": the recorded interior is not inside the written exclude range"};
        Mpfi lo(prec_), hi(prec_);
        enclose_text(lo.get(), r.lo_text);
        enclose_text(hi.get(), r.hi_text);
        if (!(mpfr_cmp_d(&lo.get()->left, states_[i].enclosure.lo) > 0 &&
              mpfr_cmp_d(&hi.get()->right, states_[i].enclosure.hi) < 0))
          throw Rejected{where + ": the exclude range is not strictly inside the state range"};
      } catch (const std::invalid_argument& e) {
        malformed(where + ": " + e.what());
      }
      exclude_.push_back(in);
      exclude_written_.push_back(r);
      exclude_lo_.emplace_back(prec_);
      enclose_text(exclude_lo_.back().get(), r.lo_text);
      exclude_hi_.emplace_back(prec_);
      enclose_text(exclude_hi_.back().get(), r.hi_text);
    }
  }
  std::map<std::string, std::string> constants;
  if (p.contains("constants")) {
    const Json& c = p.at("constants");
    if (!c.is_object()) malformed("problem.constants: expected an object");
    for (const auto& [name, value] : c.items()) constants[name] = read_number(value, "constants." + name, prec_);
  }
  auto parse = [&](const Json& j, const std::string& where) {
    const std::string t = text_of(j, where);
    try {
      return expr::parse_expression(t, names_, constants);
    } catch (const std::exception& e) {
      malformed(where + ": " + e.what());
    }
  };
  const Json& drift = field(p, "drift", "problem");
  if (!drift.is_array() || drift.size() != n) malformed("problem.drift: expected one expression per state");
  std::vector<Expr> f, roots;
  for (std::size_t i = 0; i < n; ++i) f.push_back(parse(drift[i], "drift[" + std::to_string(i) + "]"));
  roots = f;
  Expr v;
  if (p.contains("V")) {
    v = parse(p.at("V"), "V");
    roots.push_back(v);
  } else {
    const Json& m = field(p, "P", "problem");
    if (!m.is_array() || m.size() != n) malformed("problem.P: expected an n x n matrix");
    v = expr::constant(0L);
    for (std::size_t i = 0; i < n; ++i) {
      if (!m[i].is_array() || m[i].size() != n) malformed("problem.P: expected an n x n matrix");
      for (std::size_t j = 0; j < n; ++j) {
        const std::string t = read_number(m[i][j], "P[" + std::to_string(i) + "][" + std::to_string(j) + "]", prec_);
        v = v + expr::constant(t) * expr::variable(static_cast<int>(i), names_[i]) *
                    expr::variable(static_cast<int>(j), names_[j]);
      }
    }
    v = expr::constant(1L) / expr::constant(2L) * v;
  }
  Expr F = expr::constant(0L);
  for (std::size_t k = 0; k < params_.size(); ++k)
    if (params_[k].name == "t") F = F + expr::differentiate(v, static_cast<int>(n + k));
  std::vector<Expr> dv(n);
  for (std::size_t i = 0; i < n; ++i) {
    dv[i] = expr::differentiate(v, static_cast<int>(i));
    F = F + dv[i] * f[i];
  }
  if (p.contains("diffusion")) {
    const Json& g = p.at("diffusion");
    if (!g.is_array() || g.size() != n || !g[0].is_array()) malformed("problem.diffusion: expected n rows");
    const std::size_t m = g[0].size();
    std::vector<std::vector<Expr>> ge(n);
    for (std::size_t i = 0; i < n; ++i) {
      if (!g[i].is_array() || g[i].size() != m) malformed("problem.diffusion: rows differ in length");
      for (std::size_t k = 0; k < m; ++k) {
        ge[i].push_back(parse(g[i][k], "diffusion[" + std::to_string(i) + "][" + std::to_string(k) + "]"));
        roots.push_back(ge[i].back());
      }
    }
    Expr trace = expr::constant(0L);
    for (std::size_t i = 0; i < n; ++i)
      for (std::size_t j = 0; j < n; ++j) {
        const Expr h = expr::differentiate(dv[i], static_cast<int>(j));
        for (std::size_t k = 0; k < m; ++k) trace = trace + ge[i][k] * h * ge[j][k];
      }
    F = F + expr::constant(1L) / expr::constant(2L) * trace;
  }
  if (p.contains("q")) {
    const Json& q = p.at("q");
    if (!q.is_array() || q.size() != n) malformed("problem.q: expected one rate per state");
    for (std::size_t i = 0; i < n; ++i) {
      const std::string t = read_number(q[i], "q[" + std::to_string(i) + "]", prec_);
      F = F + expr::constant(t) * expr::abs(expr::variable(static_cast<int>(i), names_[i]));
    }
  }
  std::vector<Expr> constraint_exprs;
  if (p.contains("constraints")) {
    const Json& c = p.at("constraints");
    if (!c.is_array()) malformed("problem.constraints: expected an array");
    for (std::size_t k = 0; k < c.size(); ++k) {
      constraint_exprs.push_back(parse(c[k], "constraints[" + std::to_string(k) + "]"));
      roots.push_back(constraint_exprs.back());
    }
  }
  // Every literal of the expressions must come with the enclosure the proof used, and that enclosure
  // must contain it.
  std::set<std::string> recorded;
  if (p.contains("literals")) {
    const Json& lits = p.at("literals");
    if (!lits.is_array()) malformed("problem.literals: expected an array");
    for (std::size_t i = 0; i < lits.size(); ++i) recorded.insert(read_number(lits[i], "literals[" + std::to_string(i) + "]", prec_));
  }
  for (const expr::detail::Node* node : expr::topological_order(roots))
    if (node->op == expr::Op::constant && !node->constant.is_integer && !node->constant.is_pi &&
        !recorded.count(node->constant.text) && !constants.count(node->constant.text)) {
      bool is_constant_value = false;
      for (const auto& [name, text] : constants) is_constant_value = is_constant_value || text == node->constant.text;
      if (!is_constant_value) throw Rejected{"literal " + node->constant.text + " has no recorded enclosure"};
    }
  value_.emplace(std::vector<Expr>{F}, eval_prec_);
  witness_value_.emplace(std::vector<Expr>{F}, prec_);
  std::vector<Expr> grad{F};
  for (std::size_t k = 0; k < num_vars_; ++k) grad.push_back(expr::differentiate(F, static_cast<int>(k)));
  gradient_.emplace(grad, eval_prec_);
  poly_.emplace(F, num_vars_, eval_prec_);
  affine_.emplace(F, eval_prec_);
  // The regrouped form pays for its atoms' derivatives on every box; where the atoms are most of F
  // (trigonometric plants, divisions) it encloses little better than the tree and only costs time.
  if (!poly_->ok() || 2 * poly_->atom_nodes() > expr::topological_order({F}).size()) poly_.reset();
  for (const Expr& c : constraint_exprs) {
    constraints_.emplace_back(std::vector<Expr>{c}, eval_prec_);
    witness_constraints_.emplace_back(std::vector<Expr>{c}, prec_);
  }
}

bool Checker::enclose_value(const std::vector<Mpfi>& in, Mpfi& out) {
  value_->evaluate(in);
  const bool tree_ok = value_->valid(0);
  if (tree_ok) mpfi_set(out.get(), value_->output(0).get());
  if (!poly_ || !poly_->ok()) return tree_ok;
  Mpfi p(eval_prec_);
  if (!poly_->evaluate(in, p)) return tree_ok;
  if (!tree_ok) {
    mpfi_set(out.get(), p.get());
    return true;
  }
  // Both enclose F over the box, so their intersection does; an empty one would mean a bug in one.
  Mpfi both(eval_prec_);
  mpfi_intersect(both.get(), out.get(), p.get());
  if (!mpfi_is_empty(both.get())) mpfi_set(out.get(), both.get());
  return true;
}

bool Checker::enclose_gradient(const std::vector<Mpfi>& in, std::vector<Mpfi>& g, std::vector<char>& ok) {
  const std::size_t nv = in.size();
  gradient_->evaluate(in);
  g.assign(nv, Mpfi(eval_prec_));
  ok.assign(nv, 0);
  bool any = false;
  for (std::size_t i = 0; i < nv; ++i)
    if (gradient_->valid(i + 1)) {
      mpfi_set(g[i].get(), gradient_->output(i + 1).get());
      ok[i] = 1;
      any = true;
    }
  if (!poly_ || !poly_->ok() || !poly_->evaluate_gradient(in, poly_gradient_, poly_valid_)) return any;
  Mpfi both(eval_prec_);
  for (std::size_t i = 0; i < nv; ++i) {
    if (!poly_valid_[i]) continue;
    if (!ok[i]) {
      mpfi_set(g[i].get(), poly_gradient_[i].get());
      ok[i] = 1;
      continue;
    }
    mpfi_intersect(both.get(), g[i].get(), poly_gradient_[i].get());
    if (!mpfi_is_empty(both.get())) mpfi_set(g[i].get(), both.get());
  }
  return true;
}

// The mean-value form in the variables S whose derivative is enclosed, the others kept whole:
// F(x) in F(c_S, B_rest) + sum_{i in S} G_i(B) (B_i - c_i). For each fixed value of the other
// variables F is Lipschitz in x_S with its derivatives in G, which is all the form needs (a sign(x2)
// jumping inside the box leaves x2 out of S, not the whole form).
bool Checker::mean_value(const std::vector<Mpfi>& in, const std::vector<Mpfi>& g, const std::vector<char>& ok, Mpfi& mv) {
  const std::size_t nv = in.size();
  std::vector<Mpfi> c = in;
  for (std::size_t i = 0; i < nv; ++i) {
    if (!ok[i]) continue;
    const double lo = mpfr_get_d(&in[i].get()->left, MPFR_RNDD), hi = mpfr_get_d(&in[i].get()->right, MPFR_RNDU);
    mpfi_set_d(c[i].get(), 0.5 * lo + 0.5 * hi);
  }
  Mpfi d(eval_prec_);
  if (!enclose_value(c, mv)) return false;
  for (std::size_t i = 0; i < nv; ++i) {
    if (!ok[i]) continue;
    mpfi_sub(d.get(), in[i].get(), c[i].get());
    mpfi_mul(d.get(), d.get(), g[i].get());
    mpfi_add(mv.get(), mv.get(), d.get());
  }
  return true;
}

bool Checker::mean_value_negative(const std::vector<Mpfi>& in, const std::vector<Mpfi>& g, const std::vector<char>& ok) {
  Mpfi mv(eval_prec_);
  return mean_value(in, g, ok, mv) && mpfr_sgn(&mv.get()->right) < 0;
}

int Checker::decide(const CBox& box, bool need_outside, std::size_t& split) {
  ++checker_boxes_;
  if (excluded(box) || violates_constraint(box)) return 1;
  const std::size_t nv = box.size();
  const auto in = to_mpfi(box);
  Mpfi value(eval_prec_);
  // The cheap natural extensions first: most leaves are confirmed by them.
  const bool defined = !need_outside && enclose_value(in, value);
  if (defined && mpfr_sgn(&value.get()->right) < 0) return 1;
  // The affine form before the gradient's forms: it costs less than the gradient of a long F, and on
  // boundary-layer-cart's state-dependent certificates they confirm no box that it leaves.
  if (defined && affine_negative(in)) return 1;
  std::vector<Mpfi> g;
  std::vector<char> ok;
  const bool grad_ok = enclose_gradient(in, g, ok);
  // Width times the derivative's magnitude; a side without a derivative enclosure counts with the
  // largest magnitude of the others (and the width alone when there is none).
  std::vector<double> mag(nv, 1.0);
  double largest = 0;
  bool any = false;
  for (std::size_t i = 0; i < nv; ++i) {
    if (!ok[i]) continue;
    Mpfi a(eval_prec_);
    mpfi_abs(a.get(), g[i].get());
    mag[i] = mpfr_get_d(&a.get()->right, MPFR_RNDU);
    largest = any ? std::max(largest, mag[i]) : mag[i];
    any = true;
  }
  split = 0;
  double best = -1;
  for (std::size_t i = 0; i < nv; ++i) {
    double score = (box[i].hi - box[i].lo) * (ok[i] ? mag[i] : any ? largest : 1.0);
    if (std::isnan(score)) score = INFINITY;
    if (score > best && box[i].hi > box[i].lo) best = score, split = i;
  }
  if (!defined || !grad_ok) return 0;  // F not proved defined on the box, or no derivative enclosure
  if (mean_value_negative(in, g, ok)) return 1;
  // Monotone faces: where dF/dv_i has a sign on B, sup F lies on the face where v_i is largest
  // (smallest); on that face the derivatives are enclosed again and more sides may be fixed.
  std::vector<Mpfi> face = in;
  std::vector<bool> fixed(nv, false);
  for (std::size_t round = 0; round < nv; ++round) {
    bool reduced = false;
    for (std::size_t i = 0; i < nv; ++i) {
      if (fixed[i] || !ok[i] || box[i].hi == box[i].lo) continue;
      if (mpfr_sgn(&g[i].get()->left) >= 0) mpfi_set_d(face[i].get(), box[i].hi), fixed[i] = reduced = true;
      else if (mpfr_sgn(&g[i].get()->right) <= 0) mpfi_set_d(face[i].get(), box[i].lo), fixed[i] = reduced = true;
    }
    if (!reduced) break;
    if (!enclose_value(face, value)) return 0;
    if (mpfr_sgn(&value.get()->right) < 0) return 1;
    if (!enclose_gradient(face, g, ok)) return 0;
    if (mean_value_negative(face, g, ok)) return 1;
  }
  return 0;
}

bool Checker::confirm(const CBox& leaf, bool need_outside, std::size_t& boxes_used) {
  std::vector<CBox> stack{leaf};
  boxes_used = 0;
  while (!stack.empty()) {
    CBox box = std::move(stack.back());
    stack.pop_back();
    if (++boxes_used > options_.max_boxes_per_leaf) return false;
    std::size_t d = 0;
    if (decide(box, need_outside, d) == 1) continue;
    const double m = 0.5 * box[d].lo + 0.5 * box[d].hi;
    if (!(box[d].lo < m && m < box[d].hi)) return false;  // nothing left to split
    CBox lo = box, hi = box;
    lo[d].hi = m;
    hi[d].lo = m;
    stack.push_back(std::move(hi));
    stack.push_back(std::move(lo));
  }
  return true;
}

void Checker::check_witness(std::size_t leaf, const CBox& box, const std::vector<double>& point, bool whole,
                            const std::vector<bool>& kept) {
  const std::string name = "leaf " + std::to_string(leaf);
  if (point.size() != num_vars_) malformed(name + ": the witness has " + std::to_string(point.size()) + " coordinates");
  std::vector<Mpfi> in;
  for (std::size_t i = 0; i < num_vars_; ++i) {
    const Range& r = i < states_.size() ? states_[i] : params_[i - states_.size()];
    in.emplace_back(prec_);
    if (whole && kept[i]) {
      mpfi_interv_d(in.back().get(), box[i].lo, box[i].hi);
      continue;
    }
    const double x = point[i];
    if (double_le_text(x, r.hi_text, prec_) && double_ge_text(x, r.lo_text, prec_)) {
      mpfi_set_d(in.back().get(), x);
    } else if (r.lo_text == r.hi_text) {
      enclose_text(in.back().get(), r.lo_text);  // a one-point range: its exact value
    } else {
      throw Rejected{name + ": the witness coordinate " + names_[i] + " lies outside the written range"};
    }
  }
  if (!exclude_.empty()) {
    bool outside = false;
    for (std::size_t i = 0; i < states_.size() && !outside; ++i)
      outside = mpfr_cmp(&in[i].get()->right, &exclude_lo_[i].get()->left) <= 0 ||
                mpfr_cmp(&in[i].get()->left, &exclude_hi_[i].get()->right) >= 0;
    if (!outside) throw Rejected{name + ": the witness lies inside the exclude box"};
  }
  for (std::size_t k = 0; k < witness_constraints_.size(); ++k) {
    witness_constraints_[k].evaluate(in);
    if (!witness_constraints_[k].valid(0) || mpfr_sgn(&witness_constraints_[k].output(0).get()->right) > 0)
      throw Rejected{name + ": the witness does not satisfy constraints[" + std::to_string(k) + "]"};
  }
  if (!nonnegative(in, whole ? kept : std::vector<bool>(num_vars_, false)))
    throw Rejected{name + ": F >= 0 is not confirmed at the witness"};
}

bool Checker::nonnegative(const std::vector<Mpfi>& point, const std::vector<bool>& kept) {
  std::vector<std::vector<Mpfi>> stack{point};
  std::size_t used = 0;
  Mpfi v(eval_prec_);
  std::vector<Mpfi> g;
  std::vector<char> ok;
  while (!stack.empty()) {
    std::vector<Mpfi> in = std::move(stack.back());
    stack.pop_back();
    if (++used > options_.max_boxes_per_leaf) return false;
    witness_value_->evaluate(in);
    if (witness_value_->valid(0) && mpfr_sgn(&witness_value_->output(0).get()->left) >= 0) continue;
    // The kept sides: the enclosures of a box, then bisection of the widest kept side.
    std::size_t widest = num_vars_;
    double best = 0;
    for (std::size_t i = 0; i < num_vars_; ++i) {
      if (!kept[i]) continue;
      const double w = mpfr_get_d(&in[i].get()->right, MPFR_RNDU) - mpfr_get_d(&in[i].get()->left, MPFR_RNDD);
      if (w > best) best = w, widest = i;
    }
    if (widest == num_vars_) return false;  // a point: nothing left to try
    if (enclose_value(in, v) && mpfr_sgn(&v.get()->left) >= 0) continue;
    if (enclose_gradient(in, g, ok)) {
      for (std::size_t i = 0; i < num_vars_; ++i) ok[i] = ok[i] && kept[i];
      if (mean_value(in, g, ok, v) && mpfr_sgn(&v.get()->left) >= 0) continue;
    }
    const double lo = mpfr_get_d(&in[widest].get()->left, MPFR_RNDD), hi = mpfr_get_d(&in[widest].get()->right, MPFR_RNDU);
    const double m = 0.5 * lo + 0.5 * hi;
    if (!(lo < m && m < hi)) return false;
    std::vector<Mpfi> a = in, b = in;
    mpfi_interv_d(a[widest].get(), lo, m);
    mpfi_interv_d(b[widest].get(), m, hi);
    stack.push_back(std::move(a));
    stack.push_back(std::move(b));
  }
  return true;
}

ReplayReport Checker::run(const Json& cert) {
  ReplayReport rep;
  rep.command = text_of(field(cert, "command", "certificate"), "command");
  if (rep.command != "verify" && rep.command != "pave") malformed("command: expected verify or pave");
  if (cert.contains("proof_seconds") && cert.at("proof_seconds").is_number())
    rep.proof_seconds = cert.at("proof_seconds").get<double>();
  std::vector<bool> kept(num_vars_, false);
  if (rep.command == "pave") {
    const Json& paved = field(cert, "paved", "certificate");
    if (!paved.is_array() || paved.empty()) malformed("paved: expected parameter names");
    for (const auto& p : paved) {
      const std::string name = text_of(p, "paved");
      std::size_t k = 0;
      while (k < num_vars_ && names_[k] != name) ++k;
      if (k < states_.size() || k >= num_vars_) malformed("paved: '" + name + "' is not a parameter");
      paved_.push_back(k);
      kept[k] = true;
    }
  }
  const Json& t = field(cert, "tree", "certificate");
  const Json& root_json = field(t, "root", "tree");
  if (!root_json.is_array() || root_json.size() != num_vars_) malformed("tree.root: expected one side per variable");
  CBox root(num_vars_);
  for (std::size_t i = 0; i < num_vars_; ++i) {
    root[i] = read_pair(root_json[i], "tree.root");
    const Side& e = i < states_.size() ? states_[i].enclosure : params_[i - states_.size()].enclosure;
    if (root[i].lo != e.lo || root[i].hi != e.hi)
      throw Rejected{"tree root: the side of '" + names_[i] + "' " + format_side(root[i]) +
                     " is not the enclosure of its range " + format_side(e)};
  }
  const Json& bytes_json = field(t, "bytes", "tree");
  const Json& leaves_json = field(t, "leaves", "tree");
  if (!bytes_json.is_number_unsigned() || !leaves_json.is_number_unsigned()) malformed("tree: bytes and leaves must be counts");
  const std::vector<std::uint8_t> bytes =
      decode_packed(text_of(field(t, "data", "tree"), "tree.data"), bytes_json.get<std::size_t>(), "tree");
  std::vector<double> points;
  if (t.contains("split_points")) {
    if (!t.at("split_points").is_array()) malformed("tree.split_points: expected an array");
    for (const auto& v : t.at("split_points")) points.push_back(exact_double(v, "tree.split_points"));
  }
  std::map<std::size_t, std::vector<double>> witnesses;
  if (t.contains("witnesses")) {
    const Json& w = t.at("witnesses");
    if (!w.is_array()) malformed("tree.witnesses: expected an array");
    for (const auto& item : w) {
      const Json& leaf = field(item, "leaf", "tree.witnesses");
      if (!leaf.is_number_unsigned()) malformed("tree.witnesses: leaf must be an index");
      std::vector<double> pt;
      const Json& pj = field(item, "point", "tree.witnesses");
      if (!pj.is_array()) malformed("tree.witnesses: point must be an array");
      for (const auto& v : pj) pt.push_back(exact_double(v, "tree.witnesses"));
      witnesses[leaf.get<std::size_t>()] = pt;
    }
  }

  // Preorder walk (lower child first); each stack entry is a box and whether it is still a paver-level
  // box (pave: reached from the root through splits of paved sides only).
  struct Entry {
    CBox box;
    bool paver_level;
    long paver_box;  // index of the enclosing paver box, -1 above them
  };
  std::vector<Entry> stack{{root, rep.command == "pave", -1}};
  std::vector<int> paver_class;  // 0 certified, 1 refuted, 2 undecided, 3 vacuous
  std::vector<std::array<std::size_t, 6>> paver_counts;
  std::size_t pos = 0, point_index = 0, leaf = 0;
  auto is_paved = [&](std::size_t d) {
    for (std::size_t k : paved_) if (k == d) return true;
    return false;
  };
  while (!stack.empty()) {
    Entry e = std::move(stack.back());
    stack.pop_back();
    if (pos >= bytes.size()) throw Rejected{"tree: incomplete, leaf " + std::to_string(leaf) + " is missing (the leaves do not cover the box)"};
    const std::uint8_t code = bytes[pos++];
    if (code & 0x80) {
      if (e.paver_level) {
        e.paver_box = static_cast<long>(paver_counts.size());
        paver_counts.push_back({0, 0, 0, 0, 0, 0});
      }
      const unsigned verdict = (code >> 4) & 7;
      if (verdict > 5) malformed("tree: leaf " + std::to_string(leaf) + " has verdict code " + std::to_string(verdict));
      const bool has_witness = witnesses.count(leaf) > 0;
      const bool refuted = verdict == 1 || verdict == 5;
      if (refuted != has_witness)
        throw Rejected{"leaf " + std::to_string(leaf) + (refuted ? ": refuted without a witness" : ": a witness on a leaf that is not refuted")};
      std::size_t used = 0;
      switch (verdict) {
        case 0:
        case 2:
        case 3:
          if (!confirm(e.box, verdict != 0, used))
            throw Rejected{"leaf " + std::to_string(leaf) + " (" +
                           (verdict == 0 ? "proved" : verdict == 2 ? "excluded" : "constraint") +
                           "): not confirmed after " + std::to_string(used - 1) + " checker boxes"};
          if (used > 1) ++rep.split_leaves;
          break;
        case 1:
        case 5:
          if (verdict == 5 && rep.command != "pave") malformed("tree: a whole-box witness outside a paving");
          check_witness(leaf, e.box, witnesses.at(leaf), verdict == 5, kept);
          break;
        default: break;
      }
      ++rep.counts[verdict];
      if (e.paver_box >= 0) ++paver_counts[static_cast<std::size_t>(e.paver_box)][verdict];
      ++leaf;
      continue;
    }
    if (pos >= bytes.size()) malformed("tree: a split without its side");
    const unsigned kind = code, dim = bytes[pos++];
    if (kind > 4 || dim >= num_vars_) malformed("tree: bad split code at byte " + std::to_string(pos - 2));
    const double l = e.box[dim].lo, u = e.box[dim].hi;
    double cut = 0;
    switch (kind) {
      case 0: {
        const int saved = std::fegetround();
        std::fesetround(FE_UPWARD);
        volatile double a = l * 0.5, b = u * 0.5;
        volatile double m = a + b;
        std::fesetround(saved);
        cut = m;
        break;
      }
      case 1: cut = l * 0.5 + u * 0.5; break;
      case 2:
      case 3:
        if (exclude_.empty() || dim >= states_.size()) malformed("tree: an exclude split without an exclude box");
        cut = kind == 2 ? exclude_[dim].lo : exclude_[dim].hi;
        break;
      default:
        if (point_index >= points.size()) malformed("tree: more explicit splits than split_points");
        cut = points[point_index++];
        break;
    }
    cut = std::min(std::max(cut, l), u);
    const bool paver_level = e.paver_level && is_paved(dim);
    if (e.paver_level && !paver_level) {
      e.paver_box = static_cast<long>(paver_counts.size());
      paver_counts.push_back({0, 0, 0, 0, 0, 0});
    }
    Entry lo{e.box, paver_level, e.paver_box}, hi{e.box, paver_level, e.paver_box};
    lo.box[dim].hi = cut;
    hi.box[dim].lo = cut;
    stack.push_back(std::move(hi));
    stack.push_back(std::move(lo));
  }
  if (pos != bytes.size()) throw Rejected{"tree: data after the last leaf"};
  if (leaf != leaves_json.get<std::size_t>())
    throw Rejected{"tree: " + std::to_string(leaf) + " leaves, the certificate says " + std::to_string(leaves_json.get<std::size_t>())};
  for (const auto& [k, w] : witnesses)
    if (k >= leaf) throw Rejected{"tree.witnesses: leaf " + std::to_string(k) + " does not exist"};
  rep.leaves = leaf;
  const Json& claim = field(cert, "claim", "certificate");
  if (rep.command == "verify") {
    const std::string status = rep.counts[1] + rep.counts[5] > 0 ? "refuted"
                               : rep.counts[4] > 0               ? "unknown"
                               : rep.counts[0] == 0              ? "vacuous"
                                                                 : "proved";
    const std::string claimed = text_of(field(claim, "status", "claim"), "claim.status");
    if (claimed != status) throw Rejected{"claim: status " + claimed + ", but the leaves show " + status};
    rep.status = status;
  } else {
    std::size_t cls[4] = {0, 0, 0, 0};
    for (const auto& c : paver_counts) {
      if (c[1] + c[5] > 0) ++cls[1];
      else if (c[4] > 0) ++cls[2];
      else if (c[0] > 0) ++cls[0];
      else ++cls[3];
    }
    const char* keys[4] = {"certified", "refuted", "undecided", "vacuous"};
    rep.status.clear();
    for (int k = 0; k < 4; ++k) {
      const Json& v = field(claim, keys[k], "claim");
      if (!v.is_number_unsigned()) malformed(std::string("claim.") + keys[k] + ": expected a count");
      if (v.get<std::size_t>() != cls[k])
        throw Rejected{std::string("claim: ") + std::to_string(v.get<std::size_t>()) + " " + keys[k] +
                       " parameter boxes, the leaves show " + std::to_string(cls[k])};
      rep.status += (k ? ", " : "") + std::to_string(cls[k]) + " " + keys[k];
    }
  }
  rep.checker_boxes = checker_boxes_;
  rep.confirmed = true;
  return rep;
}

}  // namespace

std::vector<std::uint8_t> decode_packed(const std::string& text, std::size_t expected, const std::string& where) {
  std::vector<std::uint8_t> z;
  std::uint32_t acc = 0;
  int bits = 0;
  for (char c : text) {
    if (c == '=') break;
    const char* p = c ? std::strchr(kBase64, c) : nullptr;
    if (!p) malformed(where + ".data: not base64");
    acc = (acc << 6) | static_cast<std::uint32_t>(p - kBase64);
    bits += 6;
    if (bits >= 8) {
      bits -= 8;
      z.push_back(static_cast<std::uint8_t>((acc >> bits) & 0xFF));
    }
  }
  // zlib expands by at most about 1032:1, so a larger count is not this data's.
  if (expected > 1100 * z.size() + 64) malformed(where + ".bytes: larger than " + where + ".data can hold");
  std::vector<std::uint8_t> out(expected + 1);
  uLongf size = static_cast<uLongf>(out.size());
  if (uncompress(out.data(), &size, z.data(), static_cast<uLong>(z.size())) != Z_OK)
    malformed(where + ".data: not zlib data of " + where + ".bytes bytes");
  out.resize(size);
  if (out.size() != expected) malformed(where + ".data: holds " + std::to_string(out.size()) + " bytes, " + where + ".bytes says " +
                                        std::to_string(expected));
  return out;
}

ReplayReport replay_certificate(const Json& certificate, const ReplayOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  if (!certificate.is_object() || !certificate.contains("format") || certificate.at("format") != "sliver-certificate")
    malformed("not a sliver certificate (format)");
  const Json& version = field(certificate, "version", "certificate");
  if (!version.is_number_integer() || version.get<long>() != 1)
    malformed("unsupported certificate version (this checker reads version 1)");
  ReplayReport rep;
  try {
    Checker checker(certificate, options);
    rep = checker.run(certificate);
  } catch (const Rejected& r) {
    rep.confirmed = false;
    rep.failure = r.message;
  } catch (const nlohmann::json::exception& e) {
    malformed(e.what());
  }
  rep.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return rep;
}

}  // namespace sliver::check
