// The fast frame (raster::FrameContext): the pixels it covers are the span capture's visible runs, culling
// and the shading pass change no covered pixel, the near plane and the guard band clip without gaps,
// interpolation is perspective-correct against a float64 ray cast, and the image is the same for any thread
// count and any ISA that rasterized it.
#include <spanshade_raster/camera.hpp>
#include <spanshade_raster/error.hpp>
#include <spanshade_raster/error_map.hpp>
#include <spanshade_raster/frame_context.hpp>
#include <spanshade_raster/mesh.hpp>
#include <spanshade_raster/procedural.hpp>
#include <spanshade_raster/rasterizer.hpp>

#include <gtest/gtest.h>
#include <sys/resource.h>

#include <glm/geometric.hpp>
#include <glm/gtc/matrix_transform.hpp>

#include <cmath>
#include <cstring>

#include "materials.hpp"

namespace spanshade::test {
namespace {

using raster::FrameContext;
using raster::Mesh;
using raster::Scene;

Shader shader_for(Method method, bool specular, Isa isa = Isa::best) {
  ShadingSetup setup = frame_material(specular);
  setup.method = method;
  setup.isa = isa;
  Shader s;
  EXPECT_EQ(prepare(setup, &s), Status::ok);
  return s;
}

Mesh teapot() { return raster::load_mesh(std::string(SPANSHADE_SOURCE_DIR) + "/meshes/teapot.obj"); }

// Covered pixels of a render: where the intensity was written.
std::vector<bool> covered(const FrameContext& c) {
  std::vector<bool> out(static_cast<std::size_t>(c.width()) * c.height());
  for (std::size_t i = 0; i < out.size(); ++i) out[i] = c.intensity()[i] >= 0.0f;
  return out;
}

std::vector<bool> visible_of(const raster::Frame& f) {
  std::vector<bool> out(static_cast<std::size_t>(f.width) * f.height, false);
  for (const raster::SpanRecord& r : f.visible)
    for (int k = 0; k < r.count; ++k) out[static_cast<std::size_t>(r.y) * f.width + r.x0 + k] = true;
  return out;
}

raster::RenderOptions with_intensity(raster::ShadingPass pass = raster::ShadingPass::visible) {
  raster::RenderOptions o;
  o.pass = pass;
  o.intensity = true;
  return o;
}

TEST(RasterRender, CoversExactlyTheCapturesVisibleRunsWithinContract) {
  const Mesh meshes[] = {teapot(), raster::make_sphere(960), raster::make_torus(1024)};
  const Shader exact = shader_for(Method::exact, true);
  ShadingSetup setup = frame_material(true);
  for (const Mesh& mesh : meshes) {
    for (int view = 0; view < raster::kViewCount; view += 3) {
      const Scene scene = raster::make_scene(mesh, raster::View{view}, 211, 163);
      const raster::Frame frame = raster::rasterize(scene, 211, 163);
      for (auto pass : {raster::ShadingPass::visible, raster::ShadingPass::forward}) {
        FrameContext ctx;
        const raster::FrameStats& st = ctx.render(scene, 211, 163, exact, with_intensity(pass));
        EXPECT_EQ(st.covered_pixels, frame.visible_pixels()) << mesh.name;
        EXPECT_EQ(covered(ctx), visible_of(frame)) << mesh.name << " view " << view;
        EXPECT_GE(st.rasterized_pixels, st.covered_pixels);
        if (pass == raster::ShadingPass::visible) {
          EXPECT_EQ(st.shaded_pixels, st.covered_pixels);
        }
        const raster::ErrorStats err = raster::error_stats(raster::error_lsb_triangles(frame, ctx.intensity(), setup));
        EXPECT_EQ(err.pixels, frame.visible_pixels());
        EXPECT_LT(err.max_lsb, 2 * (2e-6 + 1e-7 * 32) * 255.0) << mesh.name << " " << raster::shading_pass_name(pass);
        // Uncovered pixels keep the background (which no pixel of this material can take: its blue is
        // above its red, the material's the other way).
        for (std::size_t i = 0; i < 211u * 163u; ++i) {
          ASSERT_EQ(ctx.rgba()[i] == raster::kBackground, ctx.intensity()[i] < 0.0f) << i;
        }
      }
    }
  }
}

TEST(RasterRender, CullingBackFacesOfClosedMeshesChangesNoPixel) {
  const Shader shader = shader_for(Method::exact, true);
  for (const Mesh& mesh : {raster::make_sphere(960), raster::make_torus(1024), raster::make_icosphere(1280)}) {
    Scene culled = raster::make_scene(mesh, raster::View{1}, 160, 120);
    ASSERT_TRUE(culled.cull_back_faces) << mesh.name << " should be closed";
    Scene two_sided = culled;
    two_sided.cull_back_faces = false;
    FrameContext a, b;
    const raster::FrameStats sa = a.render(culled, 160, 120, shader);
    const raster::FrameStats sb = b.render(two_sided, 160, 120, shader);
    EXPECT_GT(sa.triangles_culled, mesh.triangles.size() / 3) << mesh.name;
    EXPECT_LT(sa.rasterized_pixels, sb.rasterized_pixels) << mesh.name;
    EXPECT_EQ(sa.covered_pixels, sb.covered_pixels) << mesh.name;
    EXPECT_EQ(std::memcmp(a.rgba(), b.rgba(), 160 * 120 * 4), 0) << mesh.name;
  }
  // The teapot is open (no bottom): its back faces are drawn, two-sided.
  EXPECT_FALSE(raster::make_scene(teapot(), raster::View{0}, 64, 64).cull_back_faces);
}

TEST(RasterRender, SameImageForAnyThreadCountPassAndRasterIsa) {
  const Mesh mesh = teapot();
  for (Method method : {Method::adaptive, Method::exact_ieee}) {
    const Shader shader = shader_for(method, true);
    for (int view = 0; view < raster::kViewCount; ++view) {
      const Scene scene = raster::make_scene(mesh, raster::View{view}, 203, 157);
      FrameContext one;
      one.render(scene, 203, 157, shader, with_intensity());
      for (int threads : {2, 3, 7, 64}) {
        FrameContext many(threads);
        for (int frame = 0; frame < 2; ++frame) {  // a reused context draws the same frame again
          many.render(scene, 203, 157, shader, with_intensity());
          EXPECT_EQ(std::memcmp(one.rgba(), many.rgba(), 203 * 157 * 4), 0) << threads << " threads, view " << view;
          EXPECT_EQ(std::memcmp(one.intensity(), many.intensity(), 203 * 157 * 4), 0) << threads << " threads";
        }
      }
    }
  }
  // exact-ieee shades bit-identically on every ISA, so any difference would come from the raster's SIMD
  // depth and visibility loops (each ISA's own).
  for (int i = 0; i < kIsaCount; ++i) {
    const Isa isa = static_cast<Isa>(i);
    if (!isa_supported(isa)) continue;
    const Scene scene = raster::make_scene(mesh, raster::View{2}, 203, 157);
    FrameContext ref, ctx(2);
    ref.render(scene, 203, 157, shader_for(Method::exact_ieee, true, Isa::scalar), with_intensity());
    ctx.render(scene, 203, 157, shader_for(Method::exact_ieee, true, isa));
    EXPECT_EQ(std::memcmp(ref.rgba(), ctx.rgba(), 203 * 157 * 4), 0) << isa_name(isa);
    ctx.render(scene, 203, 157, shader_for(Method::exact_ieee, true, isa),
               with_intensity(raster::ShadingPass::forward));
    EXPECT_EQ(covered(ctx), covered(ref)) << isa_name(isa) << ", forward pass";
  }
}

// A quad (two triangles) given by its corners, with one normal per corner.
Mesh quad(const glm::vec3 p[4], const glm::vec3 n[4]) {
  Mesh m;
  m.name = "quad";
  for (int k = 0; k < 4; ++k) {
    m.positions.push_back(p[k]);
    m.normals.push_back(glm::normalize(n[k]));
  }
  m.triangles = {{0, 1, 2}, {0, 2, 3}};
  return m;
}

raster::Camera camera_at(const glm::dvec3& eye, const glm::dvec3& at, double fovy_deg, double aspect, double near,
                         double far) {
  raster::Camera c;
  c.view = glm::lookAt(eye, at, glm::dvec3(0, 1, 0));
  c.projection = glm::perspective(fovy_deg * 3.14159265358979323846 / 180.0, aspect, near, far);
  return c;
}

// The float64 ray through pixel centre (x, y) in view space (camera at the origin looking down -z).
glm::dvec3 ray(const raster::Camera& cam, int w, int h, int x, int y) {
  const double ndc_x = (x + 0.5) / w * 2.0 - 1.0, ndc_y = 1.0 - (y + 0.5) / h * 2.0;
  return glm::dvec3(ndc_x / cam.projection[0][0], ndc_y / cam.projection[1][1], -1.0);
}

// A ground quad through the near plane (from behind the camera to far ahead), seen from just above it:
// the near plane and the guard band clip it, and what is left must cover exactly the pixels whose float64
// ray hits the quad between the near and far planes (pixels within 1e-3 px of an edge excepted), with the
// normal of every covered pixel the float64 perspective-correct interpolation at the hit point.
TEST(RasterClip, NearPlaneAndGuardBandAgainstFloat64RayCast) {
  const glm::vec3 p[4] = {{-30, 0, 40}, {30, 0, 40}, {30, 0, -200}, {-30, 0, -200}};
  const glm::vec3 n[4] = {{0.6f, 1, 0}, {-0.6f, 1, 0.3f}, {0, 1, -0.8f}, {0.3f, 1, 0.5f}};
  const Mesh m = quad(p, n);
  const int w = 160, h = 120;
  const double near = 0.5, far = 150.0;
  const raster::Camera cam = camera_at({0.3, 1.2, 0}, {0.5, 0.9, -10}, 60.0, double(w) / h, near, far);
  const raster::Frame f = raster::rasterize(m, cam, w, h);
  const std::vector<bool> got = visible_of(f);

  const glm::dmat4 view = cam.view;
  glm::dvec3 pv[4], nv[4];
  for (int k = 0; k < 4; ++k) {
    pv[k] = glm::dvec3(view * glm::dvec4(glm::dvec3(p[k]), 1.0));
    nv[k] = glm::normalize(glm::dmat3(view) * glm::normalize(glm::dvec3(n[k])));
  }
  int checked = 0, hits = 0, edge = 0;
  double worst = 0.0;
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      const glm::dvec3 d = ray(cam, w, h, x, y);
      // Hit with the quad's plane (both triangles are coplanar), barycentrics in the triangle it falls in.
      const glm::dvec3 normal = glm::cross(pv[1] - pv[0], pv[2] - pv[0]);
      const double t = glm::dot(normal, pv[0]) / glm::dot(normal, d);
      const glm::dvec3 q = t * d;
      bool hit = false, near_edge = false;
      glm::dvec3 interpolated(0.0);
      for (const glm::uvec3 tri : m.triangles) {
        const glm::dvec3 a = pv[tri[0]], b = pv[tri[1]], c = pv[tri[2]];
        const double area = glm::length(glm::cross(b - a, c - a));
        const double l0 = glm::dot(glm::cross(c - b, q - b), normal) / glm::length(normal) / area;
        const double l1 = glm::dot(glm::cross(a - c, q - c), normal) / glm::length(normal) / area;
        const double l2 = 1.0 - l0 - l1;
        if (std::min({l0, l1, l2}) > 1e-6) {
          hit = true;
          interpolated = l0 * nv[tri[0]] + l1 * nv[tri[1]] + l2 * nv[tri[2]];
        }
        if (std::min({std::abs(l0), std::abs(l1), std::abs(l2)}) <= 1e-6) near_edge = true;
      }
      const double depth = -q.z;
      if (std::abs(depth - near) < 1e-3 || std::abs(depth - far) < 0.5) near_edge = true;
      hit = hit && t > 0 && depth >= near && depth <= far;
      if (near_edge) {
        ++edge;
        continue;
      }
      ++checked;
      ASSERT_EQ(got[static_cast<std::size_t>(y) * w + x], hit) << "pixel (" << x << ", " << y << ")";
      if (!hit) continue;
      ++hits;
      // The span's normal at this pixel, normalized, against the perspective-correct float64 normal.
      for (const raster::SpanRecord& r : f.visible) {
        if (r.y != y || x < r.x0 || x >= r.x0 + r.count) continue;
        const int i = x - r.x0;
        const glm::dvec3 s(r.n0[0] + double(i) * r.dn[0], r.n0[1] + double(i) * r.dn[1], r.n0[2] + double(i) * r.dn[2]);
        worst = std::max(worst, glm::length(glm::normalize(s) - glm::normalize(interpolated)));
      }
    }
  }
  EXPECT_GT(hits, w * h / 4);  // the ground fills the lower part of the view, up to the horizon
  EXPECT_LT(edge, w * h / 20);
  EXPECT_LT(worst, 1e-4) << "normal direction error against the perspective-correct interpolation";
}

