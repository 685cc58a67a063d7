// Minimisation of f(k) over a box lower <= k <= upper subject to inequality constraints c(k) <= 0:
// an NLopt global search (GN_ISRES takes the constraints; GN_ESCH, GN_CRS2_LM and GN_DIRECT_L see a
// penalised objective f + penalty * sum max(0, c_j), and so does DE, pagmo2's DE/rand/1/bin with
// F = 0.6, CR = 0.5), then a local refinement from a start point
// (Ipopt with a limited-memory Hessian when the problem supplies derivatives, NLopt LN_COBYLA
// without them, LD_SLSQP with them). Floating point only: nothing here is a proof; the certified
// tuning (certified_tuning.hpp) sends what it finds to the verifier.
// Deterministic for a given seed: NLopt's generator is reseeded before every global run, Ipopt and
// the local NLopt methods draw no random numbers. Runs in round-to-nearest whatever the caller's mode.
#pragma once

#include <Eigen/Dense>
#include <cstdint>
#include <functional>
#include <limits>
#include <optional>
#include <string>

namespace sliver::synthesis {

enum class GlobalMethod { isres, esch, crs2_lm, direct_l, de };
enum class LocalMethod { automatic, ipopt, cobyla, slsqp, none };

// NLopt's names ("GN_ISRES", "GN_ESCH", "GN_CRS2_LM", "GN_DIRECT_L"; "DE" for differential evolution
// DE/rand/1/bin through pagmo2, synthesis/differential_evolution.hpp; "ipopt", "LN_COBYLA",
// "LD_SLSQP", "none", "auto"). nullopt for an unknown name.
std::optional<GlobalMethod> global_method_from_name(const std::string& name);
std::optional<LocalMethod> local_method_from_name(const std::string& name);
std::string to_string(GlobalMethod method);
std::string to_string(LocalMethod method);

// The problem. `objective(k, gradient)` returns f(k) and writes df/dk when `gradient` is not null
// (only asked for when has_derivatives). `constraints(k, c, jacobian)` writes the num_constraints
// values c_j(k) and, when `jacobian` is not null, dc_j/dk_i into jacobian(j, i). A non-finite value
// counts as infeasible.
struct BoxNlp {
  Eigen::VectorXd lower, upper;
  std::function<double(const Eigen::VectorXd& k, Eigen::VectorXd* gradient)> objective;
  std::size_t num_constraints = 0;
  std::function<void(const Eigen::VectorXd& k, Eigen::VectorXd& c, Eigen::MatrixXd* jacobian)> constraints;
  bool has_derivatives = false;
};

struct BoxSearchOptions {
  GlobalMethod global = GlobalMethod::isres;
  LocalMethod local = LocalMethod::automatic;  // automatic: ipopt with derivatives, else cobyla
  int global_evaluations = 2000;               // objective evaluations of the global search
  int local_evaluations = 300;                 // of the local refinement (Ipopt: iterations)
  unsigned population = 0;                     // 0: NLopt's default for the method
  std::uint64_t seed = 1;
  double penalty = 1e3;                        // weight of the violation for methods without constraints
  double feasibility_tolerance = 1e-9;         // c_j <= this counts as satisfied
  // Called about once a second during a search with the evaluations so far and the best objective.
  std::function<void(int evaluations, double best_objective)> progress;
};

struct SearchPoint {
  Eigen::VectorXd k;
  double objective = std::numeric_limits<double>::infinity();
  double violation = std::numeric_limits<double>::infinity();  // max(0, max_j c_j); 0: feasible
  double deepest = std::numeric_limits<double>::infinity();    // max_j c_j (negative: strictly inside)
};

struct GlobalSearchResult {
  SearchPoint best;          // the feasible point of least objective, else the least violation
  SearchPoint most_feasible; // the point of least max_j c_j seen (the deepest inside the constraints)
  int evaluations = 0;
};

// The point's objective, violation and deepest value (one evaluation).
SearchPoint evaluate_point(const BoxNlp& nlp, const Eigen::VectorXd& k);

GlobalSearchResult global_search(const BoxNlp& nlp, const BoxSearchOptions& options);

// Local refinement from `start` (clamped into the box). Returns the better (feasible first, then
// lower objective) of the start and the refined point; `evaluations` counts what it spent.
SearchPoint local_refine(const BoxNlp& nlp, const Eigen::VectorXd& start, const BoxSearchOptions& options,
                         int& evaluations);

// Is a better than b: feasible before infeasible, then lower objective (or lower violation).
bool better_point(const SearchPoint& a, const SearchPoint& b, double feasibility_tolerance);

}  // namespace sliver::synthesis
