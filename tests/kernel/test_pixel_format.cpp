// PixelFormat: bgra8 is rgba8 with the R and B bytes swapped, bit for bit, on every ISA, method, material and
// entry point (shade_span, shade_spans, shade_triangle, SpanQueue), since prepare() only permutes the colour;
// the float intensity output does not depend on the format; an out-of-range format is refused.
#include <gtest/gtest.h>
#include <spanshade/span_queue.h>

#include <random>
#include <vector>

#include "support.hpp"

namespace spanshade::test {
namespace {

std::uint32_t swap_r_b(std::uint32_t p) { return (p & 0xFF00FF00u) | ((p & 0xFFu) << 16) | ((p >> 16) & 0xFFu); }

ShadingSetup format_setup(Method method, Isa isa, bool specular, PixelFormat format) {
  ShadingSetup s;
  s.method = method;
  s.isa = isa;
  s.format = format;
  s.material.diffuse = specular ? 0.55f : 0.85f;
  s.material.specular = specular ? 0.35f : 0.0f;
  s.material.colour[0] = 1.0f, s.material.colour[1] = 0.6f, s.material.colour[2] = 0.25f;  // R, G, B all differ
  s.light_count = 2;
  s.lights[1].direction[0] = -1.0f;
  s.lights[1].intensity = 0.4f;
  return s;
}

class PixelFormatTest : public IsaTest {};

TEST_P(PixelFormatTest, Bgra8IsRgba8WithRAndBSwapped) {
  std::mt19937 rng(8888);
  std::vector<SpanCase> cases;
  for (int k = 0; k < scaled(40); ++k) cases.push_back(random_span(rng, 300));
  for (Method method : kAllMethods) {
    for (bool specular : {false, true}) {
      const Shader rgba = must_prepare(format_setup(method, isa(), specular, PixelFormat::rgba8));
      const Shader bgra = must_prepare(format_setup(method, isa(), specular, PixelFormat::bgra8));
      for (const SpanCase& c : cases) {
        const int n = c.span.count;
        std::vector<float> fi(n), gi(n), qi(n);
        std::vector<std::uint32_t> f(n), g(n), q(n);
        ASSERT_EQ(shade_span(rgba, c.span, fi.data(), f.data()), Status::ok);
        const SpanJob job{c.span, gi.data(), g.data()};
        ASSERT_EQ(shade_spans(bgra, &job, 1), Status::ok);
        {
          SpanQueue queue(bgra);
          ASSERT_EQ(queue.push(c.span, qi.data(), q.data()), Status::ok);
        }
        for (int i = 0; i < n; ++i) {
          ASSERT_EQ(g[i], swap_r_b(f[i])) << label_of(isa(), method, "pixel " + std::to_string(i));
          ASSERT_EQ(q[i], g[i]) << label_of(isa(), method, "queue, pixel " + std::to_string(i));
          ASSERT_EQ(std::memcmp(&fi[i], &gi[i], sizeof(float)), 0) << label_of(isa(), method, "intensity");
          ASSERT_EQ(gi[i], qi[i]);
        }
      }
    }
  }
}

TEST_P(PixelFormatTest, Bgra8ThroughTriangles) {
  Triangle tri;
  tri.x[0] = 2.5f, tri.y[0] = 1.5f, tri.x[1] = 60.5f, tri.y[1] = 9.5f, tri.x[2] = 20.5f, tri.y[2] = 50.5f;
  const float n[3][3] = {{-0.5f, 0.2f, 0.8f}, {0.6f, 0.1f, 0.8f}, {0.0f, -0.7f, 0.7f}};
  std::memcpy(tri.normal, n, sizeof n);
  for (Method method : {Method::exact, Method::adaptive, Method::exact_ieee, Method::floor}) {
    const Shader rgba = must_prepare(format_setup(method, isa(), true, PixelFormat::rgba8));
    const Shader bgra = must_prepare(format_setup(method, isa(), true, PixelFormat::bgra8));
    std::vector<std::uint32_t> a(40), b(40);
    for (int y = 10; y < 40; y += 7) {
      TriangleSpan s;
      s.x = 10, s.y = y, s.count = 30;
      s.rgba = a.data();
      ASSERT_EQ(shade_triangle(rgba, tri, &s, 1), Status::ok);
      s.rgba = b.data();
      ASSERT_EQ(shade_triangle(bgra, tri, &s, 1), Status::ok);
      for (int i = 0; i < 30; ++i)
        ASSERT_EQ(b[i], swap_r_b(a[i])) << label_of(isa(), method, "row " + std::to_string(y));
    }
  }
}

TEST(PixelFormat, OutOfRangeIsRefused) {
  ShadingSetup s;
  s.format = static_cast<PixelFormat>(kPixelFormatCount);
  Shader shader;
  EXPECT_EQ(prepare(s, &shader), Status::bad_format);
  s.format = static_cast<PixelFormat>(255);
  EXPECT_EQ(prepare(s, &shader), Status::bad_format);
  EXPECT_STREQ(pixel_format_name(PixelFormat::rgba8), "rgba8");
  EXPECT_STREQ(pixel_format_name(PixelFormat::bgra8), "bgra8");
  EXPECT_STREQ(pixel_format_name(static_cast<PixelFormat>(7)), "unknown");
  // A known byte in memory: pure red at full intensity is bytes FF 00 00 FF in rgba8, 00 00 FF FF in bgra8.
  s = ShadingSetup{};
  s.material.ambient = 1.0f, s.material.diffuse = 0.0f;
  s.material.colour[1] = s.material.colour[2] = 0.0f;
  for (PixelFormat f : {PixelFormat::rgba8, PixelFormat::bgra8}) {
    s.format = f;
    ASSERT_EQ(prepare(s, &shader), Status::ok);
    Span one;
    one.count = 1;
    std::uint32_t px = 0;
    ASSERT_EQ(shade_span(shader, one, nullptr, &px), Status::ok);
    EXPECT_EQ(px, f == PixelFormat::rgba8 ? 0xFF0000FFu : 0xFFFF0000u) << pixel_format_name(f);
  }
}

INSTANTIATE_TEST_SUITE_P(AllIsas, PixelFormatTest, ::testing::ValuesIn(kAllIsas), IsaParamName{});

}  // namespace
}  // namespace spanshade::test