// The same quad's normals interpolated affinely in screen space instead (the unit normals, no 1/w) miss
// the float64 field by far more than the tolerance above: the test can tell the two apart.
TEST(RasterClip, PerspectiveCorrectionMatters) {
  const glm::vec3 p[4] = {{-3, 0, -1}, {3, 0, -1}, {3, 0, -60}, {-3, 0, -60}};
  const glm::vec3 n[4] = {{1, 1, 0}, {-1, 1, 0}, {-1, 1, 0}, {1, 1, 0}};
  const Mesh m = quad(p, n);
  const raster::Camera cam = camera_at({0, 1, 0}, {0, 0.5, -10}, 60.0, 1.0, 0.5, 100.0);
  const raster::Frame f = raster::rasterize(m, cam, 64, 64);
  double max_gap = 0.0;
  for (const raster::SpanRecord& r : f.visible) {
    const raster::TriangleNormals& tn = f.triangle_normals[r.triangle];
    const spanshade::Triangle& tri = f.plane_triangles[r.triangle];
    // Affine screen-space interpolation of the unit normals at the span's first pixel.
    const double X = r.x0 + 0.5 - tri.x[0], Y = r.y + 0.5 - tri.y[0];
    const double ex1 = double(tri.x[1]) - tri.x[0], ey1 = double(tri.y[1]) - tri.y[0];
    const double ex2 = double(tri.x[2]) - tri.x[0], ey2 = double(tri.y[2]) - tri.y[0];
    const double det = ex1 * ey2 - ex2 * ey1;
    const double l1 = (X * ey2 - Y * ex2) / det, l2 = (Y * ex1 - X * ey1) / det;
    const glm::dvec3 affine = (1 - l1 - l2) * glm::dvec3(tn.n[0]) + l1 * glm::dvec3(tn.n[1]) + l2 * glm::dvec3(tn.n[2]);
    const glm::dvec3 span(r.n0[0], r.n0[1], r.n0[2]);
    max_gap = std::max(max_gap, glm::length(glm::normalize(affine) - glm::normalize(span)));
  }
  EXPECT_GT(max_gap, 0.05);
}

