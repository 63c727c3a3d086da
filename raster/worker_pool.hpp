// A fixed set of threads that run the tasks of one call at a time (internal to raster/). Each thread owns a
// contiguous share of the tasks and claims them in order, then helps with the other shares (claimed from
// the same counters), so the split adapts to uneven work while a thread takes about the same tasks call
// after call: a frame's band of rows then stays in the cache of the core that drew it last time (moving a
// line between this machine's two vCPUs costs ~200 ns). A task's result must not depend on which thread ran
// it. Threads stay alive between calls: a frame costs no thread creation. After a call a
// worker spins (yielding) for kSpin before it sleeps, so that frames drawn back to back, or with a few
// milliseconds of other work between them, do not pay a wake-up each (a sleeping worker took ~55 us to join
// here, a tenth of a 2-thread 1024x1024 frame; docs/EXPERIMENTS.md 22). A worker that
// has not woken by the time the caller has run out of tasks is left out of that call (the caller never
// waits for a thread the scheduler has not run yet, which on a busy machine can take milliseconds).
#pragma once

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <memory>
#include <mutex>
#include <thread>
#include <vector>

namespace spanshade::raster::detail {

class WorkerPool {
 public:
  // `threads` in total, the caller's own thread included. If cpus is not empty, worker k (1..threads-1)
  // pins itself to cpus[k % cpus.size()] (the caller's thread is left as it is).
  explicit WorkerPool(int threads, const std::vector<int>& cpus = {});
  ~WorkerPool();
  WorkerPool(const WorkerPool&) = delete;
  WorkerPool& operator=(const WorkerPool&) = delete;

  int threads() const { return static_cast<int>(workers_.size()) + 1; }

  // How long an idle worker spins before it sleeps. OpenMP runtimes spin from a fraction of a millisecond
  // (libgomp) to 200 ms (Intel's KMP_BLOCKTIME) by default; 3 ms keeps a worker awake for frames drawn
  // with a few milliseconds of other work between them, and costs a host drawing 60 frames a second a sixth
  // of one core.
  static constexpr std::chrono::microseconds kSpin{3000};

  // Runs fn(task, thread) for every task in [0, tasks) and returns when all are done. thread is 0 for the
  // caller and 1..threads-1 for the workers. fn must not throw.
  template <class Fn>
  void run(int tasks, Fn& fn) {
    run_erased(
        tasks, [](void* f, int task, int thread) { (*static_cast<Fn*>(f))(task, thread); }, &fn);
  }

 private:
  using Thunk = void (*)(void*, int, int);
  void run_erased(int tasks, Thunk thunk, void* fn);
  void work(int thread);
  void drain(int thread);

  std::vector<std::thread> workers_;
  std::mutex mutex_;
  std::condition_variable wake_;
  // One word, so that joining, finishing and closing a call are single atomic steps: bits 32-63 the call's
  // generation, bits 16-31 the workers that joined it and have not finished, bits 0-15 how many may still join.
  static constexpr std::uint64_t kJoinedOne = std::uint64_t{1} << 16, kGenerationOne = std::uint64_t{1} << 32;
  static constexpr std::uint64_t kSlotMask = 0xffff, kJoinedMask = 0xffff0000;
  std::atomic<std::uint64_t> call_{0};
  // Thread t's share of the call's tasks: [next, end), next advanced by whoever claims from it.
  struct alignas(64) Share {
    std::atomic<int> next{0};
    int end = 0;
  };
  std::unique_ptr<Share[]> shares_;
  bool stop_ = false;  // under mutex_
  Thunk thunk_ = nullptr;
  void* fn_ = nullptr;
};

}  // namespace spanshade::raster::detail
