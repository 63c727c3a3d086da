// What both benchmark drivers (bench/spanshade_bench_micro and `spanshade bench`) need besides the
// kernels: pinning to one CPU, the TSC, order statistics of timings and errors, and a description of
// the machine and build for the report. No timing is ever judged here; numbers are only collected.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#if defined(__x86_64__) || defined(__i386__)
#include <x86intrin.h>
#endif

namespace spanshade::bench {

// Pins the calling thread to one CPU (cpu < 0: the CPU it is running on now). On a shared 2-core
// machine this keeps the scheduler from migrating the benchmark between cores mid-measurement.
// Returns the CPU pinned to, or -1 with *error set.
int pin_to_cpu(int cpu, std::string* error);
// The CPUs the calling thread may run on (sched_getaffinity), in increasing order.
std::vector<int> allowed_cpus();

// Time-stamp counter. On this kind of VM the TSC is invariant (cpuinfo flags constant_tsc, nonstop_tsc):
// it ticks at a fixed rate, which is not the (boosting) core clock, so TSC ticks are reference cycles.
// On AArch64 the same role is played by the generic timer's virtual count (CNTVCT_EL0), which also ticks at a
// fixed rate (CNTFRQ_EL0); the isb keeps it from being read ahead of the code it brackets.
#if defined(__x86_64__) || defined(__i386__)
inline std::uint64_t tsc_now() noexcept { return __rdtsc(); }
#elif defined(__aarch64__)
inline std::uint64_t tsc_now() noexcept {
  std::uint64_t ticks;
  __asm__ volatile("isb\n\tmrs %0, cntvct_el0" : "=r"(ticks) : : "memory");
  return ticks;
}
#else
#error "tools/bench/bench_support.hpp: no cycle counter known for this architecture"
#endif
// The TSC rate measured against CLOCK_MONOTONIC_RAW over `seconds` (busy-waits that long).
double calibrate_tsc_hz(double seconds);
// "cpu MHz" of the first CPU in /proc/cpuinfo (the kernel's TSC estimate on a VM), in Hz; 0 if absent.
double cpuinfo_mhz_hz();

// The order statistics a report quotes for repeated timings: median, minimum and maximum.
struct Summary {
  double median = 0.0, min = 0.0, max = 0.0;
};
Summary summarize(std::vector<double> samples);

// Errors of one method over many pixels, in 8-bit LSB (1/255 of intensity): the maximum and the
// 99.9th percentile (nearest rank).
class ErrorStats {
 public:
  void add(double lsb) { values_.push_back(static_cast<float>(lsb)); }
  void reserve(std::size_t n) { values_.reserve(n); }
  std::size_t count() const { return values_.size(); }
  double max() const;
  double quantile(double q) const;  // q in [0, 1]; 0 when empty

 private:
  std::vector<float> values_;
};
// |got - ref| in LSB; a non-finite `got` counts as infinitely wrong.
double error_lsb(float got, double ref);

// Describing the run, for the JSON metadata and the report.
std::string cpu_model();      // "model name" from /proc/cpuinfo
std::string compiler_id();    // compiler name and version this file was built with
std::string build_flags();    // build type and compile flags, as configured by CMake
std::string source_commit();  // `git describe --always --dirty` of the source tree, or "unknown"
std::string utc_now_iso8601();

}  // namespace spanshade::bench
