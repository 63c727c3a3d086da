#include "interleaved.hpp"

#include <time.h>

#include <algorithm>
#include <numeric>
#include <random>

namespace spanshade::bench {

double now_seconds() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return double(ts.tv_sec) + 1e-9 * double(ts.tv_nsec);
}

std::vector<std::vector<double>> time_interleaved(int configs, int rounds, const std::function<void(int)>& run,
                                                  std::uint32_t seed, const std::function<void(int)>& progress) {
  std::vector<std::vector<double>> seconds(static_cast<std::size_t>(configs));
  std::vector<int> order(static_cast<std::size_t>(configs));
  std::iota(order.begin(), order.end(), 0);
  std::mt19937 rng(seed);
  for (int c : order) run(c);  // warm-up, not recorded
  for (int r = 0; r < rounds; ++r) {
    std::shuffle(order.begin(), order.end(), rng);
    for (int c : order) {
      const double t0 = now_seconds();
      run(c);
      seconds[static_cast<std::size_t>(c)].push_back(now_seconds() - t0);
    }
    if (progress) progress(r);
  }
  return seconds;
}

}  // namespace spanshade::bench
