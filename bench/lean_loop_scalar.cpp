// The reference design (lean_loop.hpp) for scalar, compiled with the library's flags for that ISA.
#define LEAN_NS scalar
#define LEAN_SIMD 0
#include "lean_loop_kernel.hpp"

namespace spanshade::bench::lean {
Kernel kernel_for_scalar(Kind k, bool specular, bool one_light, Output o) {
  return scalar::kernel_for(k, specular, one_light, o);
}
}  // namespace spanshade::bench::lean
