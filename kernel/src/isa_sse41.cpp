// The sse41 span kernels. Built with: -msse4.1, and -ffp-contract=off like the whole library.
#ifndef __SSE4_1__
#error "isa_sse41.cpp must be compiled with -msse4.1"
#endif
#define SPANSHADE_ISA_NS sse41
#define SPANSHADE_ISA_SIMD 1
#include "kernels.hpp"

namespace spanshade::detail {
extern const KernelTable kSse41Table = sse41::make_table<xsimd::sse4_1>(Isa::sse41, "sse41");
}  // namespace spanshade::detail
