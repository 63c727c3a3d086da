// Adversarial spans for point lights and a local viewer (the `accuracy` sweep of docs/MATH.md §11): a straight
// piece of surface seen by an eye at the origin, with perspective-correct homogeneous positions and normals,
// and its light placed where the fit is hardest.
#pragma once

#include <spanshade/spanshade.h>

#include <random>

namespace spanshade::cli {

enum class PositionalFamily {
  light_close,  // a point light just above the span (0.1 % - 5 % of its length): L sweeps fast
  grazing,      // the surface seen edge-on: N.V near 0
  highlight,    // the light at the mirror direction of the span's middle: the highlight inside the span
  general,      // lights 0.5 - 3 units away, any orientation
};
inline constexpr PositionalFamily kPositionalFamilies[] = {PositionalFamily::light_close, PositionalFamily::grazing,
                                                           PositionalFamily::highlight, PositionalFamily::general};
const char* family_name(PositionalFamily f) noexcept;

struct PositionalCase {
  Span span;
  float light[2][3];  // positions of up to two point lights
};

// One span of the family, 1..max_count pixels (a third of them short, as on meshes).
PositionalCase positional_case(std::mt19937& rng, PositionalFamily family, int max_count);

// The setup for a case: local viewer at the origin, `lights` (1 or 2) point lights, the tools' diffuse or
// specular material (n = 32).
ShadingSetup positional_setup(const PositionalCase& c, int lights, bool specular, Method method, Isa isa,
                              float tolerance_lsb);

}  // namespace spanshade::cli
