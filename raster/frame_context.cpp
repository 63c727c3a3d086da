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
// Meshes up to this many triangles are set up by every thread for itself (see Geometry); larger ones once,
// split across the threads.
constexpr std::size_t kPrivateSetupTriangles = 1u << 14;

// The frame's geometry: transformed vertices, set-up triangles, and which triangles each band of rows holds
// (in triangle order, so every band sees its triangles in mesh order and depth ties go to the earlier one).
// Small meshes get one Geometry per thread, each built by its own thread: a vertex transformed or a triangle
// set up on one core and read on another costs a cache-line transfer per line (a round trip between the two
// vCPUs measured 410 ns here), and with shared geometry those transfers made the setup slower on 2 threads
// than on one and cost the bands a tenth of their time (docs/EXPERIMENTS.md 21). Setting up 1500 triangles
// twice costs less. Large meshes share one Geometry, built in parallel chunks.
struct Geometry {
  detail::TriangleSetup setup;
  std::vector<PreparedTriangle> prepared;
  std::vector<unsigned char> live;        // per triangle: set up and drawn
  std::vector<std::uint32_t> band_begin;  // band b's triangles are band_list[band_begin[b], band_begin[b+1])
  std::vector<std::uint32_t> band_list;
  std::vector<std::uint32_t> fill;  // binning scratch
  std::uint32_t drawn = 0;
  std::uint64_t frame = 0;  // the render() this geometry was built for (0: none yet)

  void begin(const Scene& scene, int width, int height) {
    setup.begin_frame(*scene.mesh, scene.camera, width, height, scene.cull_back_faces);
    prepared.resize(scene.mesh->triangles.size());
    live.resize(scene.mesh->triangles.size());
  }
  void set_up(std::size_t first, std::size_t end) {
    for (std::size_t t = first; t < end; ++t) {
      live[t] = setup.setup(static_cast<std::uint32_t>(t), &prepared[t]) ? 1 : 0;
    }
  }
  void bin(int bands, int band_rows) {
    band_begin.assign(static_cast<std::size_t>(bands) + 1, 0);
    drawn = 0;
    for (std::size_t t = 0; t < prepared.size(); ++t) {
      if (!live[t]) continue;
      ++drawn;
      for (int b = prepared[t].y0 / band_rows; b <= (prepared[t].y1 - 1) / band_rows; ++b) ++band_begin[b + 1];
    }
    for (int b = 0; b < bands; ++b) band_begin[b + 1] += band_begin[b];
    if (band_list.size() < band_begin[bands]) band_list.resize(band_begin[bands]);  // never shrunk: see reserve()
    fill.assign(band_begin.begin(), band_begin.end() - 1);
    for (std::size_t t = 0; t < prepared.size(); ++t) {
      if (!live[t]) continue;
      for (int b = prepared[t].y0 / band_rows; b <= (prepared[t].y1 - 1) / band_rows; ++b) {
        band_list[fill[b]++] = static_cast<std::uint32_t>(t);
      }
    }
  }
  // Takes the frame (begin) and sizes and touches every buffer that build() fills, so that a thread building
  // its geometry for the first time in a later frame faults no page then. band_list holds at least two bands
  // per triangle; more (large triangles at large sizes) grows it once.
  void reserve(const Scene& scene, int width, int height, int bands) {
    begin(scene, width, height);
    band_begin.resize(static_cast<std::size_t>(bands) + 1);
    fill.resize(static_cast<std::size_t>(bands));
    band_list.resize(std::max(band_list.size(), 2 * prepared.size()));
  }
  // The rest of the frame's geometry, after reserve(), on the calling thread.
  void build(int bands, int band_rows) {
    setup.transform(0, setup.vertex_count());
    set_up(0, prepared.size());
    bin(bands, band_rows);
  }
};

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
  Geometry geometry;    // this thread's own (small meshes), or thread 0's shared by all
  bool failed = false;  // building its own geometry threw (out of memory): its bands were not drawn
};

}  // namespace

struct FrameContext::Impl {
  explicit Impl(int threads, const std::vector<int>& cpus) : pool(threads, cpus), state(threads) {}

  detail::WorkerPool pool;
  std::vector<ThreadState> state;
  std::uint64_t frames = 0;  // render() calls so far (Geometry::frame)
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

  static void check_mesh(const Scene& scene) {
    const Mesh& mesh = *scene.mesh;
    if (mesh.normals.size() != mesh.positions.size()) fail(mesh.name, "the mesh has no normal per vertex");
  }
  bool private_geometry(const Scene& scene) const {
    return pool.threads() > 1 && scene.mesh->triangles.size() <= kPrivateSetupTriangles;
  }

