#include "worker_pool.hpp"

#include <sched.h>

#include <chrono>

namespace spanshade::raster::detail {

WorkerPool::WorkerPool(int threads, const std::vector<int>& cpus)
    : shares_(std::make_unique<Share[]>(static_cast<std::size_t>(threads < 1 ? 1 : threads))) {
  for (int k = 1; k < threads; ++k) {
    const int cpu = cpus.empty() ? -1 : cpus[static_cast<std::size_t>(k) % cpus.size()];
    workers_.emplace_back([this, k, cpu] {
      if (cpu >= 0) {
        cpu_set_t set;
        CPU_ZERO(&set);
        CPU_SET(cpu, &set);
        sched_setaffinity(0, sizeof set, &set);  // best effort: an unpinned worker still computes the same
      }
      work(k);
    });
  }
}

WorkerPool::~WorkerPool() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
    call_.fetch_add(kGenerationOne, std::memory_order_release);
  }
  wake_.notify_all();
  for (std::thread& t : workers_) t.join();
}

void WorkerPool::drain(int thread) {
  const int n = threads();
  for (int k = 0; k < n; ++k) {
    Share& share = shares_[static_cast<std::size_t>((thread + k) % n)];
    for (int task = share.next.fetch_add(1, std::memory_order_relaxed); task < share.end;
         task = share.next.fetch_add(1, std::memory_order_relaxed)) {
      thunk_(fn_, task, thread);
    }
  }
}

void WorkerPool::run_erased(int tasks, Thunk thunk, void* fn) {
  if (workers_.empty() || tasks <= 1) {
    for (int t = 0; t < tasks; ++t) thunk(fn, t, 0);
    return;
  }
  // The job is published by the release store of the new call word (a worker reads it only after joining
  // through an acquiring compare-exchange on that word) and is not touched again before no worker is joined.
  thunk_ = thunk;
  fn_ = fn;
  const int n = threads();
  for (int t = 0; t < n; ++t) {
    Share& share = shares_[static_cast<std::size_t>(t)];
    share.next.store(static_cast<int>(std::int64_t{tasks} * t / n), std::memory_order_relaxed);
    share.end = static_cast<int>(std::int64_t{tasks} * (t + 1) / n);
  }
  {
    std::lock_guard<std::mutex> lock(mutex_);  // a worker about to sleep cannot miss the new call
    const std::uint64_t generation = (call_.load(std::memory_order_relaxed) >> 32) + 1;
    call_.store(generation << 32 | workers_.size(), std::memory_order_release);
  }
  wake_.notify_all();
  drain(0);
  // Close the call (workers that have not joined yet never will) and wait only for those that did: they are
  // running, and finish as soon as the tasks they took are done.
  call_.fetch_and(~kSlotMask, std::memory_order_acq_rel);
  while ((call_.load(std::memory_order_acquire) & kJoinedMask) != 0) std::this_thread::yield();
}

void WorkerPool::work(int thread) {
  std::uint64_t seen = 0;  // the last generation this worker looked at
  for (;;) {
    std::uint64_t word = call_.load(std::memory_order_acquire);
    const auto spin_until = std::chrono::steady_clock::now() + kSpin;
    while ((word >> 32) == seen && std::chrono::steady_clock::now() < spin_until) {
      std::this_thread::yield();
      word = call_.load(std::memory_order_acquire);
    }
    if ((word >> 32) == seen) {
      std::unique_lock<std::mutex> lock(mutex_);
      wake_.wait(lock, [&] { return (call_.load(std::memory_order_acquire) >> 32) != seen; });
      word = call_.load(std::memory_order_acquire);
    }
    {
      std::lock_guard<std::mutex> lock(mutex_);
      if (stop_) return;
    }
    seen = word >> 32;
    // Join while the call is open: take a slot and count ourselves joined in one step.
    while ((word >> 32) == seen && (word & kSlotMask) != 0) {
      if (call_.compare_exchange_weak(word, word - 1 + kJoinedOne, std::memory_order_acq_rel,
                                      std::memory_order_acquire)) {
        drain(thread);
        call_.fetch_sub(kJoinedOne, std::memory_order_release);
        break;
      }
    }
  }
}

}  // namespace spanshade::raster::detail
