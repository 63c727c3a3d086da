// The scalar span kernels. Built with: the baseline of the target (x86-64 or AArch64, no -m flags), no
// auto-vectorization, and -ffp-contract=off like the whole library.
#define SPANSHADE_ISA_NS scalar
#define SPANSHADE_ISA_SIMD 0
#include "kernels.hpp"

namespace spanshade::detail {
extern const KernelTable kScalarTable = scalar::make_table<scalar::ScalarArch>(Isa::scalar, "scalar");
}  // namespace spanshade::detail
