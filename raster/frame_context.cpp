#include <spanshade_raster/error.hpp>
#include <spanshade_raster/frame_context.hpp>
#include <spanshade_raster/rasterizer.hpp>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <string>

#include "capture_pass.hpp"
#include "depth_pass.hpp"
#include "triangle_setup.hpp"
#include "worker_pool.hpp"

namespace spanshade::raster {

using detail::PreparedTriangle;

Scene make_scene(const Mesh& mesh, const Camera& camera) {
  Scene s;
  s.mesh = &mesh;
  s.camera = camera;
  s.cull_back_faces = detail::mesh_is_closed(mesh);
  return s;
}

Scene make_scene(const Mesh& mesh, View view, int width, int height) {
  check_image_size(width, height);
  return make_scene(mesh, fit_camera(mesh, view, width, height));
}

const char* shading_pass_name(ShadingPass p) { return p == ShadingPass::forward ? "forward" : "visible"; }

namespace {

// Rows per band: the unit threads take. A band's depth and triangle ids live in its thread's own scratch
// (at 1024 px wide, 32 rows of both are 256 KB, kept in L2), never in frame-sized buffers; only the colour
// (and the optional intensity) is written to the frame.
constexpr int kBandRows = 32;
// Depth buffer clear value: bytes 0x7f (3.39e38, beyond every depth in [0, 1]), so a clear is a memset.
constexpr unsigned char kFarDepthByte = 0x7f;

// One row span of a triangle in the band, found once by the depth pass and reused by the shading pass.
struct RowSpan {
  std::int32_t y, x0, x1;
};
constexpr int kMaxThreads = 64;

// What one thread accumulates over the bands it takes (padded: threads write these concurrently).
struct alignas(64) ThreadState {
  std::vector<float> depth;                   // kBandRows x width
  std::vector<std::uint32_t> ids;             // kBandRows x width
  std::vector<RowSpan> rows;                  // the band's row spans, triangle after triangle
  std::vector<std::uint32_t> row_begin;       // triangle k of the band has rows[row_begin[k], row_begin[k+1])
  std::vector<TriangleSpan> spans;            // one triangle's runs in one band, handed to shade_triangle()
  std::vector<SpanRecord> captured, visible;  // capture only
  FrameStats stats;
  Status status = Status::ok;
};

}  // namespace

struct FrameContext::Impl {
  explicit Impl(int threads, const std::vector<int>& cpus) : pool(threads, cpus), state(threads) {}

  detail::WorkerPool pool;
  std::vector<ThreadState> state;
  detail::TriangleSetup setup;
  std::vector<PreparedTriangle> prepared;
  std::vector<unsigned char> live;        // per triangle: set up and drawn
  std::vector<std::uint32_t> band_begin;  // band b's triangles are band_list[band_begin[b], band_begin[b+1])
  std::vector<std::uint32_t> band_list;
  std::vector<std::uint32_t> rgba;
  std::vector<float> intensity;
  bool has_intensity = false;
  int width = 0, height = 0, bands = 0;
  FrameStats stats;
  const detail::DepthOps* ops = nullptr;

  void resize(int w, int h, bool want_intensity) {
    width = w;
    height = h;
    bands = (h + kBandRows - 1) / kBandRows;
    const std::size_t pixels = static_cast<std::size_t>(w) * static_cast<std::size_t>(h);
    rgba.resize(pixels);
    for (ThreadState& ts : state) {
      ts.depth.resize(static_cast<std::size_t>(kBandRows) * static_cast<std::size_t>(w));
      ts.ids.resize(ts.depth.size());
    }
    if (want_intensity) intensity.resize(pixels);
    has_intensity = want_intensity;
  }

  // Vertex and triangle stages, then binning (in triangle order, so every band sees its triangles in
  // mesh order and depth ties always go to the earlier one).
  void prepare(const Scene& scene) {
    const Mesh& mesh = *scene.mesh;
    if (mesh.normals.size() != mesh.positions.size()) fail(mesh.name, "the mesh has no normal per vertex");
    setup.begin_frame(mesh, scene.camera, width, height, scene.cull_back_faces);
    const std::size_t tris = mesh.triangles.size();
    prepared.resize(tris);
    live.resize(tris);
    const int chunks = pool.threads();
    auto transform = [&](int c, int) {
      const std::size_t n = setup.vertex_count();
      setup.transform(n * c / chunks, n * (c + 1) / chunks);
    };
    pool.run(chunks, transform);
    auto triangles = [&](int c, int) {
      for (std::size_t t = tris * c / chunks; t < tris * (c + 1) / chunks; ++t) {
        live[t] = setup.setup(static_cast<std::uint32_t>(t), &prepared[t]) ? 1 : 0;
      }
    };
    pool.run(chunks, triangles);

    band_begin.assign(static_cast<std::size_t>(bands) + 1, 0);
    stats = FrameStats{};
    for (std::size_t t = 0; t < tris; ++t) {
      if (!live[t]) continue;
      ++stats.triangles_drawn;
      for (int b = prepared[t].y0 / kBandRows; b <= (prepared[t].y1 - 1) / kBandRows; ++b) ++band_begin[b + 1];
    }
    stats.triangles_culled = static_cast<std::uint32_t>(tris) - stats.triangles_drawn;
    for (int b = 0; b < bands; ++b) band_begin[b + 1] += band_begin[b];
    band_list.resize(band_begin[bands]);
    std::vector<std::uint32_t>& fill = scratch;
    fill.assign(band_begin.begin(), band_begin.end() - 1);
    for (std::size_t t = 0; t < tris; ++t) {
      if (!live[t]) continue;
      for (int b = prepared[t].y0 / kBandRows; b <= (prepared[t].y1 - 1) / kBandRows; ++b) {
        band_list[fill[b]++] = static_cast<std::uint32_t>(t);
      }
    }
  }
  std::vector<std::uint32_t> scratch;