// A quad far larger than the view (corners hundreds of image widths outside it, so the guard band clips it)
// covers every pixel exactly once.
TEST(RasterClip, HugeQuadCoversEveryPixelOnce) {
  const glm::vec3 p[4] = {{-5000, -4000, -10}, {6000, -4500, -10}, {5500, 7000, -10}, {-4500, 5000, -10}};
  const glm::vec3 n[4] = {{0, 0, 1}, {0, 0, 1}, {0, 0, 1}, {0, 0, 1}};
  const Mesh m = quad(p, n);
  const raster::Camera cam = camera_at({0, 0, 0}, {0, 0, -1}, 40.0, 4.0 / 3.0, 1.0, 100.0);
  const raster::Frame f = raster::rasterize(m, cam, 96, 72);
  std::vector<int> count(96 * 72, 0);
  for (const raster::SpanRecord& r : f.spans)
    for (int k = 0; k < r.count; ++k) ++count[static_cast<std::size_t>(r.y) * 96 + r.x0 + k];
  for (int c : count) ASSERT_EQ(c, 1);
  EXPECT_EQ(f.visible_pixels(), 96u * 72u);
}

// Suite "Threads" so that CI's ThreadSanitizer job (Threads.*) runs the frame context's worker pool.
TEST(Threads, FrameContextBandsAgreeWithOneThread) {
  const Mesh mesh = raster::make_torus(1024);
  const Scene scene = raster::make_scene(mesh, raster::View{2}, 128, 96);
  const Shader shader = shader_for(Method::adaptive, true);
  FrameContext one, four(4);
  one.render(scene, 128, 96, shader, with_intensity());
  for (auto pass : {raster::ShadingPass::visible, raster::ShadingPass::forward, raster::ShadingPass::visible}) {
    four.render(scene, 128, 96, shader, with_intensity(pass));
    EXPECT_EQ(covered(four), covered(one)) << raster::shading_pass_name(pass);
    if (pass == raster::ShadingPass::visible) {
      EXPECT_EQ(std::memcmp(one.rgba(), four.rgba(), 128 * 96 * 4), 0);
    }
  }
  const raster::Frame a = raster::rasterize(scene, 128, 96, 1), b = raster::rasterize(scene, 128, 96, 4);
  EXPECT_EQ(a.visible_pixels(), b.visible_pixels());
  EXPECT_EQ(a.spans.size(), b.spans.size());
}

