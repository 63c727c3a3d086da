#include "lean_loop.hpp"

#include <cmath>

namespace spanshade::bench::lean {

Kernel kernel_for_scalar(Kind k, bool specular, bool one_light, Output o);
Kernel kernel_for_sse41(Kind k, bool specular, bool one_light, Output o);
Kernel kernel_for_avx2(Kind k, bool specular, bool one_light, Output o);
Kernel kernel_for_avx512(Kind k, bool specular, bool one_light, Output o);

namespace {
// v / |v| in double, as prepare() makes its directions unit.
void unit(const float* v, float* out) {
  const double len = std::sqrt(double(v[0]) * v[0] + double(v[1]) * v[1] + double(v[2]) * v[2]);
  for (int c = 0; c < 3; ++c) out[c] = static_cast<float>(v[c] / len);
}
}  // namespace

ShadingSetup comparison_setup(bool specular, int lights) {
  static const float dirs[kMaxLights][3] = {
      {1.0f, 1.0f, 2.0f}, {-1.0f, 0.5f, 1.5f}, {0.3f, -1.0f, 1.0f}, {-0.5f, -0.5f, 2.0f}};
  ShadingSetup s;
  s.material.ambient = 0.1f;
  s.material.diffuse = 0.6f;
  s.material.specular = specular ? 0.3f : 0.0f;
  s.material.exponent = 32.0f;
  s.material.colour[0] = 0.85f;
  s.material.colour[1] = 0.75f;
  s.material.colour[2] = 0.55f;
  for (int c = 0; c < 3; ++c) s.material.specular_colour[c] = s.material.colour[c];  // as the CLI's material
  s.light_count = lights;
  s.viewer.kind = ViewerKind::half_vector;
  for (int l = 0; l < lights; ++l) {
    const float* d = dirs[l];
    const float len = std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
    float h[3];
    for (int c = 0; c < 3; ++c) {
      s.lights[l].direction[c] = d[c] / len;
      h[c] = d[c] / len + (c == 2 ? 1.0f : 0.0f);
    }
    const float hl = std::sqrt(h[0] * h[0] + h[1] * h[1] + h[2] * h[2]);
    for (int c = 0; c < 3; ++c) s.half_vectors[l][c] = h[c] / hl;
    s.lights[l].intensity = lights == 1 ? 1.0f : 0.4f;
  }
  return s;
}

bool scene_of(const ShadingSetup& setup, Scene* out) {
  const Material& m = setup.material;
  const bool specular = m.specular > 0.0f;
  if (specular && std::floor(m.exponent) != m.exponent) return false;
  if (setup.viewer.kind == ViewerKind::local) return false;
  Scene s;
  s.lights = setup.light_count;
  for (int l = 0; l < setup.light_count; ++l) {
    const Light& light = setup.lights[l];
    if (light.kind != LightKind::directional) return false;
    unit(light.direction, s.l[l]);
    if (setup.viewer.kind == ViewerKind::half_vector) {
      unit(setup.half_vectors[l], s.h[l]);
    } else {
      float v[3], sum[3];
      unit(setup.viewer.direction, v);
      for (int c = 0; c < 3; ++c) sum[c] = s.l[l][c] + v[c];
      unit(sum, s.h[l]);
    }
    s.kd[l] = m.diffuse * light.intensity;
    s.ks[l] = m.specular * light.intensity;
  }
  s.ambient = m.ambient;
  s.exponent = specular ? static_cast<std::int32_t>(m.exponent) : 0;
  for (int c = 0; c < 3; ++c) s.colour[c] = m.colour[c];
  *out = s;
  return true;
}

Kernel kernel_for(Isa isa, Kind kind, bool specular, bool one_light, Output out) {
  switch (isa) {
    case Isa::scalar: return kernel_for_scalar(kind, specular, one_light, out);
#if SPANSHADE_LEAN_SSE41
    case Isa::sse41: return kernel_for_sse41(kind, specular, one_light, out);
#endif
#if SPANSHADE_LEAN_AVX2
    case Isa::avx2: return kernel_for_avx2(kind, specular, one_light, out);
#endif
#if SPANSHADE_LEAN_AVX512
    case Isa::avx512: return kernel_for_avx512(kind, specular, one_light, out);
#endif
    default: return nullptr;
  }
}

}  // namespace spanshade::bench::lean
