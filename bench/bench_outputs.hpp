// The cost of each output format and of the colour model's passes (bench_outputs.cpp): output/... benchmarks.
#pragma once

namespace spanshade::bench {
void register_outputs();
}  // namespace spanshade::bench
