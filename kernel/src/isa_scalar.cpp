// The scalar span kernels. Built with: baseline x86-64 (no -m flags), and -ffp-contract=off like the whole library.
#define SPANSHADE_ISA_NS scalar
#define SPANSHADE_ISA_SIMD 0
#include "kernels.hpp"

namespace spanshade::detail {
extern const KernelTable kScalarTable = scalar::make_table<scalar::ScalarArch>(Isa::scalar, "scalar");
}  // namespace spanshade::detail
