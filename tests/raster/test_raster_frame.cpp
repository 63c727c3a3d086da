// The rasterizer: the top-left fill rule leaves no holes and no double coverage, frames and images do not
// depend on the thread count, and an `exact` sphere matches float64 Phong within 1 LSB.
#include <spanshade_raster/camera.hpp>
#include <spanshade_raster/error.hpp>
#include <spanshade_raster/error_map.hpp>
#include <spanshade_raster/mesh_set.hpp>
#include <spanshade_raster/procedural.hpp>
#include <spanshade_raster/rasterizer.hpp>
#include <spanshade_raster/shade_frame.hpp>

#include <gtest/gtest.h>
#include <reference.hpp>

#include <cmath>
#include <cstdlib>
#include <cstring>
#include <random>

#include "materials.hpp"

namespace spanshade::test {
namespace {

using raster::Frame;
using raster::Mesh;

// A flat mesh given directly in NDC (identity camera): screen positions are exact, so vertices can sit
// on pixel centres and edges can pass through them, the cases the fill rule decides.
Mesh flat_mesh(const std::vector<glm::vec2>& points, const std::vector<glm::uvec3>& tris) {
  Mesh m;
  m.name = "flat";
  for (const glm::vec2& p : points) {
    m.positions.emplace_back(p.x, p.y, 0.0f);
    m.normals.emplace_back(0.0f, 0.0f, 1.0f);
  }
  m.triangles = tris;
  return m;
}

// How many spans cover each pixel.
std::vector<int> coverage(const Frame& f, const std::vector<raster::SpanRecord>& spans) {
  std::vector<int> c(static_cast<std::size_t>(f.width) * f.height, 0);
  for (const auto& s : spans)
    for (int k = 0; k < s.count; ++k) ++c[static_cast<std::size_t>(s.y) * f.width + s.x0 + k];
  return c;
}

// NDC coordinate of pixel boundary or centre `p` (in pixels) on a 16-pixel axis.
float ndc(double p) { return static_cast<float>(p / 8.0 - 1.0); }

TEST(RasterFill, FanAndQuadCoverTheSamePixelsOnce) {
  const raster::Camera identity;
  std::mt19937 rng(7);
  std::uniform_int_distribution<int> half_pixels(2, 30);  // positions on pixel centres and boundaries
  for (int round = 0; round < 50; ++round) {
    // A convex quad (axis-aligned rectangle) with corners on half-pixel positions, and an interior point.
    const double x0 = half_pixels(rng) / 2.0, x1 = x0 + 1 + half_pixels(rng) / 4.0;
    const double y0 = half_pixels(rng) / 2.0, y1 = y0 + 1 + half_pixels(rng) / 4.0;
    const double cx = (x0 + x1) / 2.0, cy = (y0 + y1) / 2.0;
    const std::vector<glm::vec2> pts = {
        {ndc(x0), ndc(y0)}, {ndc(x1), ndc(y0)}, {ndc(x1), ndc(y1)}, {ndc(x0), ndc(y1)}, {ndc(cx), ndc(cy)}};
    const Mesh quad = flat_mesh(pts, {{0, 1, 2}, {0, 2, 3}});
    const Mesh fan = flat_mesh(pts, {{4, 0, 1}, {4, 1, 2}, {4, 2, 3}, {4, 3, 0}});
    const Frame a = raster::rasterize(quad, identity, 16, 16);
    const Frame b = raster::rasterize(fan, identity, 16, 16);
    const std::vector<int> ca = coverage(a, a.spans), cb = coverage(b, b.spans);
    int covered = 0;
    for (std::size_t i = 0; i < ca.size(); ++i) {
      ASSERT_LE(ca[i], 1) << "round " << round << " pixel " << i << " covered twice (quad)";
      ASSERT_LE(cb[i], 1) << "round " << round << " pixel " << i << " covered twice (fan)";
      ASSERT_EQ(ca[i], cb[i]) << "round " << round << " pixel " << i << ": a hole or an extra pixel";
      covered += ca[i];
    }
    // The top-left rule covers exactly the pixel centres in [x0, x1) x [y0, y1) (y grows downwards
    // in pixels while NDC y grows upwards: the rectangle's pixel rows are [16 - y1, 16 - y0)).
    // Pixels outside the 16x16 viewport are scissored away.
    auto first = [](double edge) { return std::min(16.0, std::max(0.0, std::ceil(edge - 0.5))); };
    const int nx = static_cast<int>(first(x1) - first(x0));
    const int ny = static_cast<int>(first(16 - y0) - first(16 - y1));
    EXPECT_EQ(covered, nx * ny) << "round " << round;
    EXPECT_EQ(b.visible_pixels(), static_cast<std::uint64_t>(covered));  // coplanar: every span pixel visible
  }
}

TEST(RasterFill, DepthKeepsTheNearerTriangle) {
  // Two overlapping triangles; the second is nearer (NDC z smaller) and must win where they overlap.
  Mesh m = flat_mesh({{-1, -1}, {1, -1}, {-1, 1}, {-1, -1}, {1, -1}, {1, 1}}, {{0, 1, 2}, {3, 4, 5}});
  for (int k = 3; k < 6; ++k) m.positions[k].z = -0.5f;
  const Frame f = raster::rasterize(m, raster::Camera{}, 32, 32);
  const std::vector<int> vis = coverage(f, f.visible);
  for (int c : vis) ASSERT_LE(c, 1);
  std::vector<int> owner(32 * 32, -1);
  for (const auto& r : f.visible)
    for (int k = 0; k < r.count; ++k)
      owner[static_cast<std::size_t>(r.y) * 32 + r.x0 + k] = static_cast<int>(r.triangle);
  // Pixel (16, 28) is in both (the bottom quarter of the screen); pixel (2, 16) only in the first.
  EXPECT_EQ(owner[static_cast<std::size_t>(28) * 32 + 16], 1);
  EXPECT_EQ(owner[static_cast<std::size_t>(16) * 32 + 2], 0);
  EXPECT_EQ(owner[static_cast<std::size_t>(2) * 32 + 2], -1);  // top-left corner: neither
}

bool same_records(const std::vector<raster::SpanRecord>& a, const std::vector<raster::SpanRecord>& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (a[i].y != b[i].y || a[i].x0 != b[i].x0 || a[i].count != b[i].count || a[i].triangle != b[i].triangle ||
        std::memcmp(a[i].n0, b[i].n0, sizeof a[i].n0) != 0 || std::memcmp(a[i].dn, b[i].dn, sizeof a[i].dn) != 0) {
      return false;
    }
  }
  return true;
}

TEST(RasterThreads, FrameAndImageIndependentOfThreadCount) {
  const Mesh mesh = raster::load_mesh(std::string(SPANSHADE_SOURCE_DIR) + "/meshes/teapot.obj");
  ShadingSetup setup = frame_material(true);
  setup.method = Method::adaptive;
  Shader shader;
  ASSERT_EQ(prepare(setup, &shader), Status::ok);
  for (int view = 0; view < raster::kViewCount; ++view) {
    const Frame one = raster::capture_frame(mesh, raster::View{view}, 203, 157, 1);
    const raster::ShadedFrame ref = raster::shade_frame(one, shader, 1);
    ASSERT_GT(one.visible.size(), 100u);
    for (int threads : {2, 3, 7, 64}) {
      const Frame many = raster::capture_frame(mesh, raster::View{view}, 203, 157, threads);
      EXPECT_TRUE(same_records(one.spans, many.spans)) << "view " << view << ", " << threads << " threads";
      EXPECT_TRUE(same_records(one.visible, many.visible)) << "view " << view << ", " << threads << " threads";
      const raster::ShadedFrame img = raster::shade_frame(many, shader, threads);
      EXPECT_EQ(img.image.rgba, ref.image.rgba) << "view " << view << ", " << threads << " threads";
      EXPECT_EQ(std::memcmp(img.intensity.data(), ref.intensity.data(), ref.intensity.size() * sizeof(float)), 0);
    }
  }
}

TEST(RasterSphere, ExactImageMatchesFloat64PhongWithinOneLsb) {
  const Mesh sphere = raster::make_sphere(960);
  const int w = 160, h = 120;
  const Frame frame = raster::capture_frame(sphere, raster::View{0}, w, h);
  for (bool specular : {false, true}) {
    ShadingSetup setup = frame_material(specular);
    setup.method = Method::exact;
    Shader shader;
    ASSERT_EQ(prepare(setup, &shader), Status::ok);
    const raster::ShadedFrame shaded = raster::shade_frame(frame, shader);
    const reference::Lighting lit = reference::lighting_from(setup);
    std::uint64_t pixels = 0;
    for (const raster::SpanRecord& r : frame.visible) {
      Span span;
      span.count = r.count;
      std::copy(r.n0, r.n0 + 3, span.n0);
      std::copy(r.dn, r.dn + 3, span.dn);
      for (int i = 0; i < r.count; ++i, ++pixels) {
        const double truth = reference::phong_pixel(lit, span, i);
        const std::uint32_t got = shaded.image.rgba[static_cast<std::size_t>(r.y) * w + r.x0 + i];
        for (int c = 0; c < 3; ++c) {
          const int want = reference::to_lsb(truth, setup.material.colour[c]);
          ASSERT_LE(std::abs(static_cast<int>(got >> (8 * c) & 0xff) - want), 1)
              << "pixel (" << r.x0 + i << ", " << r.y << ") channel " << c;
        }
      }
    }
    // The fitted sphere fills most of the narrower side: a disc of diameter ~h.
    EXPECT_GT(pixels, static_cast<std::uint64_t>(0.6 * 3.14159 / 4 * h * h));
    EXPECT_LT(pixels, static_cast<std::uint64_t>(3.14159 / 4 * h * h));
    EXPECT_EQ(pixels, frame.visible_pixels());
    // Every pixel inside the silhouette is shaded: no holes or cracks along the triangles' edges.
    int holes = 0;
    for (int y = 1; y + 1 < h; ++y)
      for (int x = 1; x + 1 < w; ++x) {
        auto shaded_at = [&](int xx, int yy) {
          return shaded.intensity[static_cast<std::size_t>(yy) * w + xx] >= 0.0f;
        };
        if (!shaded_at(x, y) && shaded_at(x - 1, y) && shaded_at(x + 1, y) && shaded_at(x, y - 1) &&
            shaded_at(x, y + 1))
          ++holes;
      }
    EXPECT_EQ(holes, 0);
    const raster::ErrorStats st = raster::error_stats(raster::error_lsb(frame, shaded, setup));
    EXPECT_EQ(st.pixels, pixels);
    EXPECT_LT(st.max_lsb, 2e-6 * 255.0 * 2);  // the exact kernel's contract: 2e-6 absolute (margin x2)
  }
}

TEST(RasterCamera, ViewsAreDistinctAndCentred) {
  const Mesh sphere = raster::make_sphere(960);
  std::vector<std::vector<raster::SpanRecord>> seen;
  for (int v = 0; v < raster::kViewCount; ++v) {
    const Frame f = raster::capture_frame(sphere, raster::View{v}, 64, 64);
    double sx = 0, sy = 0, n = 0;
    for (const auto& r : f.visible)
      for (int k = 0; k < r.count; ++k) sx += r.x0 + k + 0.5, sy += r.y + 0.5, n += 1;
    EXPECT_NEAR(sx / n, 32.0, 0.5) << "view " << v;
    EXPECT_NEAR(sy / n, 32.0, 0.5) << "view " << v;
  }
  EXPECT_THROW(raster::capture_frame(sphere, raster::View{4}, 64, 64), raster::Error);
  EXPECT_THROW(raster::capture_frame(sphere, raster::View{0}, 20000, 64), raster::Error);
}

TEST(RasterErrorStats, PercentileAndLegend) {
  std::vector<float> err(1000, 0.0f);
  for (int i = 0; i < 1000; ++i) err[i] = static_cast<float>(i);
  err.push_back(raster::kNoPixel);
  const raster::ErrorStats st = raster::error_stats(err);
  EXPECT_EQ(st.pixels, 1000u);
  EXPECT_EQ(st.max_lsb, 999.0);
  EXPECT_DOUBLE_EQ(st.mean_lsb, 499.5);
  EXPECT_EQ(st.p999_lsb, 998.0);  // nearest rank: 999th of 1000
  EXPECT_EQ(raster::error_scale(0.3), 0.5);
  EXPECT_EQ(raster::error_scale(1.0), 1.0);
  EXPECT_EQ(raster::error_scale(3e-5), 1e-4);
  const raster::Image map = raster::error_map_image(std::vector<float>(40 * 30, 0.25f), 40, 30, 0.5);
  EXPECT_EQ(map.width, 40);
  EXPECT_GT(map.height, 30);                      // legend strip below
  EXPECT_EQ(map.rgba[0], map.rgba[40 * 30 - 1]);  // uniform error, uniform colour
}

}  // namespace
}  // namespace spanshade::test
