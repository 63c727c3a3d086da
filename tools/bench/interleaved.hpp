// Interleaved timing: every configuration is timed once per round, in a freshly shuffled order each
// round, so that drift on a shared machine (a neighbour's thread, frequency changes) hits every
// configuration alike instead of whichever happened to run during the disturbance.
#pragma once

#include <cstdint>
#include <functional>
#include <vector>

namespace spanshade::bench {

// Calls run(c) for c in [0, configs) once per round for `rounds` rounds after one untimed warm-up round
// (caches, page faults, lazy initialisation). Returns the wall-clock seconds of every timed call:
// result[c][r]. `progress(r)` (if set) is called after each round.
std::vector<std::vector<double>> time_interleaved(int configs, int rounds, const std::function<void(int)>& run,
                                                  std::uint32_t seed,
                                                  const std::function<void(int)>& progress = nullptr);

// Monotonic wall-clock time in seconds.
double now_seconds();

}  // namespace spanshade::bench
