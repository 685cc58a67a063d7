#include "synthesis/box_search.hpp"

#include <IpIpoptApplication.hpp>
#include <IpTNLP.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <map>
#include <nlopt.hpp>
#include <stdexcept>

#include "numerics/rounding.hpp"
#include "synthesis/differential_evolution.hpp"

namespace sliver::synthesis {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

const std::map<std::string, GlobalMethod>& global_names() {
  static const std::map<std::string, GlobalMethod> m = {{"GN_ISRES", GlobalMethod::isres},
                                                        {"GN_ESCH", GlobalMethod::esch},
                                                        {"GN_CRS2_LM", GlobalMethod::crs2_lm},
                                                        {"GN_DIRECT_L", GlobalMethod::direct_l},
                                                        {"DE", GlobalMethod::de}};
  return m;
}

const std::map<std::string, LocalMethod>& local_names() {
  static const std::map<std::string, LocalMethod> m = {{"auto", LocalMethod::automatic},
                                                       {"ipopt", LocalMethod::ipopt},
                                                       {"LN_COBYLA", LocalMethod::cobyla},
                                                       {"LD_SLSQP", LocalMethod::slsqp},
                                                       {"none", LocalMethod::none}};
  return m;
}

Eigen::VectorXd clamp_to_box(const BoxNlp& nlp, Eigen::VectorXd k) {
  for (Eigen::Index i = 0; i < k.size(); ++i) k[i] = std::clamp(k[i], nlp.lower[i], nlp.upper[i]);
  return k;
}

// Wraps the problem for NLopt's C-style callbacks: remembers the constraint values of the last point
// (ISRES asks for the objective and the constraints of one point in two calls) and the best and
// deepest points seen, so a search that stops early (budget, round-off) still reports them.
struct Recorder {
  const BoxNlp& nlp;
  double tolerance;
  double penalty = 0;  // > 0: the objective is penalised (methods without constraints)
  SearchPoint best, most_feasible;
  int evaluations = 0;
  Eigen::VectorXd last_k, last_c;

  std::function<void(int, double)> progress;
  std::chrono::steady_clock::time_point last_report = std::chrono::steady_clock::now();

  Recorder(const BoxNlp& problem, double tol) : nlp(problem), tolerance(tol) {}

  const Eigen::VectorXd& constraints_at(const Eigen::VectorXd& k) {
    if (last_k.size() != k.size() || last_k != k) {
      last_c.resize(static_cast<Eigen::Index>(nlp.num_constraints));
      if (nlp.num_constraints > 0) nlp.constraints(k, last_c, nullptr);
      last_k = k;
    }
    return last_c;
  }