// Small meshes give every thread its own geometry, built at its first band; large ones (over 16384 triangles)
// share thread 0's. Both must give one thread's image and counts, also when one context alternates between
// scenes (each frame rebuilds what it uses) and sizes.
TEST(Threads, FrameContextGeometryPrivateOrSharedAgreesWithOneThread) {
  const Mesh small = raster::make_torus(1024), large = raster::make_sphere(40000);
  ASSERT_GT(large.triangles.size(), 16384u);
  const Shader shader = shader_for(Method::exact, true);
  FrameContext one, two(2), five(5);
  for (int round = 0; round < 2; ++round) {
    for (const Mesh* mesh : {&small, &large}) {
      for (const auto& [w, h] : {std::pair{128, 96}, std::pair{97, 203}}) {
        const Scene scene = raster::make_scene(*mesh, raster::View{round}, w, h);
        const raster::FrameStats ref = one.render(scene, w, h, shader, with_intensity());
        for (FrameContext* many : {&two, &five}) {
          const raster::FrameStats got = many->render(scene, w, h, shader, with_intensity());
          const std::string what = std::to_string(mesh->triangles.size()) + " triangles, " + std::to_string(w) + "x" +
                                   std::to_string(h) + ", " + std::to_string(many->threads()) + " threads";
          EXPECT_EQ(got.covered_pixels, ref.covered_pixels) << what;
          EXPECT_EQ(got.rasterized_pixels, ref.rasterized_pixels) << what;
          EXPECT_EQ(got.shaded_pixels, ref.shaded_pixels) << what;
          EXPECT_EQ(got.triangles_drawn, ref.triangles_drawn) << what;
          EXPECT_EQ(got.triangles_culled, ref.triangles_culled) << what;
          EXPECT_EQ(std::memcmp(one.rgba(), many->rgba(), std::size_t(w) * h * 4), 0) << what;
          EXPECT_EQ(std::memcmp(one.intensity(), many->intensity(), std::size_t(w) * h * sizeof(float)), 0) << what;
        }
      }
    }
  }
}

