// Facts about the methods that code outside the ISA translation units needs too (the benchmark tools decide
// from them which entry points to time). Constants only: nothing here is compiled with one ISA's flags.
// Exported to the project's own tools by spanshade_internal; never installed.
#pragma once

#include <spanshade/spanshade.h>

namespace spanshade::detail {

// Methods whose shade_triangle() runs on the triangle's plane equations: their per-span work is all in the
// dot products or in P itself. The slerp methods and gouraud need the span's unit ends and run through the
// span kernels.
constexpr bool runs_on_triangle_planes(Method m) noexcept {
  return m == Method::exact || m == Method::exact_ieee || m == Method::exact_naive || m == Method::floor ||
         m == Method::lyon || m == Method::adaptive;
}

}  // namespace spanshade::detail
