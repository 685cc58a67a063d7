#include "synthesis/certified_tuning.hpp"

#include "numerics/interrupt.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <optional>
#include <boost/random/uniform_real_distribution.hpp>
#include <random>
#include <set>
#include <sstream>
#include <stdexcept>
#include <tuple>

#include "numerics/decimal.hpp"
#include "numerics/rounding.hpp"
#include "verify/paver.hpp"
#include "verify/supremum_bound.hpp"

namespace sliver::synthesis {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr std::size_t kMaxCornerDimension = 12;

// Where the gains and the sampled variables sit in the problem's variable vector (states, params).
struct Layout {
  std::vector<std::size_t> gain;     // variable index of gain i
  std::vector<std::size_t> sampled;  // every other variable
  std::size_t num_states = 0, num_variables = 0;
  std::vector<bool> gain_constraint;  // constraint k depends on a gain: the region moves with k
  bool moving_region = false;         // some constraint does

  // Writes the gains k into their slots of a full variable vector.
  void insert_gains(std::vector<double>& point, const Eigen::VectorXd& k) const {
    for (std::size_t i = 0; i < gain.size(); ++i) point[gain[i]] = k[static_cast<Eigen::Index>(i)];
  }
};

// The variable index of the parameter `name`, or nullopt.
std::optional<std::size_t> parameter_variable(const verify::ItoProblem& problem, const std::string& name) {
  for (std::size_t p = 0; p < problem.params.size(); ++p)
    if (problem.params[p].name == name) return problem.states.size() + p;
  return std::nullopt;
}

Layout make_layout(const verify::ItoProblem& problem, const std::vector<GainRange>& gains) {
  Layout l;
  l.num_states = problem.states.size();
  l.num_variables = problem.num_variables();
  const auto names = problem.variable_names();
  for (const auto& g : gains) {
    const auto at = parameter_variable(problem, g.name);
    if (!at) throw std::invalid_argument("gain '" + g.name + "' is not a parameter of the problem");
    if (std::find(l.gain.begin(), l.gain.end(), *at) != l.gain.end())
      throw std::invalid_argument("gain '" + g.name + "' is listed twice");
    if (!(std::isfinite(g.lower) && std::isfinite(g.upper)) || g.lower > g.upper)
      throw std::invalid_argument("gain '" + g.name + "' has an empty, inverted or unbounded range");
    l.gain.push_back(*at);
  }
  if (gains.empty()) throw std::invalid_argument("no gains to tune");
  for (std::size_t v = 0; v < l.num_variables; ++v)
    if (std::find(l.gain.begin(), l.gain.end(), v) == l.gain.end()) l.sampled.push_back(v);
  for (const auto& text : problem.constraints) {
    bool depends = false;
    try {
      const expr::Expr h = expr::parse_expression(text, names, problem.constants);
      for (std::size_t g : l.gain) depends = depends || h.depends_on(static_cast<int>(g));
    } catch (const std::exception&) {
      depends = true;  // compile_condition reports the error
    }
    l.gain_constraint.push_back(depends);
    l.moving_region = l.moving_region || depends;
  }
  return l;
}

// A double inside the written range for sampling: the inner range when it exists, else the nearest
// double of the enclosure's midpoint (a thin decimal range such as [0.1, 0.1]).
std::pair<double, double> sample_bounds(const verify::VariableRange& r) {
  if (!is_empty(r.inner)) return {r.inner.lower(), r.inner.upper()};
  const double m = 0.5 * r.outer.lower() + 0.5 * r.outer.upper();
  return {m, m};
}

// The problem's sample points and the weights that make F / w comparable across the region.
class SampleSet {
 public:
  SampleSet(const verify::ItoProblem& problem, const verify::CompiledCondition& condition, const Layout& layout,
            std::size_t random_count, std::uint64_t seed)
      : problem_(problem), condition_(condition), layout_(layout), constraint_ws_(condition.constraints.size()) {
    for (std::size_t i = 0; i < layout.num_states; ++i) {
      const auto [lo, hi] = sample_bounds(problem.states[i]);
      half_width_.push_back(std::max({std::abs(lo), std::abs(hi), 1e-300}));
    }
    add_corners(false);
    if (!problem.exclude.empty()) add_corners(true);
    // Half the random points are uniform in the region, a quarter on the faces of the exclude box
    // and a quarter on the faces of the state box: near the exclude box the linear rate q^T|x|
    // dominates a quadratic decrease, and the extreme states are where the drift is largest, so the
    // worst points of F tend to lie there. Parameters are at a corner of their box half the time.
    std::mt19937_64 rng(seed * 0x9E3779B97F4A7C15ULL + 0x5DEECE66DULL);
    auto uniform = [&rng](double lo, double hi) {
      // Boost's distribution: the same samples with every standard library.
      return std::min(hi, boost::random::uniform_real_distribution<double>(lo, std::nextafter(hi, kInf))(rng));
    };
    std::vector<double> point(layout.num_variables, 0.0);
    for (std::size_t tries = 0; count() < corners_ + random_count && tries < 50 * random_count + 50; ++tries) {
      const std::size_t kind = tries % 4;  // 0, 1: uniform; 2: exclude faces; 3: state box faces
      for (std::size_t v : layout.sampled) {
        const auto [lo, hi] = sample_bounds(problem.variable(v));
        const bool corner = v >= layout.num_states && kind >= 2 && (rng() & 1u);
        point[v] = corner ? ((rng() & 1u) ? hi : lo) : uniform(lo, hi);
      }
      if (kind >= 2 && layout.num_states > 0) {
        const bool on_exclude = kind == 2 && !problem.exclude.empty();
        if (on_exclude)
          for (std::size_t i = 0; i < layout.num_states; ++i) {
            const Interval e = problem.exclude[i].outer;
            point[i] = uniform(e.lower(), e.upper());
          }
        const std::size_t face = rng() % layout.num_states;
        const auto [lo, hi] = on_exclude ? std::pair<double, double>(problem.exclude[face].outer.lower(),
                                                                      problem.exclude[face].outer.upper())
                                         : sample_bounds(problem.states[face]);
        point[face] = (rng() & 1u) ? hi : lo;
      }
      add(point);
    }
  }

