#pragma once

// The threads a simulation senses and decides on: a TBB arena of a fixed
// size, so a run with --threads T uses T threads whatever else the process
// does, and each worker has a stable slot (0..T-1) for its scratch buffers.

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <cstddef>

namespace formation::sim::detail {

class WorkerPool {
 public:
  explicit WorkerPool(int threads) : threads_(threads < 1 ? 1 : threads), arena_(threads_) {}

  int threads() const { return threads_; }

  /// Calls body(begin, end, slot) over [0, n) in chunks of about `grain`,
  /// slot being the calling worker's index in [0, threads()). Each index is
  /// visited once; which worker visits it varies, so body must write only
  /// what belongs to its indices.
  template <class Body>
  void for_chunks(std::size_t n, std::size_t grain, Body&& body) {
    if (threads_ == 1 || n <= grain) {
      body(std::size_t{0}, n, 0);
      return;
    }
    arena_.execute([&] {
      tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n, grain), [&](const tbb::blocked_range<std::size_t>& r) {
        const int slot = tbb::this_task_arena::current_thread_index();
        body(r.begin(), r.end(), slot < 0 ? 0 : slot);
      });
    });
  }

 private:
  int threads_;
  tbb::task_arena arena_;
};

}  // namespace formation::sim::detail