  double record(const Eigen::VectorXd& k, Eigen::VectorXd* gradient) {
    ++evaluations;
    SearchPoint p;
    p.k = k;
    p.objective = nlp.objective(k, gradient);
    const Eigen::VectorXd& c = constraints_at(k);
    p.deepest = c.size() == 0 ? -kInf : c.maxCoeff();
    if (!c.allFinite()) p.deepest = kInf;
    p.violation = std::max(0.0, p.deepest);
    if (!std::isfinite(p.objective)) p.objective = kInf;
    if (better_point(p, best, tolerance)) best = p;
    if (p.deepest < most_feasible.deepest || most_feasible.k.size() == 0) most_feasible = p;
    if (progress && std::chrono::steady_clock::now() - last_report > std::chrono::seconds(1)) {
      last_report = std::chrono::steady_clock::now();
      progress(evaluations, best.objective);
    }
    if (penalty > 0) {
      double violation = 0;
      for (Eigen::Index j = 0; j < c.size(); ++j) violation += std::isfinite(c[j]) ? std::max(0.0, c[j]) : 1e300;
      return p.objective + penalty * violation;
    }
    return p.objective;
  }
};

double nlopt_objective(unsigned n, const double* x, double* grad, void* data) {
  auto* r = static_cast<Recorder*>(data);
  const Eigen::VectorXd k = Eigen::Map<const Eigen::VectorXd>(x, n);
  Eigen::VectorXd g;
  const double f = r->record(k, grad != nullptr ? &g : nullptr);
  if (grad != nullptr)
    for (unsigned i = 0; i < n; ++i) grad[i] = g[i];
  return std::isfinite(f) ? f : 1e300;
}

void nlopt_constraints(unsigned m, double* result, unsigned n, const double* x, double* grad, void* data) {
  auto* r = static_cast<Recorder*>(data);
  const Eigen::VectorXd k = Eigen::Map<const Eigen::VectorXd>(x, n);
  if (grad != nullptr) {
    Eigen::VectorXd c(m);
    Eigen::MatrixXd jac(m, n);
    r->nlp.constraints(k, c, &jac);
    for (unsigned j = 0; j < m; ++j) {
      result[j] = std::isfinite(c[j]) ? c[j] : 1e300;
      for (unsigned i = 0; i < n; ++i) grad[j * n + i] = jac(j, i);
    }
    return;
  }
  const Eigen::VectorXd& c = r->constraints_at(k);
  for (unsigned j = 0; j < m; ++j) result[j] = std::isfinite(c[j]) ? c[j] : 1e300;
}

nlopt::algorithm nlopt_global(GlobalMethod m) {
  switch (m) {
    case GlobalMethod::isres: return nlopt::GN_ISRES;
    case GlobalMethod::esch: return nlopt::GN_ESCH;
    case GlobalMethod::crs2_lm: return nlopt::GN_CRS2_LM;
    case GlobalMethod::direct_l: return nlopt::GN_DIRECT_L;
    case GlobalMethod::de: break;  // pagmo2, not NLopt
  }
  return nlopt::GN_ISRES;
}

std::vector<double> to_std(const Eigen::VectorXd& v) { return std::vector<double>(v.data(), v.data() + v.size()); }

// An NLopt run over the box with the recorder as objective and, when `constrained`, the problem's
// constraints as one vector constraint.
nlopt::opt make_nlopt(nlopt::algorithm algorithm, const BoxNlp& nlp, Recorder& recorder, int max_evaluations,
                      bool constrained, double feasibility_tolerance) {
  nlopt::opt opt(algorithm, static_cast<unsigned>(nlp.lower.size()));
  opt.set_lower_bounds(to_std(nlp.lower));
  opt.set_upper_bounds(to_std(nlp.upper));
  opt.set_maxeval(std::max(1, max_evaluations));
  if (constrained && nlp.num_constraints > 0)
    opt.add_inequality_mconstraint(nlopt_constraints, &recorder,
                                   std::vector<double>(nlp.num_constraints, feasibility_tolerance));
  opt.set_min_objective(nlopt_objective, &recorder);
  return opt;
}

// Runs one NLopt optimisation. NLopt's refusal of its arguments (a population too small for the
// method, say) is bad input and propagates as std::invalid_argument; its other failures (round-off
// limited, a forced stop) end the run and leave what the recorder saw.
void run_nlopt(nlopt::opt& opt, const Eigen::VectorXd& start) {
  std::vector<double> x = to_std(start);
  double f = 0;
  try {
    opt.optimize(x, f);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(std::string("NLopt ") + opt.get_algorithm_name() + " rejected the search: " + e.what());
  } catch (const std::bad_alloc&) {
    throw;
  } catch (const std::exception&) {
  }
}

// Ipopt sees the problem through this adapter: dense Jacobian, no Hessian (limited-memory updates).
class IpoptAdapter : public Ipopt::TNLP {
 public:
  IpoptAdapter(const BoxNlp& nlp, const Eigen::VectorXd& start) : nlp_(nlp), start_(start) {}
  Eigen::VectorXd solution;
  int evaluations = 0;

