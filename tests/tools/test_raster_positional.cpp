// Point and spot lights and a local viewer in whole frames: the rasterizer's position interpolants (Span::p0,
// dp; Triangle::position) are the perspective-correct view-space positions of a float64 ray cast, an
// orthographic camera gives w = 1, and every method that shades positional scenes stays within its bound
// against float64 Phong on every pixel of whole frames, through both the frame context (shade_triangle())
// and the span path (shade_frame(), shade_spans()), on every ISA this CPU runs.
#include <spanshade_raster/camera.hpp>
#include <spanshade_raster/error_map.hpp>
#include <spanshade_raster/frame_context.hpp>
#include <spanshade_raster/mesh.hpp>
#include <spanshade_raster/procedural.hpp>
#include <spanshade_raster/rasterizer.hpp>
#include <spanshade_raster/shade_frame.hpp>

#include <gtest/gtest.h>

#include <glm/geometric.hpp>
#include <glm/gtc/matrix_transform.hpp>

#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "common.hpp"
#include "scene_options.hpp"
#include "reference.hpp"
#include "support.hpp"

namespace spanshade::test {
namespace {

using raster::Mesh;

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

// The homogeneous position of pixel i of a run, divided out: the view-space point it stands for.
glm::dvec3 position_of(const raster::SpanRecord& r, int i) {
  double h[4];
  for (int c = 0; c < 4; ++c) h[c] = double(r.p0[c]) + double(i) * double(r.dp[c]);
  return glm::dvec3(h[0], h[1], h[2]) / h[3];
}

// The same from the frame's plane triangle (shade_triangle()'s input), its planes evaluated in double.
glm::dvec3 plane_position_of(const spanshade::Triangle& tri, double x, double y) {
  const reference::TrianglePlanes planes(tri);
  const double dx = x - planes.x0, dy = y - planes.y0;
  double h[4];
  for (int c = 0; c < 4; ++c) h[c] = planes.p0[c] + dx * planes.p_dx[c] + dy * planes.p_dy[c];
  return glm::dvec3(h[0], h[1], h[2]) / h[3];
}

// A ground quad from behind the camera to far ahead (the near plane and the guard band clip it), seen from
// just above: every visible pixel's position, from the run and from the plane triangle, is the float64 ray
// cast's hit point, far closer than an affine (not perspective-correct) interpolation gets.
TEST(RasterPositions, PerspectiveCorrectAgainstFloat64RayCast) {
  const glm::vec3 p[4] = {{-30, 0, 40}, {30, 0, 40}, {30, 0, -200}, {-30, 0, -200}};
  const glm::vec3 n[4] = {{0, 1, 0}, {0, 1, 0}, {0, 1, 0}, {0, 1, 0}};
  const Mesh m = quad(p, n);
  const int w = 160, h = 120;
  raster::Camera cam;
  cam.view = glm::lookAt(glm::dvec3(0.3, 1.2, 0), glm::dvec3(0.5, 0.9, -10), glm::dvec3(0, 1, 0));
  cam.projection = glm::perspective(60.0 * 3.14159265358979323846 / 180.0, double(w) / h, 0.5, 150.0);
  const raster::Frame f = raster::rasterize(m, cam, w, h);
  ASSERT_GT(f.visible_pixels(), std::uint64_t(w * h / 4));
  const glm::dvec3 a(cam.view * glm::dvec4(glm::dvec3(p[0]), 1.0)), b(cam.view * glm::dvec4(glm::dvec3(p[1]), 1.0)),
      c(cam.view * glm::dvec4(glm::dvec3(p[2]), 1.0));
  const glm::dvec3 normal = glm::normalize(glm::cross(b - a, c - a));
  double worst_run = 0.0, worst_plane = 0.0, worst_affine = 0.0;
  for (const raster::SpanRecord& r : f.visible) {
    for (int i = 0; i < r.count; ++i) {
      const double x = r.x0 + i + 0.5, y = r.y + 0.5;
      const glm::dvec3 d((x / w * 2.0 - 1.0) / cam.projection[0][0], (1.0 - y / h * 2.0) / cam.projection[1][1], -1.0);
      const glm::dvec3 hit = glm::dot(normal, a) / glm::dot(normal, d) * d;
      const double scale = glm::length(hit);
      worst_run = std::max(worst_run, glm::length(position_of(r, i) - hit) / scale);
      worst_plane =
          std::max(worst_plane, glm::length(plane_position_of(f.plane_triangles[r.triangle], x, y) - hit) / scale);
      // Affine in screen space: the plane triangle's vertex positions by screen barycentrics.
      const spanshade::Triangle& t = f.plane_triangles[r.triangle];
      const double ex1 = double(t.x[1]) - t.x[0], ey1 = double(t.y[1]) - t.y[0];
      const double ex2 = double(t.x[2]) - t.x[0], ey2 = double(t.y[2]) - t.y[0];
      const double det = ex1 * ey2 - ex2 * ey1, X = x - t.x[0], Y = y - t.y[0];
      const double l1 = (X * ey2 - Y * ex2) / det, l2 = (Y * ex1 - X * ey1) / det, l[3] = {1.0 - l1 - l2, l1, l2};
      glm::dvec3 affine(0.0);
      for (int v = 0; v < 3; ++v) {
        affine += l[v] * glm::dvec3(t.position[v][0], t.position[v][1], t.position[v][2]) / double(t.position[v][3]);
      }
      worst_affine = std::max(worst_affine, glm::length(affine - hit) / scale);
    }
  }
  std::printf("[ measured ] relative position error: runs %.3g, plane triangles %.3g, affine interpolation %.3g\n",
              worst_run, worst_plane, worst_affine);
  EXPECT_LT(worst_run, 5e-5) << "run positions against the ray cast (relative)";
  EXPECT_LT(worst_plane, 5e-5) << "plane triangle positions against the ray cast (relative)";
  EXPECT_GT(worst_affine, 100 * worst_run) << "the test cannot tell perspective correction from none";
}

// An orthographic camera (an affine host): clip w = 1, so every run's 1/w is exactly 1 with step 0, the
// positions are the view-space points straight below the pixel centres, and a point light shades the frame
// within the exact kernels' bound.
TEST(RasterPositions, OrthographicCameraHasUnitW) {
  const Mesh mesh = raster::make_torus(1024);
  const int w = 96, h = 80;
  raster::Camera cam;
  cam.view = glm::lookAt(glm::dvec3(0.5, 2.0, 2.5), glm::dvec3(0.0), glm::dvec3(0, 1, 0));
  cam.projection = glm::ortho(-1.6, 1.6, -1.6 * h / w, 1.6 * h / w, 0.5, 6.0);
  const raster::Scene scene = raster::make_scene(mesh, cam);
  const raster::Frame f = raster::rasterize(scene, w, h);
  ASSERT_GT(f.visible_pixels(), std::uint64_t(w * h / 5));
  double worst = 0.0;
  for (const raster::SpanRecord& r : f.visible) {
    ASSERT_EQ(r.p0[3], 1.0f);
    ASSERT_EQ(r.dp[3], 0.0f);
    for (int i = 0; i < r.count; ++i) {
      const glm::dvec3 q = position_of(r, i);
      const double x = (r.x0 + i + 0.5) / w * 2.0 - 1.0, y = 1.0 - (r.y + 0.5) / h * 2.0;
      worst = std::max({worst, std::abs(x / cam.projection[0][0] - (q.x + cam.projection[3][0] / cam.projection[0][0])),
                        std::abs(y / cam.projection[1][1] - (q.y + cam.projection[3][1] / cam.projection[1][1]))});
    }
  }
  EXPECT_LT(worst, 1e-5);
  for (const spanshade::Triangle& t : f.plane_triangles) {
    for (int v = 0; v < 3; ++v) ASSERT_EQ(t.position[v][3], 1.0f);
  }

  ShadingSetup setup = cli::material_setup(true);
  setup.light_count = 1;
  setup.lights[0].kind = LightKind::point;
  const float light[3] = {0.3f, 0.6f, -1.0f};  // view space: above the torus, in front of its centre
  for (int k = 0; k < 3; ++k) setup.lights[0].position[k] = light[k];
  setup.viewer.kind = ViewerKind::local;  // the eye at the view-space origin
  Shader shader;
  ASSERT_EQ(prepare(setup, &shader), Status::ok);
  raster::FrameContext ctx;
  raster::RenderOptions o;
  o.intensity = true;
  ctx.render(scene, w, h, shader, o);
  const raster::ErrorStats err = raster::error_stats(raster::error_lsb_triangles(f, ctx.intensity(), setup));
  EXPECT_EQ(err.pixels, f.visible_pixels());
  EXPECT_LT(err.max_lsb, 2 * (4e-6 + 4e-7 * 32) * 255.0);
}

// The scenes of the whole-frame test, in the mesh's normalized frame (as `--light`), moved to view space.
struct FrameScene {
  const char* name;
  std::vector<const char*> lights;
  bool local;
};
const FrameScene kFrameScenes[] = {
    {"point, local viewer", {"point:0.4,2.0,0.6"}, true},
    {"point, infinite viewer", {"point:-1.2,1.5,1.0"}, false},
    {"point+point+spot, local viewer", {"point:0.4,2.0,0.6", "point:-1.6,1.4,0.4", "spot:0,2.4,0:0,-1,0:35:8"}, true},
    {"close point + dir, local viewer", {"point:0.2,1.15,0.3", "dir:0.3,1,0.5"}, true},
};

ShadingSetup frame_setup(const FrameScene& fs, const Mesh& mesh, const raster::Scene& scene, bool specular) {
  cli::SceneSpec spec;
  std::string error;
  std::vector<std::string> texts(fs.lights.begin(), fs.lights.end());
  const std::string viewer = fs.local ? "local" : "infinite";
  EXPECT_TRUE(cli::parse_scene(texts, &viewer, &spec, &error)) << error;
  ShadingSetup setup = cli::material_setup(specular);
  glm::dvec3 centre;
  double radius = 1.0;
  cli::mesh_frame(mesh.positions, &centre, &radius);
  cli::apply_scene(spec, scene.camera.view, centre, radius, &setup);
  return setup;
}

// Every positional method, every ISA this CPU runs, diffuse and specular n = 32, four scenes, two meshes and
// views: each visible pixel of the whole frame within the method's bound of float64 Phong (exact, exact-ieee,
// exact-naive: float32 rounding of the inputs, doubled for the triangle planes' rounding; adaptive: its
// tolerance), through shade_triangle() (the frame context) and shade_spans() (shade_frame); exact-ieee's frames
// bit-identical on every ISA (n = 32 is an integer exponent). floor has no
// bound; its frame must still cover the same pixels. (Quick mode: view 0 and the default ISA only.)
TEST(RasterPositional, WholeFramesWithinEachMethodsBound) {
  const Mesh meshes[] = {raster::load_mesh(std::string(SPANSHADE_SOURCE_DIR) + "/meshes/teapot.obj"),
                         raster::make_torus(1024)};
  const Method methods[] = {Method::exact_naive, Method::exact, Method::exact_ieee, Method::adaptive, Method::floor};
  const int w = 150, h = 120;
  Tally tally;
  for (const Mesh& mesh : meshes) {
    for (int view : quick_mode() ? std::vector<int>{0} : std::vector<int>{0, 3}) {
      const raster::Scene scene = raster::make_scene(mesh, raster::View{view}, w, h);
      const raster::Frame frame = raster::rasterize(scene, w, h);
      for (const FrameScene& fs : kFrameScenes) {
        for (bool specular : {false, true}) {
          // exact-ieee's frames, from the first ISA: every other ISA must give the same bits (spanshade.h).
          std::vector<float> ieee_frame, ieee_spans;
          for (Isa isa : kAllIsas) {
            if (!isa_supported(isa) || (quick_mode() && isa != default_isa())) continue;
            for (Method m : methods) {
              for (float tol : m == Method::adaptive ? std::vector<float>{0.25f, 1.0f} : std::vector<float>{0.5f}) {
                ShadingSetup setup = frame_setup(fs, mesh, scene, specular);
                setup.method = m;
                setup.isa = isa;
                setup.tolerance_lsb = tol;
                Shader shader;
                ASSERT_EQ(prepare(setup, &shader), Status::ok);
                const std::string label = mesh.name + " view " + std::to_string(view) + ", " + fs.name + ", " +
                                          (specular ? "specular" : "diffuse") + ", " + method_name(m) + "@" +
                                          std::to_string(tol) + "/" + isa_name(isa);
                raster::FrameContext ctx;
                raster::RenderOptions o;
                o.intensity = true;
                const raster::FrameStats& st = ctx.render(scene, w, h, shader, o);
                ASSERT_EQ(st.covered_pixels, frame.visible_pixels()) << label;
                if (m == Method::floor) continue;
                const double n = specular ? double(setup.material.exponent) : 0.0;
                const double bound = m == Method::adaptive ? tol : 2 * (4e-6 + 4e-7 * n) * 255.0;
                const raster::ErrorStats tri =
                    raster::error_stats(raster::error_lsb_triangles(frame, ctx.intensity(), setup));
                EXPECT_EQ(tri.pixels, frame.visible_pixels()) << label;
                EXPECT_LE(tri.max_lsb, bound) << label << ", shade_triangle()";
                const raster::ShadedFrame spans = raster::shade_frame(frame, shader);
                const raster::ErrorStats run = raster::error_stats(raster::error_lsb(frame, spans, setup));
                EXPECT_LE(run.max_lsb, bound) << label << ", shade_spans()";
                tally.add(std::string(method_name(m)) + "@" + std::to_string(tol) + ", " + fs.name,
                          std::max(tri.max_lsb, run.max_lsb) / 255.0, bound / 255.0);
                if (m == Method::exact_ieee) {
                  const std::vector<float> frame_px(ctx.intensity(), ctx.intensity() + w * h);
                  if (ieee_frame.empty()) {
                    ieee_frame = frame_px;
                    ieee_spans = spans.intensity;
                  } else {
                    EXPECT_TRUE(same_bits(frame_px, ieee_frame)) << label << ": not the first ISA's bits (frame)";
                    EXPECT_TRUE(same_bits(spans.intensity, ieee_spans))
                        << label << ": not the first ISA's bits (spans)";
                  }
                }
              }
            }
          }
        }
      }
    }
  }
  tally.print(Isa::best);
}

// The positional frame is really lit from the light's position: a point light 10^4 radii away along D, seen
// with an infinite viewer, shades the frame as the directional light D does (to within the angle the object
// subtends from there, ~1e-4), while a point light near the object does not.
TEST(RasterPositional, FarPointLightIsTheDirectionalLight) {
  const Mesh mesh = raster::make_torus(1024);
  const int w = 120, h = 100;
  const raster::Scene scene = raster::make_scene(mesh, raster::View{1}, w, h);
  const auto render = [&](const FrameScene& fs) {
    ShadingSetup setup = frame_setup(fs, mesh, scene, true);
    setup.method = Method::exact;
    Shader shader;
    EXPECT_EQ(prepare(setup, &shader), Status::ok);
    raster::FrameContext ctx;
    raster::RenderOptions o;
    o.intensity = true;
    ctx.render(scene, w, h, shader, o);
    return std::vector<float>(ctx.intensity(), ctx.intensity() + w * h);
  };
  const std::vector<float> dir = render({"dir", {"dir:0.3,1,0.5"}, false});
  const std::vector<float> far = render({"far", {"point:3000,10000,5000"}, false});
  const std::vector<float> near = render({"near", {"point:0.3,1.0,0.5"}, false});
  double far_gap = 0.0, near_gap = 0.0;
  for (std::size_t i = 0; i < dir.size(); ++i) {
    if (dir[i] < 0.0f) continue;
    far_gap = std::max(far_gap, double(std::abs(far[i] - dir[i])));
    near_gap = std::max(near_gap, double(std::abs(near[i] - dir[i])));
  }
  EXPECT_LT(far_gap, 2e-3);
  EXPECT_GT(near_gap, 0.05);
}

}  // namespace
}  // namespace spanshade::test
