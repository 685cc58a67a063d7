// Breadth-first waves of boxes, decided in parallel with results in box order.
//
// WaveExecutor::run sets outcomes[i] = decide(worker, wave[i]) for every box of a wave: serially for
// small waves, otherwise on oneTBB worker threads, each with its own Worker (per-thread evaluators)
// and its own UpwardRounding scope. "Small" is measured in work, not only in boxes: the waves run on
// the calling thread are timed, and a wave whose estimated one-thread time (its size times the last
// measured cost of a box) is below kMinParallelSeconds stays there too, so a problem whose boxes are
// cheap never pays for worker threads (which thread decides a box never changes its outcome).
// Outcomes are stored by index, so whatever the caller does with them in order does not depend on the
// number of threads. After a SIGINT/SIGTERM the remaining boxes
// are skipped (default outcomes): the caller must call throw_if_interrupted() before using them.
#pragma once

#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <chrono>
#include <optional>
#include <vector>

#include "numerics/interrupt.hpp"
#include "verify/box.hpp"

namespace sliver::verify {

class WaveExecutor {
 public:
  // threads <= 0: all cores. Waves smaller than parallel_from run on the calling thread.
  WaveExecutor(int threads, std::size_t parallel_from, std::size_t grain)
      // More threads than the arena allows would only be refused by TBB (results never depend on it).
      : threads_(threads > 0 ? std::min(threads, tbb::this_task_arena::max_concurrency())
                             : tbb::this_task_arena::max_concurrency()),
        parallel_from_(parallel_from), grain_(grain) {}

  template <class Worker, class Outcome, class Decide>
  void run(const std::vector<Box>& wave, std::vector<Outcome>& outcomes, tbb::enumerable_thread_specific<Worker>& workers,
           Decide decide) {
    outcomes.assign(wave.size(), Outcome{});
    auto work = [&](std::size_t begin, std::size_t end) {
      UpwardRounding up;
      Worker& worker = workers.local();
      for (std::size_t i = begin; i < end; ++i) {
        if (interrupted()) return;  // the caller throws Interrupted after the wave
        outcomes[i] = decide(worker, wave[i]);
      }
    };
    const bool small = wave.size() < parallel_from_ ||
                       (seconds_per_box_ >= 0 && static_cast<double>(wave.size()) * seconds_per_box_ < kMinParallelSeconds);
    if (small || threads_ == 1) {
      const auto t0 = std::chrono::steady_clock::now();
      work(0, wave.size());
      if (!wave.empty())
        seconds_per_box_ = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() /
                           static_cast<double>(wave.size());
      return;
    }
    // The arena (worker threads) is only made once a wave is large enough to be worth it.
    if (!arena_) arena_.emplace(threads_);
    arena_->execute([&] {
      tbb::parallel_for(tbb::blocked_range<std::size_t>(0, wave.size(), grain_),
                        [&](const tbb::blocked_range<std::size_t>& r) { work(r.begin(), r.end()); });
    });
  }

  // One-thread work below which a wave is not worth the worker threads' start and synchronisation.
  static constexpr double kMinParallelSeconds = 1e-3;

 private:
  int threads_;
  std::size_t parallel_from_, grain_;
  double seconds_per_box_ = -1;  // cost of a box in the last wave run here; < 0: none measured yet
  std::optional<tbb::task_arena> arena_;
};

// Moves the boxes of `wave` beyond the first `budget` into the returned vector.
inline std::vector<Box> split_off_over_budget(std::vector<Box>& wave, std::size_t budget) {
  std::vector<Box> over;
  if (wave.size() > budget) {
    over.assign(std::make_move_iterator(wave.begin() + static_cast<std::ptrdiff_t>(budget)),
                std::make_move_iterator(wave.end()));
    wave.resize(budget);
  }
  return over;
}

}  // namespace sliver::verify
