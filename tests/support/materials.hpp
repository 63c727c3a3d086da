// A diffuse and a specular material under one directional light, infinite viewer: a realistic setup for the
// tests that shade whole frames. The values are those of the tools' benchmark materials, but nothing ties the
// two: these tests compare against the float64 reference and across thread counts and ISAs, never with the
// tools' output, so the raster tests need no tool code.
#pragma once

#include <spanshade/spanshade.h>

namespace spanshade::test {

inline ShadingSetup frame_material(bool specular) {
  ShadingSetup s;
  s.material.ambient = 0.1f;
  s.material.diffuse = specular ? 0.6f : 0.9f;
  s.material.specular = specular ? 0.3f : 0.0f;
  s.material.exponent = 32.0f;
  s.material.colour[0] = 0.85f;
  s.material.colour[1] = 0.75f;
  s.material.colour[2] = 0.55f;
  for (int c = 0; c < 3; ++c) s.material.specular_colour[c] = s.material.colour[c];  // one colour: one pass
  s.lights[0].direction[0] = -0.4f;                                                  // from the upper left, in front
  s.lights[0].direction[1] = 0.6f;
  s.lights[0].direction[2] = 0.7f;
  s.light_count = 1;
  s.viewer.direction[0] = 0.0f;
  s.viewer.direction[1] = 0.0f;
  s.viewer.direction[2] = 1.0f;
  return s;
}

}  // namespace spanshade::test
