// How a distributed run hands out the boxes of a wave, and a replay of recorded per-box costs
// through that same policy to predict the spread over many ranks.
//
// Policy (guided self-scheduling): rank 0 owns each wave; every other rank is sent `prefetch` chunks
// up front and one more each time it returns a result, so it never waits for rank 0 between chunks;
// rank 0 works on chunks itself and answers between them. A chunk sent to another rank takes
// max(min_chunk, remaining / (8 ranks)) boxes: big chunks while much is left, small ones at the end of a
// wave so the ranks finish together. Rank 0's own chunks take at most root_chunk boxes, so that it
// answers the others often: a rank whose queue runs dry while rank 0 is busy deciding waits idle.
// Waves of at most min_chunk boxes stay on rank 0.
// Costs are seconds of one thread; latency is the one-way time of one message.
#pragma once

#include <cstddef>
#include <vector>

namespace sliver::verify::distributed {

struct SchedulePolicy {
  std::size_t min_chunk = 1;
  std::size_t root_chunk = 1;  // most boxes rank 0 decides between two looks at its messages
  int prefetch = 2;            // chunks queued at each non-root rank
};

// Boxes in the next chunk when `remaining` boxes of the wave are not handed out yet.
std::size_t next_chunk(std::size_t remaining, int ranks, std::size_t min_chunk);

struct SimulatedRun {
  int ranks = 1;
  double work = 0;               // sum of all box costs (seconds)
  double makespan = 0;           // seconds from the first wave's start to the last wave's end
  double efficiency = 0;         // work / (ranks * makespan)
  double imbalance = 0;          // max over ranks of the busy time / mean busy time (1: perfect)
  double static_makespan = 0;    // the same waves split into `ranks` equal contiguous blocks
  std::vector<double> busy;      // per rank
};

// Replays waves of per-box costs (one thread per rank) through the policy above, with rank 0 working
// too and answering between its own chunks.
SimulatedRun simulate_schedule(const std::vector<std::vector<double>>& wave_costs, int ranks,
                               const SchedulePolicy& policy, double latency);

// When set (not null) and the run is single-process, the wave executors of verify and pave time every
// box on the calling thread (serially) and append one vector of costs per wave: the input of
// simulate_schedule. For benchmarks; null by default.
std::vector<std::vector<double>>*& box_cost_recorder();

}  // namespace sliver::verify::distributed
