// The avx2 span kernels. Built with: -mavx2 -mfma, and -ffp-contract=off like the whole library.
#ifndef __AVX2__
#error "isa_avx2.cpp must be compiled with -mavx2 -mfma"
#endif
#define SPANSHADE_ISA_NS avx2
#define SPANSHADE_ISA_SIMD 1
#include "kernels.hpp"

namespace spanshade::detail {
extern const KernelTable kAvx2Table = avx2::make_table<xsimd::fma3<xsimd::avx2>>(Isa::avx2, "avx2");
}  // namespace spanshade::detail
