#include "verify/distributed_schedule.hpp"

#include <algorithm>
#include <functional>
#include <queue>

namespace sliver::verify::distributed {

std::size_t next_chunk(std::size_t remaining, int ranks, std::size_t min_chunk) {
  const std::size_t guided = remaining / (8 * static_cast<std::size_t>(std::max(ranks, 1)));
  return std::min(remaining, std::max({min_chunk, guided, std::size_t{1}}));
}

std::vector<std::vector<double>>*& box_cost_recorder() {
  static std::vector<std::vector<double>>* recorder = nullptr;
  return recorder;
}

SimulatedRun simulate_schedule(const std::vector<std::vector<double>>& wave_costs, int ranks,
                               const SchedulePolicy& policy, double latency) {
  SimulatedRun run;
  run.ranks = ranks;
  run.busy.assign(static_cast<std::size_t>(ranks), 0.0);
  double now = 0;
  for (const auto& costs : wave_costs) {
    const std::size_t n = costs.size();
    std::vector<double> prefix(n + 1, 0.0);
    for (std::size_t i = 0; i < n; ++i) prefix[i + 1] = prefix[i] + costs[i];
    run.work += prefix[n];
    // Static split, for comparison: the slowest block bounds the wave.
    double slowest = 0;
    for (int r = 0; r < ranks; ++r) {
      const std::size_t b = n * static_cast<std::size_t>(r) / static_cast<std::size_t>(ranks);
      const std::size_t e = n * static_cast<std::size_t>(r + 1) / static_cast<std::size_t>(ranks);
      slowest = std::max(slowest, prefix[e] - prefix[b]);
    }
    run.static_makespan += slowest;
    if (ranks == 1 || n <= policy.min_chunk) {
      now += prefix[n];
      run.busy[0] += prefix[n];
      continue;
    }
    std::size_t next = 0;
    auto take = [&](std::size_t most) {
      const std::size_t c = std::min(next_chunk(n - next, ranks, policy.min_chunk), most);
      const double cost = prefix[next + c] - prefix[next];
      next += c;
      return cost;
    };
    std::vector<double> free_at(static_cast<std::size_t>(ranks), now);
    // Results on their way to rank 0: (arrival time, rank).
    using Arrival = std::pair<double, int>;
    std::priority_queue<Arrival, std::vector<Arrival>, std::greater<>> results;
    std::size_t outstanding = 0;
    auto assign = [&](int r, double sent) {
      const double cost = take(n);
      const double start = std::max(free_at[static_cast<std::size_t>(r)], sent + latency);
      free_at[static_cast<std::size_t>(r)] = start + cost;
      run.busy[static_cast<std::size_t>(r)] += cost;
      results.push({start + cost + latency, r});
      ++outstanding;
    };
    double master = now;
    for (int p = 0; p < policy.prefetch; ++p)
      for (int r = 1; r < ranks && next < n; ++r) assign(r, master);
    while (next < n) {
      while (!results.empty() && results.top().first <= master) {
        const int r = results.top().second;
        results.pop();
        --outstanding;
        if (next < n) assign(r, master);
      }
      if (next >= n) break;
      const double cost = take(std::max<std::size_t>(policy.root_chunk, 1));
      master += cost;
      run.busy[0] += cost;
    }
    while (outstanding > 0) {
      master = std::max(master, results.top().first);
      results.pop();
      --outstanding;
    }
    now = master;
  }
  run.makespan = now;
  run.efficiency = now > 0 ? run.work / (ranks * now) : 1.0;
  double mean = 0, most = 0;
  for (double b : run.busy) mean += b, most = std::max(most, b);
  mean /= ranks;
  run.imbalance = mean > 0 ? most / mean : 1.0;
  return run;
}

}  // namespace sliver::verify::distributed