  std::size_t count() const { return points_.size(); }
  const std::vector<double>& point(std::size_t j) const { return points_[j]; }
  double weight(std::size_t j) const { return weights_[j]; }

  // Adds a region point (values of the gain slots are ignored); false if outside or already there.
  bool add(std::vector<double> point) {
    for (std::size_t g : layout_.gain) point[g] = 0;
    if (!in_region(point)) return false;
    if (!known_.insert(point).second) return false;
    weights_.push_back(weight_of(point));
    points_.push_back(std::move(point));
    return true;
  }

  double weight_of(const std::vector<double>& point) const {
    double z2 = 0;
    for (std::size_t i = 0; i < layout_.num_states; ++i) z2 += (point[i] / half_width_[i]) * (point[i] / half_width_[i]);
    return std::max(z2, 1e-6);
  }

  bool in_region(const std::vector<double>& point) const {
    if (!problem_.exclude.empty()) {
      bool inside = true;
      for (std::size_t i = 0; i < layout_.num_states; ++i) {
        const Interval e = problem_.exclude[i].outer;
        inside = inside && point[i] > e.lower() && point[i] < e.upper();
      }
      if (inside) return false;
    }
    return constraints_hold(point, false);
  }

  // Is sample j in the region at the gains k? Only the constraints that depend on the gains can
  // say no (the others were checked when it was added).
  bool in_region_at(std::size_t j, const Eigen::VectorXd& k) {
    if (!layout_.moving_region) return true;
    scratch_ = points_[j];
    layout_.insert_gains(scratch_, k);
    return constraints_hold(scratch_, true);
  }

  // The point with its gain slots filled: the constraints of one kind (gain-dependent or not) hold.
  bool constraints_hold(const std::vector<double>& point, bool gain_dependent) const {
    for (std::size_t c = 0; c < condition_.constraints.size(); ++c) {
      if (layout_.gain_constraint[c] != gain_dependent) continue;
      double value = 0;
      condition_.constraints[c].evaluate(point.data(), &value, constraint_ws_[c]);
      if (!(value <= 0)) return false;
    }
    return true;
  }

