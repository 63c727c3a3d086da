// Inputs of fuzz/fuzz_span.cpp's kind at the edges the kernels guard, replayed as ordinary tests (values exact,
// as %a). Each one pins down a behaviour the fuzz oracle relies on.
#include <gtest/gtest.h>
#include <reference.hpp>
#include <spanshade/spanshade.h>
#include <shader_state.hpp>

#include "fp_control.hpp"

#include <cmath>
#include <string>
#include <vector>

namespace {

using spanshade::Isa;
using spanshade::Method;

std::vector<Isa> supported() {
  std::vector<Isa> out;
  for (int i = 0; i < spanshade::kIsaCount; ++i) {
    if (spanshade::isa_supported(static_cast<Isa>(i))) out.push_back(static_cast<Isa>(i));
  }
  return out;
}

std::vector<float> shade(spanshade::ShadingSetup setup, Method m, Isa isa, const spanshade::Span& span,
                         spanshade::Shader* shader) {
  setup.method = m;
  setup.isa = isa;
  EXPECT_EQ(spanshade::prepare(setup, shader), spanshade::Status::ok) << spanshade::method_name(m);
  std::vector<float> out(static_cast<std::size_t>(span.count), -1.0f);
  EXPECT_EQ(spanshade::shade_span(*shader, span, out.data(), nullptr), spanshade::Status::ok);
  return out;
}

// float64 Phong with prepare()'s own unit vectors: judges the kernels, not the conditioning of L + V.
spanshade::reference::Lighting lighting_of(const spanshade::ShadingSetup& setup, const spanshade::Shader& shader) {
  spanshade::reference::Lighting lit = spanshade::reference::lighting_from(setup);
  for (int l = 0; l < lit.light_count; ++l) {
    const auto& pl = spanshade::detail::state_of(shader).prepared.lights[l];
    lit.l[l] = glm::dvec3(pl.l[0], pl.l[1], pl.l[2]);
    lit.h[l] = glm::dvec3(pl.h[0], pl.h[1], pl.h[2]);
  }
  return lit;
}

// A pixel far below its span's largest normal: pixel 0 has a perfectly good direction (+z) at 2^-30.5 of the far
// end. The rescale of docs/MATH.md §5.1 is one power of two per span, so such a pixel must not be shaded as a
// zero normal (ambient only): pixels down to 2^-30 of the largest normal are shaded exactly, tighter than the
// fuzz oracle, which checks accuracy only above 1e-6 (about 2^-20) of it.
TEST(FuzzRegressions, SmallNormalInsideALargeSpanIsLit) {
  spanshade::ShadingSetup setup;
  setup.lights[0].direction[0] = setup.lights[0].direction[1] = setup.lights[0].direction[2] = 1.0f;
  spanshade::Span span;
  span.count = 474;
  span.n0[0] = span.n0[1] = 0.0f;
  span.n0[2] = std::ldexp(1.0f, -26);  // the far end is about 2^4.5 long: a ratio of 2^-30.5
  span.dn[0] = span.dn[1] = span.dn[2] = -0x1.99999ap-5f;
  for (Isa isa : supported()) {
    for (Method m : {Method::exact_naive, Method::exact, Method::exact_ieee, Method::adaptive}) {
      spanshade::Shader shader;
      const std::vector<float> out = shade(setup, m, isa, span, &shader);
      const double want = spanshade::reference::phong_pixel(lighting_of(setup, shader), span, 0);
      EXPECT_NEAR(out[0], want, 1e-5) << spanshade::isa_name(isa) << " " << spanshade::method_name(m)
                                      << ": pixel 0 shaded as " << (out[0] == 0.1f ? "ambient only" : "wrong");
    }
  }
}

// The one-pixel span of the two tests below: n0 tiny, dn ordinary.
spanshade::Span one_pixel_span_with_tiny_n0() {
  spanshade::Span span;
  span.count = 1;
  span.n0[0] = 0.0f;
  span.n0[1] = -0x1.1312a4p-108f;
  span.n0[2] = 0x1p-77f;
  span.dn[0] = -0x1.99999ap-5f;
  span.dn[1] = -0x1.4853d4p-5f;
  span.dn[2] = 0x1.0108d2p-5f;
  return span;
}

// A one-pixel span with n0 = (0, -0x1.1312a4p-108, 0x1p-77) and dn ~ 0.05 per component. The span never uses
// dn, so the rescale must not take dn's magnitude for the span's reach: n0 would stay unscaled, its |n0|^2
// would underflow, and the pixel would shade ambient only (0.309 against 1.0 in float64).
TEST(FuzzRegressions, OnePixelSpanIgnoresItsStep) {
  spanshade::ShadingSetup setup;
  setup.material.ambient = 0x1.3c1818p-2f;
  setup.material.diffuse = 0x1.65636p-1f;
  setup.material.specular = 0x1.46620ep-2f;
  setup.material.exponent = 2.0f;
  setup.tolerance_lsb = 0x1.310708p+2f;
  setup.lights[0].direction[0] = 0x1.121p-2f;
  setup.lights[0].direction[1] = 0x1.ffff76p-126f;
  setup.lights[0].direction[2] = 0x1.fe1p+0f;
  setup.viewer.direction[0] = 0.0f;
  setup.viewer.direction[1] = 0.0f;
  setup.viewer.direction[2] = 1.0f;
  const spanshade::Span span = one_pixel_span_with_tiny_n0();
  for (Isa isa : supported()) {
    for (Method m : {Method::exact_naive, Method::exact, Method::exact_ieee, Method::adaptive}) {
      spanshade::Shader shader;
      const std::vector<float> out = shade(setup, m, isa, span, &shader);
      const double want = spanshade::reference::phong_pixel(lighting_of(setup, shader), span, 0);
      EXPECT_NEAR(out[0], want, 1e-5) << spanshade::isa_name(isa) << " " << spanshade::method_name(m);
    }
  }
}

// The same span, diffuse only, three lights: scaled up with n0 by 2^77, the unused step would overflow |dn|^2
// to inf, and i * inf at i = 0 is NaN (exact-ieee would shade 1 instead of 0.550), so the rescale drops a
// one-pixel span's step.
TEST(FuzzRegressions, OnePixelSpanStepCannotOverflowWhenScaled) {
  spanshade::ShadingSetup setup;
  setup.material.ambient = 0x1.55532ap-2f;
  setup.material.diffuse = 0x1.252242p-1f;
  setup.material.specular = 0.0f;
  setup.material.exponent = 1.0f;
  setup.tolerance_lsb = 0x1.310708p+2f;
  setup.light_count = 3;
  const float directions[3][3] = {{0x1.0008p+12f, 0x1.0008p+12f, 0x1p-1f},
                                  {0x1.64p+0f, -0x1.3d3b38p-64f, -0x1.3d333p-72f},
                                  {0x1.9e5598p-1f, 0x1.615e88p-126f, 0x1.655d58p-1f}};
  const float intensities[3] = {0x1.b26db4p-1f, 0x1.2f2d2ap-1f, 0x1.2927eap-1f};
  for (int l = 0; l < 3; ++l) {
    setup.lights[l].intensity = intensities[l];
    for (int c = 0; c < 3; ++c) setup.lights[l].direction[c] = directions[l][c];
  }
  const spanshade::Span span = one_pixel_span_with_tiny_n0();
  for (Isa isa : supported()) {
    for (Method m : {Method::exact_naive, Method::exact, Method::exact_ieee, Method::adaptive, Method::floor}) {
      spanshade::Shader shader;
      const std::vector<float> out = shade(setup, m, isa, span, &shader);
      const double want = spanshade::reference::phong_pixel(lighting_of(setup, shader), span, 0);
      if (m == Method::floor) {
        EXPECT_TRUE(out[0] >= 0.0f && out[0] <= 1.0f) << spanshade::isa_name(isa);  // no bound, but finite
      } else {
        EXPECT_NEAR(out[0], want, 1e-5) << spanshade::isa_name(isa) << " " << spanshade::method_name(m);
      }
    }
  }
}

// Light 2 points along +y, the viewer along -y (both given with
// denormal side components), so L + V is almost zero and the half vector is ill-conditioned. prepare()
// rounds L + V to float before normalizing, so its H differs from a float64 H (by up to 6e-4 in intensity
// at exponent 58). The kernels must still be finite, in [0, 1], bit-identical across ISAs for exact-ieee,
// and exact against float64 with prepare()'s own vectors; every prepared H is unit length or zero.
TEST(FuzzRegressions, NearlyOppositeLightAndViewer) {
  spanshade::ShadingSetup setup;
  setup.material.ambient = 0x1.ef9p-13f;
  setup.material.diffuse = 0x1.ef9fap-4f;
  setup.material.specular = 0x1.f3f20ep-1f;
  setup.material.exponent = 0x1.dp+5f;
  const float colour[3] = {0x1.f3f24ap-1f, 0x1.f20004p-1f, 0x1.f3f3f4p-1f};
  for (int k = 0; k < 3; ++k) setup.material.colour[k] = colour[k];
  const float viewer[3] = {0x1p-149f, -0x1.fffffap+0f, 0x1p-149f};
  const float dirs[3][3] = {{0x1p-149f, 0x1.e7e7e8p+0f, -0x1.d2675p+0f},
                            {-0x1.8fe07p-2f, -0x1.e90038p-1f, -0x1.e90558p-1f},
                            {0x1.92p-142f, 0x1.6fe7e8p+0f, 0x1p-149f}};
  const float intensities[3] = {0x1.27e442p-2f, 0x1.05a038p-3f, 0x1.f3f3f4p-1f};
  for (int k = 0; k < 3; ++k) setup.viewer.direction[k] = viewer[k];
  setup.light_count = 3;
  for (int l = 0; l < 3; ++l) {
    for (int k = 0; k < 3; ++k) setup.lights[l].direction[k] = dirs[l][k];
    setup.lights[l].intensity = intensities[l];
  }
  spanshade::Span span;
  span.count = 474;
  const float n0[3] = {0x1.9be7e4p+0f, 0x1p-149f, 0.0f}, dn[3] = {0x1.3468p-11f, 0x1.34c8p-11f, 0x1.865322p-5f};
  for (int k = 0; k < 3; ++k) {
    span.n0[k] = n0[k];
    span.dn[k] = dn[k];
  }

  std::vector<float> first_ieee;
  for (Isa isa : supported()) {
    for (int mi = 0; mi < spanshade::kMethodCount; ++mi) {
      const auto m = static_cast<Method>(mi);
      const std::string label = std::string(spanshade::isa_name(isa)) + " " + spanshade::method_name(m);
      spanshade::Shader shader;
      const std::vector<float> out = shade(setup, m, isa, span, &shader);
      for (int l = 0; l < setup.light_count; ++l) {
        const float* h = spanshade::detail::state_of(shader).prepared.lights[l].h;
        const double len = std::sqrt(double{h[0]} * h[0] + double{h[1]} * h[1] + double{h[2]} * h[2]);
        EXPECT_TRUE(len == 0.0 || std::fabs(len - 1.0) < 1e-6) << label << ": |H| of light " << l << " is " << len;
      }
      for (float v : out) ASSERT_TRUE(v >= 0.0f && v <= 1.0f) << label << ": " << v;
      if (m != Method::exact_ieee) continue;
      if (first_ieee.empty()) first_ieee = out;
      EXPECT_EQ(out, first_ieee) << label << " differs from the first ISA";
      const spanshade::reference::Lighting lit = lighting_of(setup, shader);
      for (int i = 0; i < span.count; ++i) {
        ASSERT_NEAR(out[static_cast<std::size_t>(i)], spanshade::reference::phong_pixel(lit, span, i), 1e-5)
            << label << " pixel " << i;
      }
    }
  }
}

// Every exact method and adaptive, on every supported ISA: each pixel within 1e-5 of float64 Phong, and pixel
// `ambient_pixel` (if >= 0) exactly the ambient term.
void expect_positional_span_matches_reference(const spanshade::ShadingSetup& setup, const spanshade::Span& span,
                                              int ambient_pixel) {
  const spanshade::reference::Lighting lit = spanshade::reference::lighting_from(setup);
  for (Isa isa : supported()) {
    for (Method m : {Method::exact_naive, Method::exact, Method::exact_ieee, Method::adaptive}) {
      spanshade::Shader shader;
      const std::vector<float> out = shade(setup, m, isa, span, &shader);
      if (ambient_pixel >= 0) {
        EXPECT_EQ(out[ambient_pixel], setup.material.ambient)
            << spanshade::isa_name(isa) << " " << spanshade::method_name(m);
      }
      for (int i = 0; i < span.count; ++i) {
        EXPECT_NEAR(out[i], spanshade::reference::phong_pixel(lit, span, i), 1e-5)
            << spanshade::isa_name(isa) << " " << spanshade::method_name(m) << " pixel " << i;
      }
    }
  }
}

// A point light, exponent 0 with specular 1, a 19-pixel span whose step is 2^99: pixel 0 (a unit normal) is
// 2^-103 of the span's largest end component, so spanshade.h makes it a zero normal, ambient only; normalized
// instead, 0^0 = 1 would light it fully (1 against 2^-8). Every pixel is checked against float64 Phong, which
// applies the same rule.
TEST(FuzzRegressions, PositionalTinyPixelOfAHugeSpanIsAZeroNormal) {
  spanshade::ShadingSetup setup;
  setup.material.ambient = 0x1p-8f;
  setup.material.diffuse = 1.0f;
  setup.material.specular = 1.0f;
  setup.material.exponent = 0.0f;
  setup.lights[0].kind = spanshade::LightKind::point;
  setup.lights[0].position[2] = 10.0f;
  spanshade::Span span;
  span.count = 19;
  const float n0[3] = {0x1.bdbc8p-1f, -0x1.65ef88p-1f, -0x1.909cep-3f};
  const float dn[3] = {0x1.93e594p+99f, -0x1.edb47p-1f, 0.0f};
  for (int c = 0; c < 3; ++c) {
    span.n0[c] = n0[c];
    span.dn[c] = dn[c];
  }
  expect_positional_span_matches_reference(setup, span, 0);
}

// A zero normal in a positional scene at exponent 0: ambient only, as in directional scenes (0^0 = 1 must not
// light it), on the vector form that shades spans passing through zero length.
TEST(FuzzRegressions, PositionalZeroNormalAtExponentZeroIsAmbient) {
  spanshade::ShadingSetup setup;
  setup.material.specular = 0.5f;
  setup.material.exponent = 0.0f;
  setup.lights[0].kind = spanshade::LightKind::point;
  setup.lights[0].position[2] = 10.0f;
  spanshade::Span span;  // pixel 2 is exactly zero
  span.count = 5;
  span.n0[0] = -1.0f;
  span.n0[1] = 0.0f;
  span.n0[2] = 0.0f;
  span.dn[0] = 0.5f;
  expect_positional_span_matches_reference(setup, span, 2);
}

// A positional scene, a 2016-pixel span whose step is -FLT_MAX: its far end overflows float, which spanshade.h
// accepts (the span is rescaled by a power of two), so the positional setup must not count the overflowed end
// as a non-finite input (the whole span would shade ambient only: 0.12 against float64's 0.41 at pixel 1).
TEST(FuzzRegressions, PositionalSpanWhoseEndOverflowsIsShaded) {
  spanshade::ShadingSetup setup;
  setup.material.specular = 0.3f;
  setup.lights[0].kind = spanshade::LightKind::point;
  setup.lights[0].position[2] = 10.0f;
  spanshade::Span span;
  span.count = 2016;
  const float n0[3] = {2.0f, 2.0f, -0x1.807c48p-2f};
  const float dn[3] = {-0x1.fffffep+127f, -0x1.9cf82p-1f, 0.0f};
  for (int c = 0; c < 3; ++c) {
    span.n0[c] = n0[c];
    span.dn[c] = dn[c];
  }
  expect_positional_span_matches_reference(setup, span, -1);
}

}  // namespace

