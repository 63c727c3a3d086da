// The C++ half of tests/c/test_c_api.c: the reference result comes from the C++ API, never from C.
#include "cxx_side.hpp"

#include <spanshade/spanshade.h>

extern "C" int cxx_shade(int method, int isa, int specular, int32_t count, const float n0[3], const float dn[3],
                         float* intensity, uint32_t* rgba) {
  spanshade::ShadingSetup setup;
  setup.material.ambient = CASE_AMBIENT;
  setup.material.diffuse = CASE_DIFFUSE;
  setup.material.specular = specular ? CASE_SPECULAR : 0.0f;
  setup.material.exponent = CASE_EXPONENT;
  setup.light_count = 2;
  setup.lights[1].direction[0] = 1.0f;
  setup.lights[1].direction[1] = 1.0f;
  setup.lights[1].direction[2] = 2.0f;
  setup.lights[1].intensity = 0.5f;
  setup.method = static_cast<spanshade::Method>(method);
  setup.isa = static_cast<spanshade::Isa>(isa);
  setup.tolerance_lsb = CASE_TOLERANCE;
  spanshade::Shader shader;
  const spanshade::Status s = spanshade::prepare(setup, &shader);
  if (s != spanshade::Status::ok) return static_cast<int>(s);
  spanshade::Span span;
  span.count = count;
  for (int k = 0; k < 3; ++k) {
    span.n0[k] = n0[k];
    span.dn[k] = dn[k];
  }
  return static_cast<int>(spanshade::shade_span(shader, span, intensity, rgba));
}

extern "C" int cxx_shade_positional(int method, int isa, int32_t count, const float n0[3], const float dn[3],
                                    const float p0[4], const float dp[4], float* intensity, uint32_t* rgba) {
  spanshade::ShadingSetup setup;
  setup.material.ambient = CASE_AMBIENT;
  setup.material.diffuse = CASE_DIFFUSE;
  setup.material.specular = CASE_SPECULAR;
  setup.material.exponent = CASE_EXPONENT;
  setup.light_count = 2;
  spanshade::Light& point = setup.lights[0];
  point.kind = spanshade::LightKind::point;
  point.position[0] = 1.0f;
  point.position[1] = 2.0f;
  point.position[2] = 3.0f;
  point.attenuation[1] = 0.1f;
  point.attenuation[2] = 0.02f;
  spanshade::Light& spot = setup.lights[1];
  spot.kind = spanshade::LightKind::spot;
  spot.position[0] = -1.0f;
  spot.position[1] = 1.0f;
  spot.position[2] = 2.0f;
  spot.spot_axis[2] = -1.0f;
  spot.spot_cutoff_deg = 30.0f;
  spot.spot_exponent = 2.0f;
  setup.viewer.kind = spanshade::ViewerKind::local;
  setup.viewer.position[2] = 1.0f;
  setup.method = static_cast<spanshade::Method>(method);
  setup.isa = static_cast<spanshade::Isa>(isa);
  setup.tolerance_lsb = CASE_TOLERANCE;
  spanshade::Shader shader;
  const spanshade::Status s = spanshade::prepare(setup, &shader);
  if (s != spanshade::Status::ok) return static_cast<int>(s);
  spanshade::Span span;
  span.count = count;
  for (int k = 0; k < 3; ++k) {
    span.n0[k] = n0[k];
    span.dn[k] = dn[k];
  }
  for (int k = 0; k < 4; ++k) {
    span.p0[k] = p0[k];
    span.dp[k] = dp[k];
  }
  return static_cast<int>(spanshade::shade_span(shader, span, intensity, rgba));
}

extern "C" const char* cxx_status_message(int status) {
  return spanshade::status_message(static_cast<spanshade::Status>(status));
}
