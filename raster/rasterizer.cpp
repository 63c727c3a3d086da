#include <spanshade_raster/error.hpp>
#include <spanshade_raster/rasterizer.hpp>

#include <glm/geometric.hpp>
#include <glm/mat3x3.hpp>
#include <glm/vec4.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <thread>

namespace spanshade::raster {

double Frame::mean_span_length() const {
  return spans.empty() ? 0.0 : static_cast<double>(span_pixels()) / static_cast<double>(spans.size());
}
std::uint64_t Frame::span_pixels() const {
  std::uint64_t n = 0;
  for (const SpanRecord& s : spans) n += static_cast<std::uint64_t>(s.count);
  return n;
}
std::uint64_t Frame::visible_pixels() const {
  std::uint64_t n = 0;
  for (const SpanRecord& s : visible) n += static_cast<std::uint64_t>(s.count);
  return n;
}

void check_image_size(long long width, long long height) {
  const std::string what = "image size " + std::to_string(width) + "x" + std::to_string(height);
  if (width < 1 || height < 1) fail(what, "width and height must be at least 1");
  if (width > kMaxImageSide || height > kMaxImageSide || width * height > kMaxImagePixels) {
    fail(what, "too large (at most " + std::to_string(kMaxImageSide) + " per side and " +
                   std::to_string(kMaxImagePixels) + " pixels)");
  }
}

namespace {

// A polygon corner: clip-space position and view-space normal (for clipping), screen position once projected.
struct Corner {
  glm::dvec4 clip;
  glm::dvec3 normal;
  double sx = 0.0, sy = 0.0;
};

// An attribute a(x, y) = a_base + gx (x - xb) + gy (y - yb), affine in screen space.
struct Plane {
  double base = 0.0, gx = 0.0, gy = 0.0;
};

// Everything a row of a triangle needs.
struct TriangleSetup {
  std::uint32_t triangle = 0;
  int y0 = 0, y1 = 0;  // rows [y0, y1)
  int corners = 0;
  std::array<Corner, 8> poly;  // a triangle clipped by two planes has at most 5 corners
  double xb = 0.0, yb = 0.0;   // plane base point
  Plane n[3], z;
};

// A span plus its depth plane along the row, before the depth pass.
struct PendingSpan {
  SpanRecord span;
  double z0 = 0.0, dz = 0.0;
};

constexpr int kMaxCorners = 8;

// Clips the polygon against plane dot(p, {sx,sy,sz,sw}) >= 0 (Sutherland-Hodgman).
int clip_polygon(const std::array<Corner, kMaxCorners>& in, int n, const glm::dvec4& plane,
                 std::array<Corner, kMaxCorners>* out) {
  int m = 0;
  for (int i = 0; i < n; ++i) {
    const Corner& a = in[i];
    const Corner& b = in[(i + 1) % n];
    const double da = glm::dot(a.clip, plane), db = glm::dot(b.clip, plane);
    if (da >= 0.0) (*out)[m++] = a;
    if ((da >= 0.0) != (db >= 0.0) && m < kMaxCorners) {
      const double t = da / (da - db);
      Corner c;
      c.clip = a.clip + t * (b.clip - a.clip);
      c.normal = a.normal + t * (b.normal - a.normal);
      (*out)[m++] = c;
    }
  }
  return m;
}

// Plane through three screen points with values a0, a1, a2 (d = twice the signed screen area, non-zero).
Plane plane_through(const Corner& p0, const Corner& p1, const Corner& p2, double a0, double a1, double a2, double d) {
  Plane pl;
  pl.base = a0;
  pl.gx = ((a1 - a0) * (p2.sy - p0.sy) - (a2 - a0) * (p1.sy - p0.sy)) / d;
  pl.gy = ((a2 - a0) * (p1.sx - p0.sx) - (a1 - a0) * (p2.sx - p0.sx)) / d;
  return pl;
}

double twice_area(const Corner& a, const Corner& b, const Corner& c) {
  return (b.sx - a.sx) * (c.sy - a.sy) - (c.sx - a.sx) * (b.sy - a.sy);
}

class Rasterizer {
 public:
  Rasterizer(const Mesh& mesh, const Camera& camera, int width, int height)
      : mesh_(mesh), width_(width), height_(height) {
    const glm::dmat4 clip_from_world = camera.projection * camera.view;
    const glm::dmat3 rotation(camera.view);  // the model has no scale: the view's rotation maps normals
    clip_.reserve(mesh.positions.size());
    for (std::size_t v = 0; v < mesh.positions.size(); ++v) {
      clip_.push_back(clip_from_world * glm::dvec4(glm::dvec3(mesh.positions[v]), 1.0));
      eye_.push_back(glm::dvec3(camera.view * glm::dvec4(glm::dvec3(mesh.positions[v]), 1.0)));
      normal_.push_back(glm::normalize(rotation * glm::dvec3(mesh.normals[v])));
    }
  }