  std::size_t at(int x, int y) const { return static_cast<std::size_t>(y) * static_cast<std::size_t>(width) + x; }

  void clear_band(int r0, int r1, bool colour, ThreadState& ts) {
    const std::size_t n = static_cast<std::size_t>(r1 - r0) * static_cast<std::size_t>(width);
    std::memset(ts.depth.data(), kFarDepthByte, n * sizeof(float));
    std::memset(ts.ids.data(), 0xff, n * sizeof(std::uint32_t));  // kNoTriangle
    static_assert(detail::kNoTriangle == 0xffffffffu, "the id clear is a memset");
    if (colour) ops->fill32(rgba.data() + at(0, r0), n, kBackground);
    if (colour && has_intensity) std::fill_n(intensity.data() + at(0, r0), n, kNoPixel);
  }

  // Band-local depth and id rows.
  static float* depth_row(ThreadState& ts, int y, int r0, int w) {
    return ts.depth.data() + static_cast<std::size_t>(y - r0) * static_cast<std::size_t>(w);
  }
  static std::uint32_t* id_row(ThreadState& ts, int y, int r0, int w) {
    return ts.ids.data() + static_cast<std::size_t>(y - r0) * static_cast<std::size_t>(w);
  }

  // Depth and ids of every triangle of band b over rows [r0, r1); records the row spans in ts.rows.
  void depth_pass(int b, int r0, int r1, ThreadState& ts) {
    ts.rows.clear();
    ts.row_begin.clear();
    for (std::uint32_t k = band_begin[b]; k < band_begin[b + 1]; ++k) {
      const PreparedTriangle& t = prepared[band_list[k]];
      ts.row_begin.push_back(static_cast<std::uint32_t>(ts.rows.size()));
      for (int y = std::max(t.y0, r0), ye = std::min(t.y1, r1); y < ye; ++y) {
        int x0, x1;
        if (!detail::row_span(t, y, width, &x0, &x1)) continue;
        float z0, dz;
        detail::row_depth(t, y, x0, &z0, &dz);
        ops->depth_id(depth_row(ts, y, r0, width) + x0, id_row(ts, y, r0, width) + x0, x1 - x0, z0, dz, t.index);
        ts.stats.rasterized_pixels += static_cast<std::uint64_t>(x1 - x0);
        ts.rows.push_back({y, x0, x1});
      }
    }
    ts.row_begin.push_back(static_cast<std::uint32_t>(ts.rows.size()));
  }

  // Calls emit(y, x, count) for the runs of triangle t's span on row y that `test` (a 64-pixel mask
  // function of the chunk's first pixel) selects.
  template <class Test, class Emit>
  static void runs(int y, int x0, int x1, Test&& test, Emit&& emit) {
    detail::RunBuilder runs;
    for (int x = x0; x < x1; x += 64) {
      const int n = std::min(64, x1 - x);
      runs.add(test(x, n), x, [&](int rx, int rn) { emit(y, rx, rn); });
    }
    runs.finish([&](int rx, int rn) { emit(y, rx, rn); });
  }

  void push_span(ThreadState& ts, int y, int x, int n) {
    TriangleSpan s;
    s.x = x;
    s.y = y;
    s.count = n;
    s.rgba = rgba.data() + at(x, y);
    s.intensity = has_intensity ? intensity.data() + at(x, y) : nullptr;
    ts.spans.push_back(s);
  }

  // Shades the triangle's collected runs; returns their pixel count.
  std::uint64_t shade(const Shader& shader, const PreparedTriangle& t, ThreadState& ts) {
    if (ts.spans.empty()) return 0;
    std::uint64_t px = 0;
    for (const TriangleSpan& s : ts.spans) px += static_cast<std::uint64_t>(s.count);
    ts.stats.shaded_pixels += px;
    const Status st = shade_triangle(shader, t.shading, ts.spans.data(), static_cast<std::int32_t>(ts.spans.size()));
    if (st != Status::ok && ts.status == Status::ok) ts.status = st;
    ts.spans.clear();
    return px;
  }

