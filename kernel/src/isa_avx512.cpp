// The avx512 span kernels. Built with: -mavx512f -mavx512cd -mavx512dq -mavx512bw -mavx512vl -mavx2 -mfma, and
// -ffp-contract=off like the whole library.
#ifndef __AVX512BW__
#error "isa_avx512.cpp must be compiled with -mavx512f -mavx512cd -mavx512dq -mavx512bw -mavx512vl -mavx2 -mfma"
#endif
// gcc 12 flags its own avx512fintrin.h (the self-initialized __Y of _mm512_undefined_ps) as uninitialized
// once xsimd's AVX-512 code is inlined here: a known false positive, silenced for this unit only.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic ignored "-Wuninitialized"
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif
// Without optimization gcc 12's avx512bwintrin.h defines these two blends as macros whose casts reject xsimd
// 8.1's batch<int> (reached from its integer select); the same macros, through __m512i first, let Debug builds
// use -O0 (at -Og, ASan + UBSan took 25 minutes on this unit).
#include <immintrin.h>
#if defined(__GNUC__) && !defined(__clang__) && !defined(__OPTIMIZE__)
#undef _mm512_mask_blend_epi8
#undef _mm512_mask_blend_epi16
#define _mm512_mask_blend_epi8(U, A, W) \
  ((__m512i)__builtin_ia32_blendmb_512_mask((__v64qi)(__m512i)(A), (__v64qi)(__m512i)(W), (__mmask64)(U)))
#define _mm512_mask_blend_epi16(U, A, W) \
  ((__m512i)__builtin_ia32_blendmw_512_mask((__v32hi)(__m512i)(A), (__v32hi)(__m512i)(W), (__mmask32)(U)))
#endif
#define SPANSHADE_ISA_NS avx512
#define SPANSHADE_ISA_SIMD 1
#include "kernels.hpp"

namespace spanshade::detail {
extern const KernelTable kAvx512Table = avx512::make_table<xsimd::avx512bw>(Isa::avx512, "avx512");
}  // namespace spanshade::detail