  // Projects a clip-space point to screen pixels (x right, y down, pixel centres at +0.5).
  void project(Corner* c) const {
    c->sx = (c->clip.x / c->clip.w * 0.5 + 0.5) * width_;
    c->sy = (0.5 - c->clip.y / c->clip.w * 0.5) * height_;
  }

  // Sets up triangle t; false if it covers nothing (outside the frustum, or zero screen area).
  bool setup(std::uint32_t t, TriangleSetup* s, TriangleNormals* shading_normals, spanshade::Triangle* plane_triangle) const {
    const glm::uvec3 tri = mesh_.triangles[t];
    std::array<Corner, kMaxCorners> poly{};
    for (int k = 0; k < 3; ++k) {
      poly[k].clip = clip_[tri[k]];
      poly[k].normal = normal_[tri[k]];
    }
    // Two-sided lighting: the face normal, oriented like the vertex normals, against the direction to the eye.
    glm::dvec3 face = glm::cross(eye_[tri[1]] - eye_[tri[0]], eye_[tri[2]] - eye_[tri[0]]);
    if (glm::dot(face, poly[0].normal + poly[1].normal + poly[2].normal) < 0.0) face = -face;
    const glm::dvec3 to_eye = -(eye_[tri[0]] + eye_[tri[1]] + eye_[tri[2]]);
    if (glm::dot(face, to_eye) < 0.0) {
      for (int k = 0; k < 3; ++k) poly[k].normal = -poly[k].normal;
    }
    for (int k = 0; k < 3; ++k) shading_normals->n[k] = glm::vec3(poly[k].normal);

    // Clip against near (z >= -w) and far (z <= w) in homogeneous space.
    int n = 3;
    const bool all_w_positive = poly[0].clip.w > 0.0 && poly[1].clip.w > 0.0 && poly[2].clip.w > 0.0;
    const Corner original[3] = {poly[0], poly[1], poly[2]};
    for (const glm::dvec4 plane : {glm::dvec4(0, 0, 1, 1), glm::dvec4(0, 0, -1, 1)}) {
      bool all_in = true;
      for (int k = 0; k < n; ++k) all_in = all_in && glm::dot(poly[k].clip, plane) >= 0.0;
      if (all_in) continue;
      std::array<Corner, kMaxCorners> clipped{};
      n = clip_polygon(poly, n, plane, &clipped);
      poly = clipped;
      if (n < 3) return false;
    }
    for (int k = 0; k < n; ++k) project(&poly[k]);

    // Attribute planes from the unclipped triangle whenever it projects (so attributes stay affine over
    // the whole triangle, clipped or not); else from the clipped polygon's largest fan triangle.
    Corner p0, p1, p2;
    if (all_w_positive) {
      p0 = original[0], p1 = original[1], p2 = original[2];
      project(&p0), project(&p1), project(&p2);
    } else {
      int best = 1;
      for (int k = 1; k + 1 < n; ++k) {
        if (std::abs(twice_area(poly[0], poly[k], poly[k + 1])) > std::abs(twice_area(poly[0], poly[best], poly[best + 1]))) best = k;
      }
      p0 = poly[0], p1 = poly[best], p2 = poly[best + 1];
    }
    const double d = twice_area(p0, p1, p2);
    if (d == 0.0 || !std::isfinite(d)) return false;
    const Corner* corners[3] = {&p0, &p1, &p2};
    for (int k = 0; k < 3; ++k) {
      plane_triangle->x[k] = static_cast<float>(corners[k]->sx);
      plane_triangle->y[k] = static_cast<float>(corners[k]->sy);
      for (int c = 0; c < 3; ++c) plane_triangle->normal[k][c] = static_cast<float>(corners[k]->normal[c]);
    }
    s->xb = p0.sx;
    s->yb = p0.sy;
    for (int c = 0; c < 3; ++c) s->n[c] = plane_through(p0, p1, p2, p0.normal[c], p1.normal[c], p2.normal[c], d);
    auto depth = [](const Corner& c) { return c.clip.z / c.clip.w * 0.5 + 0.5; };
    s->z = plane_through(p0, p1, p2, depth(p0), depth(p1), depth(p2), d);

    double ymin = poly[0].sy, ymax = poly[0].sy;
    for (int k = 1; k < n; ++k) ymin = std::min(ymin, poly[k].sy), ymax = std::max(ymax, poly[k].sy);
    s->y0 = static_cast<int>(std::max(0.0, std::ceil(ymin - 0.5)));
    s->y1 = static_cast<int>(std::min(static_cast<double>(height_), std::ceil(ymax - 0.5)));
    s->triangle = t;
    s->corners = n;
    s->poly = poly;
    return s->y1 > s->y0;
  }

