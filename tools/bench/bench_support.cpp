#include "bench_support.hpp"

#include <sched.h>
#include <time.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <fstream>

// Set by tools/bench/build_info.cmake for spanshade_tool_support, the one target that compiles this file.
#ifndef SPANSHADE_BUILD_FLAGS
#define SPANSHADE_BUILD_FLAGS "unknown"
#endif
#ifndef SPANSHADE_SOURCE_DIR
#define SPANSHADE_SOURCE_DIR "."
#endif

namespace spanshade::bench {

int pin_to_cpu(int cpu, std::string* error) {
  if (cpu < 0) cpu = sched_getcpu();
  if (cpu < 0) {
    *error = std::string("sched_getcpu: ") + std::strerror(errno);
    return -1;
  }
  cpu_set_t set;
  CPU_ZERO(&set);
  CPU_SET(cpu, &set);
  if (sched_setaffinity(0, sizeof(set), &set) != 0) {
    *error = "sched_setaffinity(cpu " + std::to_string(cpu) + "): " + std::strerror(errno);
    return -1;
  }
  return cpu;
}

std::vector<int> allowed_cpus() {
  std::vector<int> cpus;
  cpu_set_t set;
  CPU_ZERO(&set);
  if (sched_getaffinity(0, sizeof(set), &set) == 0) {
    for (int c = 0; c < CPU_SETSIZE; ++c) {
      if (CPU_ISSET(c, &set)) cpus.push_back(c);
    }
  }
  return cpus;
}

namespace {
double monotonic_raw_seconds() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC_RAW, &ts);
  return double(ts.tv_sec) + 1e-9 * double(ts.tv_nsec);
}
}  // namespace

double calibrate_tsc_hz(double seconds) {
  // Bracket the start and end reads of the TSC by the clock so a preemption between them is visible
  // only as a slightly longer interval on both clocks alike.
  const double c0 = monotonic_raw_seconds();
  const std::uint64_t t0 = tsc_now();
  double c1 = c0;
  while (c1 - c0 < seconds) c1 = monotonic_raw_seconds();
  const std::uint64_t t1 = tsc_now();
  return double(t1 - t0) / (c1 - c0);
}

namespace {
// The value after "key<tabs>: " on the first /proc/cpuinfo line that starts with key.
std::string cpuinfo_field(const char* key) {
  std::ifstream in("/proc/cpuinfo");
  std::string line;
  const std::size_t n = std::strlen(key);
  while (std::getline(in, line)) {
    if (line.compare(0, n, key) != 0) continue;
    const auto colon = line.find(':');
    if (colon == std::string::npos) continue;
    std::size_t start = colon + 1;
    while (start < line.size() && line[start] == ' ') ++start;
    return line.substr(start);
  }
  return {};
}
}  // namespace

double cpuinfo_mhz_hz() {
  const std::string mhz = cpuinfo_field("cpu MHz");
  return mhz.empty() ? 0.0 : 1e6 * std::atof(mhz.c_str());
}

std::string cpu_model() {
  const std::string m = cpuinfo_field("model name");
  return m.empty() ? "unknown" : m;
}

Summary summarize(std::vector<double> samples) {
  Summary s;
  if (samples.empty()) return s;
  std::sort(samples.begin(), samples.end());
  const std::size_t n = samples.size();
  s.min = samples.front();
  s.max = samples.back();
  s.median = n % 2 == 1 ? samples[n / 2] : 0.5 * (samples[n / 2 - 1] + samples[n / 2]);
  return s;
}

double ErrorStats::max() const {
  float m = 0.0f;
  for (float v : values_) m = std::max(m, v);
  return m;
}

double ErrorStats::quantile(double q) const {
  if (values_.empty()) return 0.0;
  // Nearest rank: the smallest value with at least q of all values at or below it.
  std::vector<float> v = values_;
  const double rank = std::ceil(q * double(v.size()));
  const std::size_t k = std::min(v.size() - 1, static_cast<std::size_t>(std::max(rank, 1.0)) - 1);
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(k), v.end());
  return v[k];
}

double error_lsb(float got, double ref) {
  if (!std::isfinite(got)) return INFINITY;
  return 255.0 * std::fabs(double{got} - ref);
}

std::string compiler_id() {
#if defined(__clang__)
  return std::string("clang ") + __clang_version__;
#elif defined(__GNUC__)
  return std::string("gcc ") + __VERSION__;
#else
  return "unknown";
#endif
}

std::string build_flags() { return SPANSHADE_BUILD_FLAGS; }

std::string source_commit() {
  const std::string cmd = std::string("git -C '") + SPANSHADE_SOURCE_DIR + "' describe --always --dirty 2>/dev/null";
  std::FILE* p = popen(cmd.c_str(), "r");
  if (p == nullptr) return "unknown";
  char buf[128] = {};
  std::string out;
  if (std::fgets(buf, sizeof(buf), p) != nullptr) out = buf;
  pclose(p);
  while (!out.empty() && (out.back() == '\n' || out.back() == '\r')) out.pop_back();
  return out.empty() ? "unknown" : out;
}

std::string utc_now_iso8601() {
  const std::time_t t = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof(buf), "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}

}  // namespace spanshade::bench