  bool get_nlp_info(Ipopt::Index& n, Ipopt::Index& m, Ipopt::Index& nnz_jac, Ipopt::Index& nnz_h,
                    IndexStyleEnum& style) override {
    n = static_cast<Ipopt::Index>(start_.size());
    m = static_cast<Ipopt::Index>(nlp_.num_constraints);
    nnz_jac = n * m;
    nnz_h = 0;
    style = C_STYLE;
    return true;
  }
  bool get_bounds_info(Ipopt::Index n, Ipopt::Number* xl, Ipopt::Number* xu, Ipopt::Index m, Ipopt::Number* gl,
                       Ipopt::Number* gu) override {
    for (Ipopt::Index i = 0; i < n; ++i) {
      xl[i] = nlp_.lower[i];
      xu[i] = nlp_.upper[i];
    }
    for (Ipopt::Index j = 0; j < m; ++j) {
      gl[j] = -2e19;  // Ipopt's "no bound" (nlp_lower_bound_inf is -1e19)
      gu[j] = 0;
    }
    return true;
  }
  bool get_starting_point(Ipopt::Index n, bool, Ipopt::Number* x, bool, Ipopt::Number*, Ipopt::Number*,
                          Ipopt::Index, bool, Ipopt::Number*) override {
    for (Ipopt::Index i = 0; i < n; ++i) x[i] = start_[i];
    return true;
  }
  bool eval_f(Ipopt::Index n, const Ipopt::Number* x, bool, Ipopt::Number& f) override {
    ++evaluations;
    f = nlp_.objective(Eigen::Map<const Eigen::VectorXd>(x, n), nullptr);
    return std::isfinite(f);
  }
  bool eval_grad_f(Ipopt::Index n, const Ipopt::Number* x, bool, Ipopt::Number* g) override {
    Eigen::VectorXd grad(n);
    nlp_.objective(Eigen::Map<const Eigen::VectorXd>(x, n), &grad);
    for (Ipopt::Index i = 0; i < n; ++i) g[i] = grad[i];
    return grad.allFinite();
  }
  bool eval_g(Ipopt::Index n, const Ipopt::Number* x, bool, Ipopt::Index m, Ipopt::Number* g) override {
    Eigen::VectorXd c(m);
    nlp_.constraints(Eigen::Map<const Eigen::VectorXd>(x, n), c, nullptr);
    for (Ipopt::Index j = 0; j < m; ++j) g[j] = c[j];
    return c.allFinite();
  }
  bool eval_jac_g(Ipopt::Index n, const Ipopt::Number* x, bool, Ipopt::Index m, Ipopt::Index,
                  Ipopt::Index* rows, Ipopt::Index* cols, Ipopt::Number* values) override {
    if (values == nullptr) {
      for (Ipopt::Index j = 0; j < m; ++j)
        for (Ipopt::Index i = 0; i < n; ++i) {
          rows[j * n + i] = j;
          cols[j * n + i] = i;
        }
      return true;
    }
    Eigen::VectorXd c(m);
    Eigen::MatrixXd jac(m, n);
    nlp_.constraints(Eigen::Map<const Eigen::VectorXd>(x, n), c, &jac);
    for (Ipopt::Index j = 0; j < m; ++j)
      for (Ipopt::Index i = 0; i < n; ++i) values[j * n + i] = jac(j, i);
    return jac.allFinite();
  }
  void finalize_solution(Ipopt::SolverReturn, Ipopt::Index n, const Ipopt::Number* x, const Ipopt::Number*,
                         const Ipopt::Number*, Ipopt::Index, const Ipopt::Number*, const Ipopt::Number*,
                         Ipopt::Number, const Ipopt::IpoptData*, Ipopt::IpoptCalculatedQuantities*) override {
    solution = Eigen::Map<const Eigen::VectorXd>(x, n);
  }

 private:
  const BoxNlp& nlp_;
  Eigen::VectorXd start_;
};

Eigen::VectorXd run_ipopt(const BoxNlp& nlp, const Eigen::VectorXd& start, const BoxSearchOptions& options,
                          int& evaluations) {
  Ipopt::SmartPtr<IpoptAdapter> adapter = new IpoptAdapter(nlp, start);
  Ipopt::SmartPtr<Ipopt::IpoptApplication> app = IpoptApplicationFactory();
  auto opts = app->Options();
  opts->SetIntegerValue("print_level", 0);
  opts->SetStringValue("sb", "yes");  // no banner: stdout carries the JSON answer
  opts->SetStringValue("hessian_approximation", "limited-memory");
  opts->SetIntegerValue("max_iter", std::max(1, options.local_evaluations));
  opts->SetNumericValue("tol", 1e-10);
  opts->SetNumericValue("constr_viol_tol", std::max(1e-12, options.feasibility_tolerance));
  opts->SetNumericValue("bound_relax_factor", 0.0);  // stay inside the gain box
  // An empty file name: no ./ipopt.opt is read (it could switch on printing to stdout).
  if (app->Initialize(std::string()) != Ipopt::Solve_Succeeded) throw std::runtime_error("Ipopt failed to initialise");
  app->OptimizeTNLP(adapter);
  evaluations += adapter->evaluations;
  return adapter->solution.size() == start.size() ? clamp_to_box(nlp, adapter->solution) : start;
}

}  // namespace

std::optional<GlobalMethod> global_method_from_name(const std::string& name) {
  const auto it = global_names().find(name);
  return it == global_names().end() ? std::nullopt : std::optional<GlobalMethod>(it->second);
}

std::optional<LocalMethod> local_method_from_name(const std::string& name) {
  const auto it = local_names().find(name);
  return it == local_names().end() ? std::nullopt : std::optional<LocalMethod>(it->second);
}

std::string to_string(GlobalMethod method) {
  for (const auto& [name, m] : global_names())
    if (m == method) return name;
  return "?";
}

