// The reference design (lean_loop.hpp) for sse41, compiled with the library's flags for that ISA.
#ifndef __SSE4_1__
#error "lean_loop_sse41.cpp must be compiled with the sse41 flags"
#endif
#define LEAN_NS sse41
#define LEAN_SIMD 1
#define LEAN_ARCH xsimd::sse4_1
#include "lean_loop_kernel.hpp"

namespace spanshade::bench::lean {
Kernel kernel_for_sse41(Kind k, bool specular, bool one_light, Output o) {
  return sse41::kernel_for(k, specular, one_light, o);
}
}  // namespace spanshade::bench::lean
