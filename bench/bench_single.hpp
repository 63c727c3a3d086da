// adaptive against exact through single shade_span() calls (bench_single.cpp): single/... benchmarks.
#pragma once

namespace spanshade::bench {
void register_single();
}  // namespace spanshade::bench
