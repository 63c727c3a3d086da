// The neon span kernels (AArch64 Advanced SIMD, 4 lanes). Built with: baseline AArch64 (Advanced SIMD is part of
// it, no -m flags), and -ffp-contract=off like the whole library (gcc contracts a * b + c by default there).
#if !defined(__aarch64__) || !defined(__ARM_NEON)
#error "isa_neon.cpp is built for AArch64 only"
#endif
#define SPANSHADE_ISA_NS neon
#define SPANSHADE_ISA_SIMD 1
#include "kernels.hpp"

namespace spanshade::detail {
extern const KernelTable kNeonTable = neon::make_table<xsimd::neon64>(Isa::neon, "neon");
}  // namespace spanshade::detail