// Gouraud on a span whose first normal has a denormal component and lies 2^-132 below the span's largest one
// (light (0, 0, 2^-126), exponent 0). That end is a zero normal by the careful path's rule, as for exact
// (ambient only), with or without the caller's FTZ/DAZ: normalized from its float inputs, DAZ would read the
// denormal component as zero and turn its direction, moving the interpolated pixels.
TEST(FuzzRegressions, GouraudEndFarBelowItsSpanIsTheSameUnderFtzDaz) {
  spanshade::ShadingSetup setup;
  setup.material.diffuse = 0x1.ccccccp-1f;
  setup.material.specular = 0.5f;
  setup.material.exponent = 0.0f;
  setup.lights[0].direction[0] = setup.lights[0].direction[1] = 0.0f;
  setup.lights[0].direction[2] = 0x1p-126f;
  spanshade::Span span;
  span.count = 2033;
  span.n0[0] = 0.0f;
  span.n0[1] = 0x1.fcp-128f;  // denormal
  span.n0[2] = 0x1.017fp-125f;
  span.dn[0] = -0x1.99999ap-5f;
  span.dn[1] = -0x1.999998p-5f;
  span.dn[2] = 0.0f;
  for (Isa isa : supported()) {
    spanshade::Shader shader;
    const std::vector<float> plain = shade(setup, Method::gouraud, isa, span, &shader);
    const std::vector<float> flushed = spanshade::test::with_denormals_flushed(
        true, [&] { return shade(setup, Method::gouraud, isa, span, &shader); });
    EXPECT_EQ(plain, flushed) << spanshade::isa_name(isa);
    EXPECT_EQ(plain[0], setup.material.ambient)
        << spanshade::isa_name(isa) << ": the end far below its span is a zero normal";
  }
}