  // Thread 0's geometry, shared by all threads: vertex and triangle stages split across the threads, then
  // binning.
  const Geometry& prepare_shared(const Scene& scene) {
    check_mesh(scene);
    Geometry& g = state[0].geometry;
    g.begin(scene, width, height);
    const int chunks = pool.threads();
    auto transform = [&](int c, int) {
      const std::size_t n = g.setup.vertex_count();
      g.setup.transform(n * c / chunks, n * (c + 1) / chunks);
    };
    pool.run(chunks, transform);
    auto triangles = [&](int c, int) {
      const std::size_t n = g.prepared.size();
      g.set_up(n * c / chunks, n * (c + 1) / chunks);
    };
    pool.run(chunks, triangles);
    g.bin(bands, kBandRows);
    g.frame = frames;
    return g;
  }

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
  void depth_pass(const Geometry& g, int b, int r0, int r1, ThreadState& ts) {
    ts.rows.clear();
    ts.row_begin.clear();
    for (std::uint32_t k = g.band_begin[b]; k < g.band_begin[b + 1]; ++k) {
      const PreparedTriangle& t = g.prepared[g.band_list[k]];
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

  void band_visible(const Geometry& g, int b, const Shader& shader, ThreadState& ts) {
    const int r0 = b * kBandRows, r1 = std::min(height, r0 + kBandRows);
    clear_band(r0, r1, true, ts);
    depth_pass(g, b, r0, r1, ts);
    for (std::uint32_t k = g.band_begin[b]; k < g.band_begin[b + 1]; ++k) {
      const PreparedTriangle& t = g.prepared[g.band_list[k]];
      const std::uint32_t kk = k - g.band_begin[b];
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

  void band_forward(const Geometry& g, int b, const Shader& shader, ThreadState& ts) {
    const int r0 = b * kBandRows, r1 = std::min(height, r0 + kBandRows);
    clear_band(r0, r1, true, ts);
    for (std::uint32_t k = g.band_begin[b]; k < g.band_begin[b + 1]; ++k) {
      const PreparedTriangle& t = g.prepared[g.band_list[k]];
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
  void band_capture(const Geometry& g, int b, ThreadState& ts, std::vector<SpanRecord>* spans,
                    std::vector<SpanRecord>* visible) {
    const int r0 = b * kBandRows, r1 = std::min(height, r0 + kBandRows);
    clear_band(r0, r1, false, ts);
    depth_pass(g, b, r0, r1, ts);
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
    for (std::uint32_t k = g.band_begin[b]; k < g.band_begin[b + 1]; ++k) {
      const PreparedTriangle& t = g.prepared[g.band_list[k]];
      const std::uint32_t kk = k - g.band_begin[b];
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

  // The threads' pixel counts, and the triangle counts of a geometry built for this frame (every one gives
  // the same).
  void gather_stats(std::size_t triangles) {
    stats = FrameStats{};
    bool counted = false;
    for (ThreadState& ts : state) {
      stats.covered_pixels += ts.stats.covered_pixels;
      stats.rasterized_pixels += ts.stats.rasterized_pixels;
      stats.shaded_pixels += ts.stats.shaded_pixels;
      ts.stats = FrameStats{};
      if (!counted && ts.geometry.frame == frames) {
        stats.triangles_drawn = ts.geometry.drawn;
        counted = true;
      }
    }
    stats.triangles_culled = static_cast<std::uint32_t>(triangles) - stats.triangles_drawn;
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
  Impl::check_mesh(scene);
  ++m.frames;
  const bool own = m.private_geometry(scene);
  const Geometry* shared = own ? nullptr : &m.prepare_shared(scene);
  for (ThreadState& ts : m.state) {
    ts.status = Status::ok;
    ts.failed = false;
    if (own) ts.geometry.reserve(scene, width, height, m.bands);
  }
  // With private geometry a thread builds its own at its first band (so a worker that wakes late builds it
  // while the caller already shades).
  auto band = [&](int b, int thread) {
    ThreadState& ts = m.state[static_cast<std::size_t>(thread)];
    if (own && ts.geometry.frame != m.frames && !ts.failed) {
      try {
        ts.geometry.build(m.bands, kBandRows);
        ts.geometry.frame = m.frames;
      } catch (...) {  // std::bad_alloc: a pool task must not throw; render() reports it below
        ts.failed = true;
      }
    }
    if (ts.failed) return;
    const Geometry& g = own ? ts.geometry : *shared;
    if (options.pass == ShadingPass::forward) {
      m.band_forward(g, b, shader, ts);
    } else {
      m.band_visible(g, b, shader, ts);
    }
  };
  m.pool.run(m.bands, band);
  m.gather_stats(scene.mesh->triangles.size());
  for (const ThreadState& ts : m.state) {
    if (ts.failed) fail("render", "out of memory building a thread's triangles");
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
  const Geometry& g = m.prepare_shared(scene);
  std::vector<std::vector<SpanRecord>> spans(static_cast<std::size_t>(m.bands)), visible(spans.size());
  auto band = [&](int b, int thread) {
    m.band_capture(g, b, m.state[static_cast<std::size_t>(thread)], &spans[static_cast<std::size_t>(b)],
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
    if (!g.live[t]) continue;
    for (int k = 0; k < 3; ++k) f.triangle_normals[t].n[k] = g.prepared[t].unit_normals[k];
    f.plane_triangles[t] = g.prepared[t].shading;
  }
  for (std::size_t b = 0; b < spans.size(); ++b) {
    f.spans.insert(f.spans.end(), spans[b].begin(), spans[b].end());
    f.visible.insert(f.visible.end(), visible[b].begin(), visible[b].end());
  }
  return f;
}

}  // namespace detail
}  // namespace spanshade::raster
