// A wave executor that spreads the boxes of each wave over the ranks of an MPI job.
//
// Rank 0 runs the whole search as in a single process (the same waves, merged in the same box order);
// only the evaluation "outcomes[i] = decide(wave[i])" is spread: chunks of the wave go to the other
// ranks on demand (verify/distributed_schedule.hpp), each rank deciding its chunk with its own oneTBB
// threads, and the encoded outcomes come back into their slots (verify/distributed_codec.hpp). Since
// decide depends on the box alone, the outcomes, hence the result, are bit-identical to a
// single-process run for any number of ranks and threads. The other ranks call serve() instead of the
// search: they decide chunks until rank 0's finish(), then return (their result is not printed).
// Not distributed (no MPI launcher, one rank, or `distribute` false): exactly WaveExecutor.
#pragma once

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <csignal>
#include <cstdint>
#include <cstdlib>
#include <iostream>
#include <string>
#include <vector>

#include "verify/distributed_cluster.hpp"
#include "verify/distributed_codec.hpp"
#include "verify/distributed_schedule.hpp"
#include "verify/wave.hpp"

namespace sliver::verify::distributed {

enum Tag : int { kWork = 1, kResult = 2, kFinish = 3 };

// Per-rank totals of one distributed call (rank 0's view).
struct RankLoad {
  std::size_t boxes = 0;
  double busy_seconds = 0;
};

class DistributedWaveExecutor {
 public:
  // parallel_from, grain: as WaveExecutor's, for waves kept whole on one rank; chunks of a spread wave
  // use min(parallel_from, min_chunk) and chunk_grain, so that a small chunk still uses every thread.
  DistributedWaveExecutor(bool distribute, int threads, std::size_t parallel_from, std::size_t grain,
                          std::size_t min_chunk, std::size_t chunk_grain, std::string label)
      : local_(threads, parallel_from, grain), chunks_(threads, std::min(parallel_from, min_chunk), chunk_grain),
        label_(std::move(label)) {
    policy_.min_chunk = min_chunk;
    // One box per thread of rank 0, at least min_chunk, between two looks at the other ranks' results.
    policy_.root_chunk = std::max<std::size_t>(min_chunk, static_cast<std::size_t>(std::max(threads, 1)));
    Cluster* c = distribute ? Cluster::get() : nullptr;
    if (c != nullptr && c->size() > 1) cluster_ = c;
    if (cluster_) load_.assign(static_cast<std::size_t>(cluster_->size()), RankLoad{});
  }
  ~DistributedWaveExecutor() {
    if (cluster_ && cluster_->rank() == 0 && !finished_) finish(true);
  }
  DistributedWaveExecutor(const DistributedWaveExecutor&) = delete;
  DistributedWaveExecutor& operator=(const DistributedWaveExecutor&) = delete;

  // A rank other than 0 of a distributed run: call serve(), not run().
  bool is_worker() const { return cluster_ && cluster_->rank() != 0; }

  template <class Worker, class Outcome, class Decide>
  void run(const std::vector<Box>& wave, std::vector<Outcome>& outcomes,
           tbb::enumerable_thread_specific<Worker>& workers, Decide decide) {
    if (!cluster_ || wave.size() <= policy_.min_chunk) {
      if (!cluster_ && box_cost_recorder() != nullptr) return record(wave, outcomes, workers, decide);
      const auto t0 = Clock::now();
      local_.run(wave, outcomes, workers, decide);
      if (cluster_) count(0, wave.size(), seconds_since(t0));
      return;
    }
    outcomes.assign(wave.size(), Outcome{});
    const int ranks = cluster_->size();
    std::size_t next = 0, outstanding = 0;
    auto hand_out = [&](int to) {
      if (next >= wave.size()) return;
      const std::size_t n = next_chunk(wave.size() - next, ranks, policy_.min_chunk);
      std::vector<std::byte> bytes;
      ByteWriter w(bytes);
      w.put<std::uint64_t>(next);
      w.put<std::uint64_t>(n);
      for (std::size_t i = next; i < next + n; ++i) w.put_box(wave[i]);
      cluster_->send(to, kWork, std::move(bytes));
      next += n;
      ++outstanding;
    };
    auto take_result = [&](const Message& m) {
      ByteReader r(m.data);
      const auto begin = r.get<std::uint64_t>(), n = r.get<std::uint64_t>();
      const double busy = r.get<double>();
      for (std::size_t i = begin; i < begin + n; ++i) decode(r, outcomes[i]);
      count(m.source, n, busy);
      --outstanding;
      hand_out(m.source);
    };
    for (int p = 0; p < policy_.prefetch; ++p)
      for (int r = 1; r < ranks; ++r) hand_out(r);
    std::vector<Box> chunk;
    std::vector<Outcome> chunk_outcomes;
    while (next < wave.size()) {
      while (auto m = cluster_->poll()) take_result(*m);
      if (next >= wave.size()) break;
      const std::size_t begin = next;
      const std::size_t n = std::min(next_chunk(wave.size() - next, ranks, policy_.min_chunk), policy_.root_chunk);
      next += n;
      chunk.assign(wave.begin() + static_cast<std::ptrdiff_t>(begin), wave.begin() + static_cast<std::ptrdiff_t>(begin + n));
      const auto t0 = Clock::now();
      chunks_.run(chunk, chunk_outcomes, workers, decide);
      count(0, n, seconds_since(t0));
      for (std::size_t i = 0; i < n; ++i) outcomes[begin + i] = std::move(chunk_outcomes[i]);
      if (interrupted()) return;  // the caller throws; mpirun then stops the other ranks
    }
    while (outstanding > 0) take_result(cluster_->receive(-1));
  }

