// Minimisation of f(x) over a box lower <= x <= upper by differential evolution DE/rand/1/bin
// (Storn and Price): pagmo2's `de` algorithm, variant 7 (rand/1/bin in pagmo's numbering), with the
// population size NP, generations G, weight F and crossover CR given here. The stopping tolerances
// are 0, so the G generations all run (the algorithm still stops early if the population collapses to
// one point). Floating point only: nothing here is a proof.
// Deterministic for a given seed: pagmo's `de` evaluates the population one individual after the
// other on the calling thread and draws from its own seeded engine, so the answer does not depend on
// the thread count. Runs in round-to-nearest whatever the caller's mode.
#pragma once

#include <Eigen/Dense>
#include <cstdint>
#include <functional>
#include <vector>

namespace sliver::synthesis {

struct DifferentialEvolutionOptions {
  unsigned population = 90;   // NP (>= 5)
  unsigned generations = 200; // G
  double weight = 0.6;        // F in [0, 2]
  double crossover = 0.5;     // CR in [0, 1]
  std::uint64_t seed = 1;
};

struct DifferentialEvolutionResult {
  Eigen::VectorXd best;
  double best_objective = 0;
  unsigned long long evaluations = 0;
  // Best objective of the population after each generation (index 0: the initial population).
  std::vector<double> convergence;
};

// Throws std::invalid_argument on an empty or inverted box or options outside their ranges. A
// non-finite objective value counts as +inf.
DifferentialEvolutionResult differential_evolution(const std::function<double(const Eigen::VectorXd&)>& objective,
                                                   const Eigen::VectorXd& lower, const Eigen::VectorXd& upper,
                                                   const DifferentialEvolutionOptions& options);

}  // namespace sliver::synthesis