 private:
  // The corners of the state x parameter box, or of the exclude box x parameter box.
  void add_corners(bool exclude_box) {
    const auto& s = layout_.sampled;
    if (s.size() > kMaxCornerDimension) return;
    std::vector<double> point(layout_.num_variables, 0.0);
    for (std::size_t mask = 0; mask < (std::size_t{1} << s.size()); ++mask) {
      for (std::size_t b = 0; b < s.size(); ++b) {
        const std::size_t v = s[b];
        const bool high = (mask >> b) & 1u;
        if (exclude_box && v < layout_.num_states) {
          const Interval e = problem_.exclude[v].outer;  // its boundary belongs to the region
          point[v] = high ? e.upper() : e.lower();
        } else {
          const auto [lo, hi] = sample_bounds(problem_.variable(v));
          point[v] = high ? hi : lo;
        }
      }
      add(point);
    }
    corners_ = points_.size();
  }

  const verify::ItoProblem& problem_;
  const verify::CompiledCondition& condition_;
  const Layout& layout_;
  std::vector<double> half_width_;
  std::vector<double> scratch_;
  std::vector<std::vector<double>> points_;
  std::set<std::vector<double>> known_;  // points_ as a set, for the duplicate test
  mutable std::vector<expr::Workspace<double>> constraint_ws_;  // one per constraint tape
  std::vector<double> weights_;
  std::size_t corners_ = 0;
};

// Double-precision evaluation of tapes whose gradient outputs follow the value (value_and_gradient
// layout), at a sample point with the gains inserted.
class PointEvaluator {
 public:
  PointEvaluator(const expr::Tape& value_and_gradient, const Layout& layout)
      : tape_(value_and_gradient), layout_(layout), outputs_(static_cast<std::size_t>(value_and_gradient.num_outputs())) {}

  // Value at the point with the gains k; dvalue/dk into `gradient` when not null.
  double operator()(const std::vector<double>& point, const Eigen::VectorXd& k, double* gradient) {
    input_ = point;
    layout_.insert_gains(input_, k);
    tape_.evaluate(input_.data(), outputs_.data(), ws_);
    if (gradient != nullptr)
      for (std::size_t i = 0; i < layout_.gain.size(); ++i) gradient[i] = outputs_[1 + layout_.gain[i]];
    return outputs_[0];
  }

 private:
  const expr::Tape& tape_;
  const Layout& layout_;
  std::vector<double> input_, outputs_;
  expr::Workspace<double> ws_;
};

expr::Tape value_and_gradient_tape(const expr::Expr& e, std::size_t num_variables) {
  std::vector<expr::Expr> outputs{e};
  for (std::size_t v = 0; v < num_variables; ++v) outputs.push_back(expr::differentiate(e, static_cast<int>(v)));
  return expr::Tape::compile(outputs, static_cast<int>(num_variables));
}

std::string gains_text(const Eigen::VectorXd& k) {
  std::string s = "(";
  for (Eigen::Index i = 0; i < k.size(); ++i) s += (i ? ", " : "") + format_double(k[i]);
  return s + ")";
}

class Tuner {
 public:
  Tuner(const verify::ItoProblem& problem, const std::vector<GainRange>& gains, const TuningObjective& objective,
        const TuningOptions& options)
      : problem_(problem),
        gains_(gains),
        objective_(objective),
        options_(options),
        layout_(make_layout(problem, gains)),
        condition_(verify::compile_condition(problem)),
        samples_(problem, condition_, layout_, options.samples, options.search.seed),
        condition_eval_(condition_.value_and_gradient, layout_) {
    const std::size_t n = gains.size();
    lower_.resize(static_cast<Eigen::Index>(n));
    upper_.resize(static_cast<Eigen::Index>(n));
    for (std::size_t i = 0; i < n; ++i) {
      lower_[static_cast<Eigen::Index>(i)] = gains[i].lower;
      upper_[static_cast<Eigen::Index>(i)] = gains[i].upper;
    }
    switch (objective.kind) {
      case TuningObjectiveKind::amplitude: {
        if (objective.amplitude.empty()) throw std::invalid_argument("the amplitude objective has no expression");
        expr::Expr a;
        try {
          a = expr::parse_expression(objective.amplitude, problem.variable_names(), problem.constants);
        } catch (const std::exception& e) {
          throw std::invalid_argument(std::string("objective expression: ") + e.what());
        }
        amplitude_tape_ = expr::Tape::compile({a}, static_cast<int>(layout_.num_variables));
        amplitude_guards_ = verify::collect_domain_guards(a, static_cast<int>(layout_.num_variables));
        amplitude_gradient_tape_ = value_and_gradient_tape(a, layout_.num_variables);
        amplitude_eval_.emplace(amplitude_gradient_tape_, layout_);
        break;
      }
      case TuningObjectiveKind::black_box:
        if (!objective.black_box) throw std::invalid_argument("the black-box objective has no function");
        break;
      case TuningObjectiveKind::certified_box:
        if (objective.paved.empty()) throw std::invalid_argument("the certified-box objective paves no parameter");
        for (const auto& name : objective.paved) {
          const auto at = parameter_variable(problem, name);
          if (!at || std::find(layout_.gain.begin(), layout_.gain.end(), *at) != layout_.gain.end())
            throw std::invalid_argument("paved name '" + name + "' is not a parameter other than the gains");
          paved_.push_back(*at);
          const Interval r = problem.variable(*at).outer;
          paved_width_ = std::max(paved_width_, r.upper() - r.lower());
        }
        break;
    }
  }

