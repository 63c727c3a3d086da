// The library against the lean reference design (bench_lean.cpp; lean_loop.hpp): lean/... and
// lean-call/... benchmarks.
#pragma once

namespace spanshade::bench {
void register_lean();
}  // namespace spanshade::bench
