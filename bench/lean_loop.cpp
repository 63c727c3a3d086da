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