  TuningResult run() {
    const auto start = std::chrono::steady_clock::now();
    if (options_.progress && !options_.search.progress)
      options_.search.progress = [this](int evaluations, double best) {
        note("search: " + std::to_string(evaluations) + " evaluations, best objective " + format_double(best));
      };
    margin_ = options_.margin;
    const bool uses_samples = objective_.kind != TuningObjectiveKind::certified_box;

    const GlobalSearchResult global = global_search(global_nlp(), options_.search);
    result_.evaluations += global.evaluations;
    note("global search " + to_string(options_.search.global) + ": " + std::to_string(global.evaluations) +
         " evaluations, best " + gains_text(global.best.k) + " objective " + format_double(global.best.objective));
    Eigen::VectorXd k = global.best.k;
    if (k.size() != static_cast<Eigen::Index>(gains_.size())) throw std::invalid_argument("the global search returned no point");
    verify_candidate(k, "global");

    LocalMethod local = options_.search.local;
    if (local == LocalMethod::automatic)
      local = objective_.kind == TuningObjectiveKind::certified_box ? LocalMethod::none
              : objective_.kind == TuningObjectiveKind::amplitude   ? LocalMethod::ipopt
                                                                    : LocalMethod::cobyla;
    result_.local = local;
    if (objective_.kind == TuningObjectiveKind::certified_box && local != LocalMethod::none) {
      int evaluations = 0;
      BoxSearchOptions o = options_.search;
      o.local = local;
      k = local_refine(global_nlp(), k, o, evaluations).k;
      result_.evaluations += evaluations;
      verify_candidate(k, "local");
      tighten();
      return finish(start);
    }
    if (!uses_samples) {
      tighten();
      return finish(start);
    }

    // Counterexample rounds: refine, verify, learn from the witness, deepen the margin.
    const double scale = typical_condition_scale(k);
    for (int round = 1; round <= options_.rounds; ++round) {
      result_.rounds = round;
      Eigen::VectorXd next;
      if (local == LocalMethod::none) {
        const GlobalSearchResult g = global_search(global_nlp(), options_.search);
        result_.evaluations += g.evaluations;
        next = g.best.k;
      } else {
        next = refine(k, local);
      }
      k = next;
      if (verify_candidate(k, "round " + std::to_string(round))) break;
      const TunedCandidate& c = result_.candidates.back();
      if (c.witness) {
        samples_.add(c.witness->point);
        add_worst_point_near(c.witness->point, k);
      }
      // The samples alone converge slowly onto a boundary that is a continuum: the margin grows too.
      margin_ = margin_ <= 0 ? 1e-3 * scale : std::min(3 * margin_, scale);
    }

    // Still nothing proved: walk from the best point toward the deepest one the global search saw.
    if (!result_.any_proved() && global.most_feasible.k.size() == k.size()) {
      const Eigen::VectorXd deep = global.most_feasible.k;
      for (double theta : {0.25, 0.5, 1.0})
        if (verify_candidate(k + theta * (deep - k), "backoff " + format_double(theta))) break;
    }
    tighten();
    return finish(start);
  }

