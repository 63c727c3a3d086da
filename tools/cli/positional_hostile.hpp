// The hostile positional inputs of `spanshade stability` (table 5): point lights and a local viewer where the
// geometry is extreme (a light on the surface, d -> 0; a light behind it; 1/w crossing zero or tending to 0;
// every position scaled by 2^+-60; the viewer on the surface), shaded by every method that takes positional
// scenes. Where the float64 reference is well conditioned the error is held to the method's bound; everywhere
// the outputs must be finite and in [0, 1].
#pragma once

#include <spanshade/spanshade.h>

#include <string>
#include <vector>

namespace spanshade::cli {

struct HostileCase {
  ShadingSetup setup;  // method and isa filled in by the caller
  Span span;
};

struct HostileFamily {
  std::string name;       // row label (the JSON key)
  std::string behaviour;  // what spanshade.h documents for these inputs
  // true: the reference pins every pixel down in float (up to the pixels skipped_pixel() names), and the error
  // is held to the method's bound; false: reported only (d -> 0, L = -V, V -> 0 make the direction of a
  // vector a cancellation of rounded positions).
  bool bounded = false;
  std::vector<HostileCase> cases;
};

inline constexpr Method kHostileMethods[] = {Method::exact_naive, Method::exact, Method::exact_ieee, Method::adaptive,
                                             Method::floor};

std::vector<HostileFamily> hostile_families(bool quick);

// Pixels no float kernel can pin down: 1/w within float rounding of 0 (where "behind the eye" begins).
bool skipped_pixel(const Span& span, int i);

// The bound a bounded family's errors are held to, in LSB: float32 rounding of the inputs for the exact
// methods (2e-5 absolute, tests/test_positional.cpp's), the tolerance for adaptive; negative: none (floor).
double hostile_bound_lsb(Method m, const ShadingSetup& setup);

}  // namespace spanshade::cli