  void band_visible(int b, const Shader& shader, ThreadState& ts) {
    const int r0 = b * kBandRows, r1 = std::min(height, r0 + kBandRows);
    clear_band(r0, r1, true, ts);
    depth_pass(b, r0, r1, ts);
    for (std::uint32_t k = band_begin[b]; k < band_begin[b + 1]; ++k) {
      const PreparedTriangle& t = prepared[band_list[k]];
      const std::uint32_t kk = k - band_begin[b];
      for (std::uint32_t i = ts.row_begin[kk]; i < ts.row_begin[kk + 1]; ++i) {
        const RowSpan rs = ts.rows[i];
        const std::uint32_t* row = id_row(ts, rs.y, r0, width);
        runs(
            rs.y, rs.x0, rs.x1, [&](int x, int n) { return ops->match64(row + x, n, t.index); },
            [&](int ry, int rx, int rn) { push_span(ts, ry, rx, rn); });
      }
      ts.stats.covered_pixels += shade(shader, t, ts);  // visible runs: each covered pixel once
    }
  }

  void band_forward(int b, const Shader& shader, ThreadState& ts) {
    const int r0 = b * kBandRows, r1 = std::min(height, r0 + kBandRows);
    clear_band(r0, r1, true, ts);
    for (std::uint32_t k = band_begin[b]; k < band_begin[b + 1]; ++k) {
      const PreparedTriangle& t = prepared[band_list[k]];
      for (int y = std::max(t.y0, r0), ye = std::min(t.y1, r1); y < ye; ++y) {
        int x0, x1;
        if (!detail::row_span(t, y, width, &x0, &x1)) continue;
        float z0, dz;
        detail::row_depth(t, y, x0, &z0, &dz);
        float* row = depth_row(ts, y, r0, width);
        ts.stats.rasterized_pixels += static_cast<std::uint64_t>(x1 - x0);
        runs(
            y, x0, x1, [&](int x, int n) { return ops->depth_test64(row + x, n, x - x0, z0, dz); },
            [&](int ry, int rx, int rn) { push_span(ts, ry, rx, rn); });
      }
      shade(shader, t, ts);
    }
    const float* d = ts.depth.data();
    std::uint64_t covered = 0;
    for (std::size_t i = 0, n = at(0, r1) - at(0, r0); i < n; ++i) covered += d[i] < 1e38f;  // below the clear value
    ts.stats.covered_pixels += covered;
  }

  // The spans and visible runs of band b as SpanRecords (row order, then triangle order, then x).
  void band_capture(int b, ThreadState& ts, std::vector<SpanRecord>* spans, std::vector<SpanRecord>* visible) {
    const int r0 = b * kBandRows, r1 = std::min(height, r0 + kBandRows);
    clear_band(r0, r1, false, ts);
    depth_pass(b, r0, r1, ts);
    auto record = [&](const PreparedTriangle& t, int y, int x, int n) {
      // The normal and position fields of the kernel's triangle, in double, at the first pixel centre, and
      // their x steps.
      const Triangle& tri = t.shading;
      const double ex1 = double(tri.x[1]) - tri.x[0], ey1 = double(tri.y[1]) - tri.y[0];
      const double ex2 = double(tri.x[2]) - tri.x[0], ey2 = double(tri.y[2]) - tri.y[0];
      const double det = ex1 * ey2 - ex2 * ey1;
      const double cx = x + 0.5 - tri.x[0], cy = y + 0.5 - tri.y[0];
      const auto plane = [&](double v0, double v1, double v2, float* at, float* step) {
        const double d1 = v1 - v0, d2 = v2 - v0;
        const double gx = (d1 * ey2 - d2 * ey1) / det, gy = (d2 * ex1 - d1 * ex2) / det;
        *at = static_cast<float>(v0 + cx * gx + cy * gy);
        *step = static_cast<float>(gx);
      };
      SpanRecord r;
      r.y = y;
      r.x0 = x;
      r.count = n;
      r.triangle = t.index;
      for (int c = 0; c < 3; ++c) plane(tri.normal[0][c], tri.normal[1][c], tri.normal[2][c], &r.n0[c], &r.dn[c]);
      for (int c = 0; c < 4; ++c) {
        plane(tri.position[0][c], tri.position[1][c], tri.position[2][c], &r.p0[c], &r.dp[c]);
      }
      return r;
    };
    for (std::uint32_t k = band_begin[b]; k < band_begin[b + 1]; ++k) {
      const PreparedTriangle& t = prepared[band_list[k]];
      const std::uint32_t kk = k - band_begin[b];
      for (std::uint32_t i = ts.row_begin[kk]; i < ts.row_begin[kk + 1]; ++i) {
        const RowSpan rs = ts.rows[i];
        spans->push_back(record(t, rs.y, rs.x0, rs.x1 - rs.x0));
        const std::uint32_t* row = id_row(ts, rs.y, r0, width);
        runs(
            rs.y, rs.x0, rs.x1, [&](int x, int n) { return ops->match64(row + x, n, t.index); },
            [&](int ry, int rx, int rn) { visible->push_back(record(t, ry, rx, rn)); });
      }
    }
    auto by_row = [](const SpanRecord& a, const SpanRecord& c) { return a.y < c.y; };
    std::stable_sort(spans->begin(), spans->end(), by_row);
    std::stable_sort(visible->begin(), visible->end(), by_row);
  }