std::string to_string(LocalMethod method) {
  for (const auto& [name, m] : local_names())
    if (m == method) return name;
  return "?";
}

bool better_point(const SearchPoint& a, const SearchPoint& b, double tol) {
  if (a.k.size() == 0) return false;
  if (b.k.size() == 0) return true;
  const bool fa = a.violation <= tol, fb = b.violation <= tol;
  if (fa != fb) return fa;
  if (!fa) return a.violation < b.violation;
  return a.objective < b.objective;
}

SearchPoint evaluate_point(const BoxNlp& nlp, const Eigen::VectorXd& k) {
  NearestRounding nearest;
  Recorder r(nlp, 0);
  r.record(k, nullptr);
  return r.best;
}

GlobalSearchResult global_search(const BoxNlp& nlp, const BoxSearchOptions& options) {
  NearestRounding nearest;
  const auto n = static_cast<unsigned>(nlp.lower.size());
  if (n == 0 || nlp.upper.size() != nlp.lower.size())
    throw std::invalid_argument("the gain box is empty or its bounds differ in size");
  Recorder recorder(nlp, options.feasibility_tolerance);
  recorder.progress = options.progress;
  const bool native_constraints = options.global == GlobalMethod::isres;
  if (!native_constraints) recorder.penalty = options.penalty;
  if (options.global == GlobalMethod::de) {
    // DE/rand/1/bin on the penalised objective: NP = population (default 10 n, at least 10), as many
    // generations as the evaluation budget allows (NP evaluations each, plus the initial population).
    DifferentialEvolutionOptions d;
    d.population = options.population > 0 ? options.population : std::max(10u, 10 * n);
    d.generations = static_cast<unsigned>(std::max(1, options.global_evaluations / static_cast<int>(d.population) - 1));
    d.seed = options.seed;
    differential_evolution([&recorder](const Eigen::VectorXd& k) { return recorder.record(k, nullptr); }, nlp.lower,
                           nlp.upper, d);
    GlobalSearchResult result;
    result.best = recorder.best;
    result.most_feasible = recorder.most_feasible;
    result.evaluations = recorder.evaluations;
    return result;
  }
  nlopt::opt opt = make_nlopt(nlopt_global(options.global), nlp, recorder, options.global_evaluations,
                              native_constraints, options.feasibility_tolerance);
  if (options.population > 0) opt.set_population(options.population);
  nlopt::srand(options.seed);
  run_nlopt(opt, (nlp.lower + nlp.upper) / 2);
  if (recorder.evaluations == 0) throw std::invalid_argument("the global search evaluated no point");
  GlobalSearchResult result;
  result.best = recorder.best;
  result.most_feasible = recorder.most_feasible;
  result.evaluations = recorder.evaluations;
  return result;
}

SearchPoint local_refine(const BoxNlp& nlp, const Eigen::VectorXd& start_point, const BoxSearchOptions& options,
                         int& evaluations) {
  NearestRounding nearest;
  const Eigen::VectorXd start = clamp_to_box(nlp, start_point);
  LocalMethod method = options.local;
  if (method == LocalMethod::automatic) method = nlp.has_derivatives ? LocalMethod::ipopt : LocalMethod::cobyla;
  if ((method == LocalMethod::ipopt || method == LocalMethod::slsqp) && !nlp.has_derivatives)
    throw std::invalid_argument("local method " + to_string(method) +
                                " needs derivatives, which this objective does not have (use LN_COBYLA)");
  SearchPoint best = evaluate_point(nlp, start);
  ++evaluations;
  if (method == LocalMethod::none) return best;
  SearchPoint candidate;
  if (method == LocalMethod::ipopt) {
    candidate = evaluate_point(nlp, run_ipopt(nlp, start, options, evaluations));
    ++evaluations;
  } else {
    // The recorder's best is the refined point, already evaluated.
    Recorder recorder(nlp, options.feasibility_tolerance);
    recorder.progress = options.progress;
    nlopt::opt opt = make_nlopt(method == LocalMethod::cobyla ? nlopt::LN_COBYLA : nlopt::LD_SLSQP, nlp, recorder,
                                options.local_evaluations, true, options.feasibility_tolerance);
    opt.set_xtol_rel(1e-10);
    if (method == LocalMethod::cobyla)
      opt.set_initial_step(to_std(((nlp.upper - nlp.lower) * 0.01).cwiseMax(1e-12)));
    run_nlopt(opt, start);
    evaluations += recorder.evaluations;
    candidate = recorder.best;
  }
  return better_point(candidate, best, options.feasibility_tolerance) ? candidate : best;
}

}  // namespace sliver::synthesis