 private:
  void note(const std::string& line) const {
    if (options_.progress) options_.progress(line);
  }

  // The exchange step of semi-infinite programming: from a witness, a local maximum of F / w over
  // the state x parameter box at the gains k (LN_COBYLA on the box) becomes a sample too, so the
  // next candidate has to satisfy the worst nearby point, not just the one the verifier met first.
  void add_worst_point_near(const std::vector<double>& witness, const Eigen::VectorXd& k) {
    const auto m = static_cast<Eigen::Index>(layout_.sampled.size());
    if (m == 0) return;
    BoxNlp nlp;
    nlp.lower.resize(m);
    nlp.upper.resize(m);
    Eigen::VectorXd start(m);
    for (Eigen::Index i = 0; i < m; ++i) {
      const auto [lo, hi] = sample_bounds(problem_.variable(layout_.sampled[static_cast<std::size_t>(i)]));
      nlp.lower[i] = lo;
      nlp.upper[i] = hi;
      start[i] = std::clamp(witness[layout_.sampled[static_cast<std::size_t>(i)]], lo, hi);
    }
    std::vector<double> point = witness;
    auto place = [this, &point](const Eigen::VectorXd& v) {
      for (std::size_t i = 0; i < layout_.sampled.size(); ++i) point[layout_.sampled[i]] = v[static_cast<Eigen::Index>(i)];
    };
    nlp.objective = [&](const Eigen::VectorXd& v, Eigen::VectorXd*) {
      place(v);
      // Outside the region (at these gains): not a counterexample.
      if (!samples_.in_region(point) || !samples_.constraints_hold(point, true)) return kInf;
      return -condition_eval_(point, k, nullptr) / samples_.weight_of(point);
    };
    BoxSearchOptions o;
    o.local = LocalMethod::cobyla;
    o.local_evaluations = 100 * static_cast<int>(m);
    int evaluations = 0;
    const SearchPoint worst = local_refine(nlp, start, o, evaluations);
    if (!std::isfinite(worst.objective) || worst.objective > 0) return;  // F < 0 there: nothing to learn
    place(worst.k);
    samples_.add(point);
  }

  // Median of |F_j / w_j| at k: the unit of the margin.
  double typical_condition_scale(const Eigen::VectorXd& k) {
    std::vector<double> v;
    for (std::size_t j = 0; j < samples_.count(); ++j) {
      if (!samples_.in_region_at(j, k)) continue;
      const std::vector<double>& p = samples_.point(j);
      v.push_back(std::abs(condition_eval_(p, k, nullptr) / samples_.weight(j)));
    }
    if (v.empty()) return 1;
    std::nth_element(v.begin(), v.begin() + static_cast<long>(v.size() / 2), v.end());
    const double m = v[v.size() / 2];
    return std::isfinite(m) && m > 0 ? m : 1;
  }

  // c_j(k) = F(s_j; k) / w_j + margin, with dc_j/dk; -1 (satisfied) for a sample that the gains
  // k move out of the region (a constraint that depends on the gains).
  void sample_constraints(const Eigen::VectorXd& k, Eigen::Ref<Eigen::VectorXd> c, Eigen::MatrixXd* jac,
                          Eigen::Index row0, Eigen::Index jac_cols) {
    std::vector<double> grad(gains_.size());
    for (std::size_t j = 0; j < samples_.count(); ++j) {
      const auto row = static_cast<Eigen::Index>(j);
      if (jac != nullptr) jac->row(row0 + row).head(jac_cols).setZero();
      if (!samples_.in_region_at(j, k)) {
        c[row] = -1;
        continue;
      }
      const std::vector<double>& p = samples_.point(j);
      const double w = samples_.weight(j);
      c[row] = condition_eval_(p, k, jac != nullptr ? grad.data() : nullptr) / w + margin_;
      if (jac != nullptr)
        for (std::size_t i = 0; i < gains_.size(); ++i) (*jac)(row0 + row, static_cast<Eigen::Index>(i)) = grad[i] / w;
    }
  }