  // The span of a set-up triangle on row y, if it covers any pixel there.
  bool row_span(const TriangleSetup& s, int y, PendingSpan* out) const {
    const double yc = y + 0.5;
    double xl = std::numeric_limits<double>::infinity(), xr = -xl;
    int crossings = 0;
    for (int k = 0; k < s.corners; ++k) {
      const Corner* a = &s.poly[k];
      const Corner* b = &s.poly[(k + 1) % s.corners];
      if (a->sy == b->sy) continue;  // horizontal edges bound rows, never cross them
      // Canonical order (top endpoint first, then left) so a shared edge gives both triangles the same x.
      if (b->sy < a->sy || (b->sy == a->sy && b->sx < a->sx)) std::swap(a, b);
      if (!(a->sy <= yc && yc < b->sy)) continue;  // top-inclusive, bottom-exclusive: the top-left rule in y
      const double x = a->sx + (yc - a->sy) * (b->sx - a->sx) / (b->sy - a->sy);
      xl = std::min(xl, x);
      xr = std::max(xr, x);
      ++crossings;
    }
    if (crossings < 2) return false;
    // Pixel centre x + 0.5 is inside iff xl <= x + 0.5 < xr: left edges in, right edges out.
    const double first = std::max(0.0, std::ceil(xl - 0.5));
    const double end = std::min(static_cast<double>(width_), std::ceil(xr - 0.5));
    if (!(end > first)) return false;
    const int x0 = static_cast<int>(first);
    const double xc = x0 + 0.5;
    SpanRecord& r = out->span;
    r.y = y;
    r.x0 = x0;
    r.count = static_cast<int>(end) - x0;
    r.triangle = s.triangle;
    for (int c = 0; c < 3; ++c) {
      r.n0[c] = static_cast<float>(s.n[c].base + s.n[c].gx * (xc - s.xb) + s.n[c].gy * (yc - s.yb));
      r.dn[c] = static_cast<float>(s.n[c].gx);  // per-pixel step: the normal is affine in screen x
    }
    out->z0 = s.z.base + s.z.gx * (xc - s.xb) + s.z.gy * (yc - s.yb);
    out->dz = s.z.gx;
    return true;
  }