  // Ranks other than 0: decide the chunks rank 0 sends until it calls finish().
  template <class Worker, class Outcome, class Decide>
  void serve(tbb::enumerable_thread_specific<Worker>& workers, Decide decide) {
    // Test hook: this rank kills itself after deciding that many boxes (the test of a dying rank).
    const char* kill_after = std::getenv("SLIVER_TEST_KILL_RANK1_AFTER_BOXES");
    const long long limit = kill_after != nullptr && cluster_->rank() == 1 ? std::atoll(kill_after) : -1;
    long long done = 0;
    std::vector<Box> chunk;
    std::vector<Outcome> chunk_outcomes;
    for (;;) {
      const Message m = cluster_->receive(0);
      if (m.tag == kFinish) return;
      ByteReader r(m.data);
      const auto begin = r.get<std::uint64_t>(), n = r.get<std::uint64_t>();
      chunk.resize(n);
      for (Box& b : chunk) b = r.get_box();
      const auto t0 = Clock::now();
      chunks_.run(chunk, chunk_outcomes, workers, decide);
      const double busy = seconds_since(t0);
      done += static_cast<long long>(n);
      if (limit >= 0 && done >= limit) std::raise(SIGKILL);
      std::vector<std::byte> bytes;
      ByteWriter w(bytes);
      w.put<std::uint64_t>(begin);
      w.put<std::uint64_t>(n);
      w.put(busy);
      for (const Outcome& o : chunk_outcomes) encode(w, o);
      cluster_->send(0, kResult, std::move(bytes));
    }
  }

  // Rank 0, after the last wave: releases the other ranks and (unless quiet) prints the load per rank
  // on stderr.
  void finish(bool quiet) {
    if (!cluster_ || cluster_->rank() != 0 || finished_) return;
    finished_ = true;
    for (int r = 1; r < cluster_->size(); ++r) cluster_->send(r, kFinish, {});
    if (quiet) return;
    std::cerr << label_ << ": " << cluster_->size() << " ranks, boxes per rank";
    for (const RankLoad& l : load_) std::cerr << " " << l.boxes;
    std::cerr << ", busy seconds per rank";
    for (const RankLoad& l : load_) std::cerr << " " << format_seconds(l.busy_seconds);
    std::cerr << "\n";
  }

  const std::vector<RankLoad>& load() const { return load_; }

 private:
  using Clock = std::chrono::steady_clock;
  static double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }
  static std::string format_seconds(double s) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.3f", s);
    return buf;
  }
  void count(int rank, std::size_t boxes, double busy) {
    load_[static_cast<std::size_t>(rank)].boxes += boxes;
    load_[static_cast<std::size_t>(rank)].busy_seconds += busy;
  }
  template <class Worker, class Outcome, class Decide>
  void record(const std::vector<Box>& wave, std::vector<Outcome>& outcomes,
              tbb::enumerable_thread_specific<Worker>& workers, Decide decide) {
    outcomes.assign(wave.size(), Outcome{});
    std::vector<double> costs(wave.size());
    UpwardRounding up;
    Worker& worker = workers.local();
    for (std::size_t i = 0; i < wave.size() && !interrupted(); ++i) {
      const auto t0 = Clock::now();
      outcomes[i] = decide(worker, wave[i]);
      costs[i] = seconds_since(t0);
    }
    box_cost_recorder()->push_back(std::move(costs));
  }

  WaveExecutor local_, chunks_;
  Cluster* cluster_ = nullptr;
  SchedulePolicy policy_;
  std::vector<RankLoad> load_;
  std::string label_;
  bool finished_ = false;
};

}  // namespace sliver::verify::distributed