  // Over every sample, in the region or not: the amplitude's sup is over the whole box. An
  // undefined value (NaN) makes it +inf: such gains are not rewarded.
  double sampled_amplitude(const Eigen::VectorXd& k) {
    double worst = 0;
    for (std::size_t j = 0; j < samples_.count(); ++j) {
      const double a = std::abs((*amplitude_eval_)(samples_.point(j), k, nullptr));
      if (std::isnan(a)) return kInf;
      worst = std::max(worst, a);
    }
    return worst;
  }

  double search_objective(const Eigen::VectorXd& k) {
    throw_if_interrupted();  // every objective evaluation is a point where SIGINT/SIGTERM stop the tuner
    switch (objective_.kind) {
      case TuningObjectiveKind::amplitude: return sampled_amplitude(k);
      case TuningObjectiveKind::black_box: {
        const double f = objective_.black_box(k);
        return std::isfinite(f) ? f : kInf;
      }
      case TuningObjectiveKind::certified_box: return -pave_fraction(k);
    }
    return kInf;
  }

  // The problem the global search sees: the objective over k, the sample constraints.
  BoxNlp global_nlp() {
    BoxNlp nlp;
    nlp.lower = lower_;
    nlp.upper = upper_;
    nlp.objective = [this](const Eigen::VectorXd& k, Eigen::VectorXd*) { return search_objective(k); };
    if (objective_.kind != TuningObjectiveKind::certified_box) {
      nlp.num_constraints = samples_.count();
      nlp.constraints = [this](const Eigen::VectorXd& k, Eigen::VectorXd& c, Eigen::MatrixXd* jac) {
        c.resize(static_cast<Eigen::Index>(samples_.count()));
        if (jac != nullptr) jac->resize(c.size(), k.size());
        sample_constraints(k, c, jac, 0, k.size());
      };
    }
    return nlp;
  }

  // Local refinement. The amplitude objective is a max over samples: refined in epigraph form,
  // minimise t subject to -t <= a(s_j; k) <= t and the sample constraints, which is smooth where
  // a and F are (Ipopt or SLSQP get the expression layer's derivatives).
  Eigen::VectorXd refine(const Eigen::VectorXd& k, LocalMethod method) {
    BoxSearchOptions o = options_.search;
    o.local = method;
    int evaluations = 0;
    if (objective_.kind != TuningObjectiveKind::amplitude) {
      BoxNlp nlp = global_nlp();
      const SearchPoint p = local_refine(nlp, k, o, evaluations);
      result_.evaluations += evaluations;
      return p.k;
    }
    const auto n = k.size();
    const double t0 = sampled_amplitude(k);
    if (!std::isfinite(t0)) return k;  // the amplitude is undefined at the start: nothing to refine
    BoxNlp nlp;
    nlp.lower.resize(n + 1);
    nlp.upper.resize(n + 1);
    nlp.lower << lower_, 0.0;
    // Room above t0: from an infeasible start the feasible gains may need a larger amplitude.
    nlp.upper << upper_, 100 * (t0 + 1);
    nlp.has_derivatives = true;
    nlp.objective = [n](const Eigen::VectorXd& z, Eigen::VectorXd* g) {
      if (g != nullptr) {
        g->setZero(n + 1);
        (*g)[n] = 1;
      }
      return z[n];
    };
    const std::size_t m = samples_.count();
    nlp.num_constraints = 3 * m;
    nlp.constraints = [this, n, m](const Eigen::VectorXd& z, Eigen::VectorXd& c, Eigen::MatrixXd* jac) {
      const Eigen::VectorXd kk = z.head(n);
      const double t = z[n];
      c.resize(static_cast<Eigen::Index>(3 * m));
      if (jac != nullptr) jac->setZero(static_cast<Eigen::Index>(3 * m), n + 1);
      sample_constraints(kk, c.head(static_cast<Eigen::Index>(m)), jac, 0, n + 1);
      std::vector<double> grad(gains_.size());
      for (std::size_t j = 0; j < m; ++j) {
        const std::vector<double>& p = samples_.point(j);
        const double a = (*amplitude_eval_)(p, kk, jac != nullptr ? grad.data() : nullptr);
        const auto up = static_cast<Eigen::Index>(m + j), down = static_cast<Eigen::Index>(2 * m + j);
        c[up] = a - t;
        c[down] = -a - t;
        if (jac != nullptr) {
          for (std::size_t i = 0; i < gains_.size(); ++i) {
            (*jac)(up, static_cast<Eigen::Index>(i)) = grad[i];
            (*jac)(down, static_cast<Eigen::Index>(i)) = -grad[i];
          }
          (*jac)(up, n) = -1;
          (*jac)(down, n) = -1;
        }
      }
    };
    Eigen::VectorXd z0(n + 1);
    z0 << k, t0;
    const SearchPoint p = local_refine(nlp, z0, o, evaluations);
    result_.evaluations += evaluations;
    return p.k.head(n);
  }

