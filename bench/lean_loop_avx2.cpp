// The reference design (lean_loop.hpp) for avx2, compiled with the library's flags for that ISA.
#ifndef __AVX2__
#error "lean_loop_avx2.cpp must be compiled with the avx2 flags"
#endif
#define LEAN_NS avx2
#define LEAN_SIMD 1
#define LEAN_ARCH xsimd::fma3<xsimd::avx2>
#include "lean_loop_kernel.hpp"

namespace spanshade::bench::lean {
Kernel kernel_for_avx2(Kind k, bool specular, bool one_light, Output o) {
  return avx2::kernel_for(k, specular, one_light, o);
}
}  // namespace spanshade::bench::lean
