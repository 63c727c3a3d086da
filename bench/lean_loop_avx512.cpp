// The reference design (lean_loop.hpp) for avx512, compiled with the library's flags for that ISA.
#ifndef __AVX512BW__
#error "lean_loop_avx512.cpp must be compiled with the avx512 flags"
#endif
// gcc 12 flags its own avx512fintrin.h as uninitialized once xsimd's AVX-512 code is inlined (as in isa_avx512.cpp).
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic ignored "-Wuninitialized"
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif
#define LEAN_NS avx512
#define LEAN_SIMD 1
#define LEAN_ARCH xsimd::avx512bw
#include "lean_loop_kernel.hpp"

namespace spanshade::bench::lean {
Kernel kernel_for_avx512(Kind k, bool specular, bool one_light, Output o) {
  return avx512::kernel_for(k, specular, one_light, o);
}
}  // namespace spanshade::bench::lean