  // The problem with the gains fixed at k (exact doubles).
  verify::ItoProblem fixed_problem(const Eigen::VectorXd& k) const {
    verify::ItoProblem p = problem_;
    for (std::size_t i = 0; i < layout_.gain.size(); ++i) {
      auto& r = p.params[layout_.gain[i] - layout_.num_states];
      r.outer = r.inner = Interval(k[static_cast<Eigen::Index>(i)]);
    }
    return p;
  }

  double pave_fraction(const Eigen::VectorXd& k) {
    const verify::ItoProblem p = fixed_problem(k);
    verify::PaveOptions o;
    o.paved = paved_;
    o.tolerance = objective_.pave_tolerance > 0 ? objective_.pave_tolerance : paved_width_ / 20;
    o.min_width = min_width();
    o.quiet = true;
    o.threads = options_.threads;
    const verify::PaveResult r = verify::pave_parameters(p, condition_, o);
    // A lower bound of the certified fraction: volumes in interval arithmetic (the paver's own
    // fractions are rounded to nearest).
    UpwardRounding up;
    auto volume = [](const verify::Box& b) {
      Interval v(1.0);
      for (const Interval& side : b) v *= Interval(side.upper()) - Interval(side.lower());
      return v;
    };
    verify::Box root;
    for (std::size_t v : paved_) root.push_back(p.variable(v).outer);
    Interval certified(0.0);
    for (const auto& b : r.boxes)
      if (b.cls == verify::PaveClass::certified) certified += volume(b.box);
    const Interval total = volume(root);
    if (!(total.lower() > 0)) return 0;
    return std::max(0.0, (certified / total).lower());
  }

  double min_width() const { return options_.min_width > 0 ? options_.min_width : problem_.min_width; }