TEST(RasterRender, SteadyStateFramesDoNotFaultPages) {
  const Mesh mesh = raster::make_torus(1024);
  const Scene scene = raster::make_scene(mesh, raster::View{0}, 512, 512);
  const Shader shader = shader_for(Method::exact, true);
  FrameContext ctx(2);
  for (int i = 0; i < 2; ++i) ctx.render(scene, 512, 512, shader);
  // A first 512x512 frame touches ~3 MB (~750 pages); later frames reuse them. A few faults are allowed
  // for whatever else the process does meanwhile (sanitizer shadow memory, lazy binding), and the fewest of
  // three runs counts: it failed once in a full local ctest run and in none of 230 runs alone (the kernel can
  // take resident pages back on its own), while a context that allocated per frame would fault in every run.
  long fewest = -1;
  for (int run = 0; run < 3; ++run) {
    rusage before{}, after{};
    getrusage(RUSAGE_SELF, &before);
    for (int i = 0; i < 5; ++i) ctx.render(scene, 512, 512, shader);
    getrusage(RUSAGE_SELF, &after);
    const long faults = after.ru_minflt - before.ru_minflt;
    fewest = fewest < 0 || faults < fewest ? faults : fewest;
  }
  EXPECT_LT(fewest, 64);
}

TEST(RasterRender, BadInputsAreErrors) {
  const Mesh mesh = raster::make_sphere(240);
  const Scene scene = raster::make_scene(mesh, raster::View{0}, 32, 32);
  FrameContext ctx;
  const Shader shader = shader_for(Method::exact, false);
  EXPECT_THROW(ctx.render(scene, 0, 32, shader), raster::Error);
  EXPECT_THROW(ctx.render(scene, 20000, 32, shader), raster::Error);
  EXPECT_THROW(ctx.render(scene, 32, 32, Shader{}), raster::Error);
  EXPECT_THROW(FrameContext(0), raster::Error);
  EXPECT_THROW(FrameContext(65), raster::Error);
  Mesh broken = mesh;
  broken.normals.pop_back();
  Scene bad = scene;
  bad.mesh = &broken;
  EXPECT_THROW(ctx.render(bad, 32, 32, shader), raster::Error);
}

}  // namespace
}  // namespace spanshade::test