  void gather_stats() {
    for (ThreadState& ts : state) {
      stats.covered_pixels += ts.stats.covered_pixels;
      stats.rasterized_pixels += ts.stats.rasterized_pixels;
      stats.shaded_pixels += ts.stats.shaded_pixels;
      ts.stats = FrameStats{};
    }
  }
};

FrameContext::FrameContext(int threads, const std::vector<int>& cpus) {
  if (threads < 1 || threads > kMaxThreads) {
    fail("threads " + std::to_string(threads), "expected 1.." + std::to_string(kMaxThreads));
  }
  impl_ = std::make_unique<Impl>(threads, cpus);
}

FrameContext::~FrameContext() = default;

const FrameStats& FrameContext::render(const Scene& scene, int width, int height, const Shader& shader,
                                       const RenderOptions& options) {
  check_image_size(width, height);
  if (scene.mesh == nullptr) fail("render", "the scene has no mesh");
  if (!shader_prepared(shader)) fail("render", status_message(Status::bad_shader));
  Impl& m = *impl_;
  m.resize(width, height, options.intensity);
  m.ops = &detail::depth_ops(shader_isa(shader));
  m.prepare(scene);
  for (ThreadState& ts : m.state) ts.status = Status::ok;
  auto band = [&](int b, int thread) {
    ThreadState& ts = m.state[static_cast<std::size_t>(thread)];
    if (options.pass == ShadingPass::forward) {
      m.band_forward(b, shader, ts);
    } else {
      m.band_visible(b, shader, ts);
    }
  };
  m.pool.run(m.bands, band);
  m.gather_stats();
  for (const ThreadState& ts : m.state) {
    if (ts.status != Status::ok) fail("shade_triangle", status_message(ts.status));
  }
  return m.stats;
}

int FrameContext::threads() const { return impl_->pool.threads(); }
int FrameContext::width() const { return impl_->width; }
int FrameContext::height() const { return impl_->height; }
const std::uint32_t* FrameContext::rgba() const { return impl_->rgba.data(); }
const float* FrameContext::intensity() const { return impl_->has_intensity ? impl_->intensity.data() : nullptr; }
const FrameStats& FrameContext::stats() const { return impl_->stats; }

Image FrameContext::image() const {
  Image img;
  img.width = impl_->width;
  img.height = impl_->height;
  img.rgba = impl_->rgba;
  return img;
}

namespace detail {

Frame capture(const Scene& scene, int width, int height, int threads) {
  check_image_size(width, height);
  FrameContext::Impl m(std::max(1, std::min(threads, kMaxThreads)), {});
  m.resize(width, height, false);
  m.ops = &depth_ops(default_isa());
  m.prepare(scene);
  std::vector<std::vector<SpanRecord>> spans(static_cast<std::size_t>(m.bands)), visible(spans.size());
  auto band = [&](int b, int thread) {
    m.band_capture(b, m.state[static_cast<std::size_t>(thread)], &spans[static_cast<std::size_t>(b)],
                   &visible[static_cast<std::size_t>(b)]);
  };
  m.pool.run(m.bands, band);

  const Mesh& mesh = *scene.mesh;
  Frame f;
  f.width = width;
  f.height = height;
  f.triangle_count = static_cast<std::uint32_t>(mesh.triangles.size());
  f.triangle_normals.resize(mesh.triangles.size());
  f.plane_triangles.resize(mesh.triangles.size());
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
    if (!m.live[t]) continue;
    for (int k = 0; k < 3; ++k) f.triangle_normals[t].n[k] = m.prepared[t].unit_normals[k];
    f.plane_triangles[t] = m.prepared[t].shading;
  }
  for (std::size_t b = 0; b < spans.size(); ++b) {
    f.spans.insert(f.spans.end(), spans[b].begin(), spans[b].end());
    f.visible.insert(f.visible.end(), visible[b].begin(), visible[b].end());
  }
  return f;
}

}  // namespace detail
}  // namespace spanshade::raster