  // Verifies k, records the candidate; true when proved.
  bool verify_candidate(const Eigen::VectorXd& k, const std::string& origin) {
    TunedCandidate c;
    c.gains = k;
    c.origin = origin;
    c.search_objective = search_objective(k);
    if (objective_.kind != TuningObjectiveKind::certified_box) {
      double worst = -kInf;
      for (std::size_t j = 0; j < samples_.count(); ++j)
        if (samples_.in_region_at(j, k))
          worst = std::max(worst, condition_eval_(samples_.point(j), k, nullptr) / samples_.weight(j));
      c.sample_violation = std::max(0.0, worst);
    }
    const verify::ItoProblem fixed = fixed_problem(k);
    verify::CertifyOptions o;
    o.min_width = min_width();
    o.max_boxes = options_.verify_boxes;
    o.max_memory = options_.verify_memory;
    o.quiet = true;
    o.threads = options_.threads;
    const verify::CertifyResult r = verify::certify_ito_condition(fixed, condition_, o);
    c.status = r.status;
    c.witness = r.witness;
    c.boxes = r.boxes;
    // Every box was outside the region, which these gains made empty.
    c.vacuous = r.status == verify::CertificateStatus::vacuous;
    c.lyapunov = r.lyapunov;
    switch (objective_.kind) {
      case TuningObjectiveKind::amplitude: {
        const verify::Box box = verify::initial_box(fixed);
        bool defined = true;
        if (!amplitude_guards_.empty()) {
          UpwardRounding up;
          std::vector<Interval> values;
          expr::Workspace<Interval> ws;
          defined = verify::domain_holds(amplitude_guards_, box, values, ws);
        }
        verify::SupremumOptions so;
        so.relative_tolerance = 1e-9;
        // Undefined somewhere on the box: no finite bound of sup |a| over all of it.
        c.objective = defined ? verify::bound_supremum(amplitude_tape_, box, true, so).upper : kInf;
        break;
      }
      case TuningObjectiveKind::black_box: c.objective = c.search_objective; break;
      case TuningObjectiveKind::certified_box: c.objective = c.search_objective; break;
    }
    if (c.objective == 0) c.objective = 0.0;  // -0 (a bound of |a| that is exactly 0) reads badly
    note(origin + ": gains " + gains_text(k) + ", objective " + format_double(c.objective) + ", verifier " +
         verify::to_string(c.status) + (c.vacuous ? " (vacuous: the region is empty)" : "") +
         (c.status == verify::CertificateStatus::proved && !c.lyapunov ? " (decrease only: V not proved positive definite)" : "") + " (" +
         std::to_string(r.boxes.proved + r.boxes.refuted + r.boxes.undecided) + " boxes)");
    result_.candidates.push_back(std::move(c));
    return result_.candidates.back().certified();
  }

  // Bisection on the segment from the best proved candidate toward the best unproved one with a
  // lower objective: the proved end moves toward the boundary of what the verifier can prove.
  void tighten() {
    const auto [proved, unproved] = best_candidates();
    if (!proved || !unproved || !(result_.candidates[*unproved].objective < result_.candidates[*proved].objective))
      return;
    Eigen::VectorXd good = result_.candidates[*proved].gains, bad = result_.candidates[*unproved].gains;
    for (int step = 1; step <= options_.tighten_steps; ++step) {
      const Eigen::VectorXd mid = 0.5 * (good + bad);
      (verify_candidate(mid, "bisection " + std::to_string(step)) ? good : bad) = mid;
    }
  }

  // The least-objective certified candidate and the least-objective other one (first on ties).
  std::pair<std::optional<std::size_t>, std::optional<std::size_t>> best_candidates() const {
    std::optional<std::size_t> certified, other;
    for (std::size_t i = 0; i < result_.candidates.size(); ++i) {
      const auto& c = result_.candidates[i];
      auto& slot = c.certified() ? certified : other;
      if (!slot || c.objective < result_.candidates[*slot].objective) slot = i;
    }
    return {certified, other};
  }

  TuningResult finish(std::chrono::steady_clock::time_point start) {
    std::tie(result_.best_certified, result_.best_uncertified) = best_candidates();
    result_.samples = samples_.count();
    result_.final_margin = margin_;
    result_.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return result_;
  }

  const verify::ItoProblem& problem_;
  const std::vector<GainRange>& gains_;
  const TuningObjective& objective_;
  TuningOptions options_;  // a copy: the search's progress callback is filled in
  Layout layout_;
  verify::CompiledCondition condition_;
  SampleSet samples_;
  PointEvaluator condition_eval_;
  expr::Tape amplitude_tape_, amplitude_gradient_tape_;
  verify::DomainGuards amplitude_guards_;
  std::optional<PointEvaluator> amplitude_eval_;
  std::vector<std::size_t> paved_;
  double paved_width_ = 0;
  Eigen::VectorXd lower_, upper_;
  double margin_ = 0;
  TuningResult result_;
};

}  // namespace

TuningResult tune_certified_gains(const verify::ItoProblem& problem, const std::vector<GainRange>& gains,
                                  const TuningObjective& objective, const TuningOptions& options) {
  NearestRounding nearest;
  Tuner tuner(problem, gains, objective, options);
  return tuner.run();
}

}  // namespace sliver::synthesis
