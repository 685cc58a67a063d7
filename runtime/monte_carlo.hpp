// Monte-Carlo mean-square statistics of a stochastic closed loop: many independent paths of the same
// scenario, path j seeded with stream_seed(seed, kFirstPathStream + j) (runtime/noise.hpp). Paths run
// in parallel (oneTBB) in fixed blocks whose sums are combined in block order, so the result does not
// depend on the number of threads.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <vector>

#include "runtime/simulator.hpp"

namespace sliver::runtime {

struct MeanSquareResult {
  std::vector<double> t;            // sample times
  std::vector<double> mean_square;  // E[|x|²](t_k) estimate (sum over states)
  std::vector<double> std_error;    // standard error of that mean
  std::size_t paths = 0;
};

// make_controller builds a fresh controller per path (controllers carry state).
MeanSquareResult monte_carlo_mean_square(const Plant& plant, const std::function<std::unique_ptr<Controller>()>& make_controller,
                                         const SimOptions& options, std::size_t paths);

// Least-squares slope of ln(mean_square) over t ∈ [t_from, t_to]: the mean-square growth rate.
double mean_square_growth_rate(const MeanSquareResult& r, double t_from, double t_to);

}  // namespace sliver::runtime