  // Rows [row0, row1): spans in (row, triangle) order, then the depth pass and the visible runs.
  void band(const std::vector<TriangleSetup>& setups, int row0, int row1, std::vector<float>* depth,
            std::vector<std::int32_t>* owner, std::vector<SpanRecord>* spans, std::vector<SpanRecord>* visible) const {
    std::vector<PendingSpan> pending;
    for (const TriangleSetup& s : setups) {
      for (int y = std::max(s.y0, row0); y < std::min(s.y1, row1); ++y) {
        PendingSpan p;
        if (row_span(s, y, &p)) pending.push_back(p);
      }
    }
    std::stable_sort(pending.begin(), pending.end(),
                     [](const PendingSpan& a, const PendingSpan& b) { return a.span.y < b.span.y; });
    const auto w = static_cast<std::size_t>(width_);
    for (std::size_t i = 0; i < pending.size(); ++i) {
      const PendingSpan& p = pending[i];
      const std::size_t row = static_cast<std::size_t>(p.span.y) * w;
      for (int k = 0; k < p.span.count; ++k) {
        const std::size_t at = row + static_cast<std::size_t>(p.span.x0 + k);
        const auto z = static_cast<float>(p.z0 + k * p.dz);
        if (z < (*depth)[at]) {
          (*depth)[at] = z;
          (*owner)[at] = static_cast<std::int32_t>(i);
        }
      }
    }
    for (std::size_t i = 0; i < pending.size(); ++i) {
      const SpanRecord& s = pending[i].span;
      spans->push_back(s);
      const std::size_t row = static_cast<std::size_t>(s.y) * w;
      for (int k = 0; k < s.count;) {
        if ((*owner)[row + static_cast<std::size_t>(s.x0 + k)] != static_cast<std::int32_t>(i)) {
          ++k;
          continue;
        }
        int e = k;
        while (e < s.count && (*owner)[row + static_cast<std::size_t>(s.x0 + e)] == static_cast<std::int32_t>(i)) ++e;
        SpanRecord run = s;
        run.x0 = s.x0 + k;
        run.count = e - k;
        for (int c = 0; c < 3; ++c) run.n0[c] = static_cast<float>(double(s.n0[c]) + k * double(s.dn[c]));
        visible->push_back(run);
        k = e;
      }
    }
  }

 private:
  const Mesh& mesh_;
  int width_, height_;
  std::vector<glm::dvec4> clip_;
  std::vector<glm::dvec3> eye_, normal_;
};

}  // namespace

Frame rasterize(const Mesh& mesh, const Camera& camera, int width, int height, int threads) {
  check_image_size(width, height);
  if (mesh.normals.size() != mesh.positions.size()) fail(mesh.name, "the mesh has no normal per vertex");
  const Rasterizer r(mesh, camera, width, height);
  Frame frame;
  frame.width = width;
  frame.height = height;
  frame.triangle_count = static_cast<std::uint32_t>(mesh.triangles.size());
  frame.triangle_normals.resize(mesh.triangles.size());
  frame.plane_triangles.resize(mesh.triangles.size());
  std::vector<TriangleSetup> setups;
  setups.reserve(mesh.triangles.size());
  for (std::uint32_t t = 0; t < mesh.triangles.size(); ++t) {
    TriangleSetup s;
    if (r.setup(t, &s, &frame.triangle_normals[t], &frame.plane_triangles[t])) setups.push_back(s);
  }

  const std::size_t pixels = static_cast<std::size_t>(width) * static_cast<std::size_t>(height);
  std::vector<float> depth(pixels, std::numeric_limits<float>::infinity());
  std::vector<std::int32_t> owner(pixels, -1);
  const int n = std::max(1, std::min({threads, height, 64}));
  std::vector<std::vector<SpanRecord>> spans(n), visible(n);
  auto run_band = [&](int b) {
    r.band(setups, height * b / n, height * (b + 1) / n, &depth, &owner, &spans[b], &visible[b]);
  };
  std::vector<std::thread> pool;
  for (int b = 1; b < n; ++b) pool.emplace_back(run_band, b);
  run_band(0);
  for (std::thread& t : pool) t.join();
  for (int b = 0; b < n; ++b) {
    frame.spans.insert(frame.spans.end(), spans[b].begin(), spans[b].end());
    frame.visible.insert(frame.visible.end(), visible[b].begin(), visible[b].end());
  }
  return frame;
}

Frame capture_frame(const Mesh& mesh, View view, int width, int height, int threads) {
  check_image_size(width, height);
  return rasterize(mesh, fit_camera(mesh, view, width, height), width, height, threads);
}

}  // namespace spanshade::raster
