#include "synthesis/differential_evolution.hpp"

#include <cfenv>
#include <cmath>
#include <limits>
#include <pagmo/algorithm.hpp>
#include <pagmo/algorithms/de.hpp>
#include <pagmo/population.hpp>
#include <pagmo/problem.hpp>
#include <stdexcept>

namespace sliver::synthesis {
namespace {

struct BoxProblem {
  std::function<double(const Eigen::VectorXd&)> objective;
  std::vector<double> lower, upper;
  pagmo::vector_double fitness(const pagmo::vector_double& x) const {
    const Eigen::VectorXd k = Eigen::Map<const Eigen::VectorXd>(x.data(), static_cast<Eigen::Index>(x.size()));
    const double v = objective(k);
    return {std::isfinite(v) ? v : std::numeric_limits<double>::max()};
  }
  std::pair<pagmo::vector_double, pagmo::vector_double> get_bounds() const { return {lower, upper}; }
};

// Restores the caller's rounding mode on every exit.
struct NearestRounding {
  int saved = std::fegetround();
  NearestRounding() { std::fesetround(FE_TONEAREST); }
  ~NearestRounding() { std::fesetround(saved); }
};

}  // namespace

DifferentialEvolutionResult differential_evolution(const std::function<double(const Eigen::VectorXd&)>& objective,
                                                   const Eigen::VectorXd& lower, const Eigen::VectorXd& upper,
                                                   const DifferentialEvolutionOptions& o) {
  if (lower.size() == 0 || lower.size() != upper.size()) throw std::invalid_argument("DE: bounds of different sizes");
  for (Eigen::Index i = 0; i < lower.size(); ++i)
    if (!(std::isfinite(lower(i)) && std::isfinite(upper(i)) && lower(i) < upper(i)))
      throw std::invalid_argument("DE: each bound must be finite with lower < upper");
  if (o.population < 5) throw std::invalid_argument("DE: the population must be at least 5");
  if (!(o.weight >= 0 && o.weight <= 2)) throw std::invalid_argument("DE: F must be in [0, 2]");
  if (!(o.crossover >= 0 && o.crossover <= 1)) throw std::invalid_argument("DE: CR must be in [0, 1]");
  NearestRounding nearest;
  BoxProblem udp{objective, std::vector<double>(lower.data(), lower.data() + lower.size()),
                 std::vector<double>(upper.data(), upper.data() + upper.size())};
  pagmo::problem prob{udp};
  // pagmo seeds are unsigned: the 64-bit seed folded to 32 bits.
  const auto seed = static_cast<unsigned>(o.seed ^ (o.seed >> 32));
  pagmo::population pop{prob, o.population, seed};
  // One generation per evolve call (the algorithm keeps its engine between calls), so the best value
  // of each generation is recorded without pagmo's verbose log, which prints to stdout.
  pagmo::de algorithm{1u, o.weight, o.crossover, 7u, 0.0, 0.0, seed};
  DifferentialEvolutionResult out;
  out.convergence.push_back(pop.champion_f()[0]);
  for (unsigned g = 0; g < o.generations; ++g) {
    pop = algorithm.evolve(pop);
    out.convergence.push_back(pop.champion_f()[0]);
  }
  const auto x = pop.champion_x();
  out.best = Eigen::Map<const Eigen::VectorXd>(x.data(), static_cast<Eigen::Index>(x.size()));
  out.best_objective = pop.champion_f()[0];
  out.evaluations = pop.get_problem().get_fevals();
  return out;
}

}  // namespace sliver::synthesis
