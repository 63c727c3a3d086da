// The vertex and triangle stages every pass of the rasterizer shares (internal to raster/): float transform
// of the mesh into clip space, back-face culling, clipping (near and far planes, and a guard band so that
// screen coordinates stay where float keeps sub-pixel precision), and per triangle the edges, depth plane and
// spanshade::Triangle its rows need. Every pass (the fast frame, the span capture) walks rows through
// row_span() on the same PreparedTriangle, so they cover exactly the same pixels.
#pragma once

#include <spanshade_raster/camera.hpp>
#include <spanshade_raster/mesh.hpp>

#include <glm/mat3x3.hpp>
#include <glm/mat4x4.hpp>
#include <glm/vec3.hpp>
#include <glm/vec4.hpp>
#include <spanshade/spanshade.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

namespace spanshade::raster::detail {

// A triangle clipped by the near and far planes and four guard-band planes has at most 3 + 6 corners.
inline constexpr int kMaxCorners = 9;

// One non-horizontal polygon edge in canonical order (top endpoint first, then left), so that two triangles
// sharing it compute the same crossing bits on every row: that is what makes the fill rule watertight.
struct ScreenEdge {
  float x_top, y_top, y_bottom, slope;  // crosses rows whose centre yc has y_top <= yc < y_bottom
};

struct PreparedTriangle {
  std::uint32_t index = 0;      // into Mesh::triangles
  std::int32_t y0 = 0, y1 = 0;  // rows [y0, y1) it may cover, inside the image
  std::int32_t edge_count = 0;
  ScreenEdge edges[kMaxCorners];
  // For a polygon of three corners, which edges cross a row, found once: the long edge (top to bottom
  // corner) always, with the upper short edge above y_split and the lower one from there on (the same
  // crossings the general loop over edges finds, computed by the same formula: the same bits).
  bool three_corners = false;
  std::int8_t long_edge = 0, upper_edge = 0, lower_edge = 0;
  float y_split = 0.0f;
  // Depth (NDC z / 2 + 1/2, affine in screen space) at pixel centre (px, py): z_base + z_dx (px - x_base) +
  // z_dy (py - y_base).
  float x_base = 0.0f, y_base = 0.0f, z_base = 0.0f, z_dx = 0.0f, z_dy = 0.0f;
  // What the kernel takes: screen positions of three points of the triangle's plane (the triangle itself, or
  // the clipped polygon's largest fan triangle), their normals divided by clip w, which the kernel's affine
  // interpolation and normalization turn into the perspective-correct unit normal, and their view-space
  // positions in homogeneous form (X/w, Y/w, Z/w, 1/w): affine in screen space, so that the kernel's
  // light * (1/w) - (X/w, Y/w, Z/w) has the direction of the perspective-correct L (and the same for V).
  spanshade::Triangle shading;
  glm::vec3 unit_normals[3];  // the view-space unit normals of the mesh triangle (after the two-sided flip)
};

// ceil(v) for |v| < 2^24 (the guard band keeps screen coordinates far inside), clamped to +-2^24 beyond.
// Cheaper than std::ceil without SSE4.1's roundss (the library's baseline is SSE2).
inline int ceil_clamped(float v) {
  const float c = v < -16777216.0f ? -16777216.0f : (v > 16777216.0f ? 16777216.0f : v);
  const int i = static_cast<int>(c);  // truncates towards zero
  return i + (static_cast<float>(i) < c ? 1 : 0);
}

// Where a span of a triangle lies on row y: pixels [*x0, *x1) (false if none). Pixel centres exactly on a
// left edge are inside, on a right edge outside; rows use top-inclusive, bottom-exclusive edges: the top-left
// fill rule, so triangles sharing an edge cover each pixel along it exactly once.
inline bool row_span(const PreparedTriangle& t, int y, int width, int* x0, int* x1) {
  const float yc = static_cast<float>(y) + 0.5f;
  float xl = INFINITY, xr = -INFINITY;
  if (t.three_corners) {  // rows [y0, y1) all lie within the long edge's rows
    const ScreenEdge& l = t.edges[t.long_edge];
    const ScreenEdge& e = t.edges[yc < t.y_split ? t.upper_edge : t.lower_edge];
    const float xa = l.x_top + (yc - l.y_top) * l.slope, xb = e.x_top + (yc - e.y_top) * e.slope;
    xl = xa < xb ? xa : xb;
    xr = xa < xb ? xb : xa;
    if (!(xl <= xr)) return false;  // NaN
    *x0 = std::max(ceil_clamped(xl - 0.5f), 0);
    *x1 = std::min(ceil_clamped(xr - 0.5f), width);
    return *x1 > *x0;
  }
  int crossings = 0;
  for (int k = 0; k < t.edge_count; ++k) {
    const ScreenEdge& e = t.edges[k];
    if (!(e.y_top <= yc && yc < e.y_bottom)) continue;
    const float x = e.x_top + (yc - e.y_top) * e.slope;
    xl = x < xl ? x : xl;
    xr = x > xr ? x : xr;
    ++crossings;
  }
  if (crossings < 2 || !(xl <= xr)) return false;  // (also false for NaN)
  *x0 = std::max(ceil_clamped(xl - 0.5f), 0);
  *x1 = std::min(ceil_clamped(xr - 0.5f), width);
  return *x1 > *x0;
}

// Depth of pixel x0 of row y and its step per pixel: pixel x0 + i has depth z0 + float(i) * dz (a multiply
// and an add, never fused, so that every ISA's depth pass makes the same decisions).
inline void row_depth(const PreparedTriangle& t, int y, int x0, float* z0, float* dz) {
  const float yc = static_cast<float>(y) + 0.5f, xc = static_cast<float>(x0) + 0.5f;
  *z0 = t.z_base + t.z_dx * (xc - t.x_base) + t.z_dy * (yc - t.y_base);
  *dz = t.z_dx;
}

// Per-frame vertex data and the triangle stage. Buffers are kept between frames (no allocation once a mesh
// of the same size has been drawn).
class TriangleSetup {
 public:
  // Takes the frame's mesh, camera and image size and sizes the vertex buffer. cull_back_faces drops
  // triangles facing away from the viewer (for closed meshes, whose back faces are always hidden); otherwise
  // they are drawn with flipped normals (two-sided lighting, e.g. the inside of an open teapot).
  void begin_frame(const Mesh& mesh, const Camera& camera, int width, int height, bool cull_back_faces);
  // Transforms vertices [first, end) (threads may transform disjoint ranges).
  void transform(std::size_t first, std::size_t end);
  std::size_t vertex_count() const { return vertices_.size(); }

  // Sets up triangle t once every vertex is transformed; false if it is culled or covers no row (outside
  // the frustum, zero screen area).
  bool setup(std::uint32_t t, PreparedTriangle* out) const;

 private:
  struct Vertex {
    glm::vec4 clip;
    glm::vec3 view;         // view-space position
    glm::vec3 normal;       // view-space unit normal
    float sx, sy;           // screen position (valid when outcode == 0)
    std::uint32_t outcode;  // bit per plane: near, far, guard band -x +x -y +y, viewport -x +x -y +y
  };
  struct Corner {
    glm::vec4 clip;
    glm::vec3 view, normal;
    float sx = 0.0f, sy = 0.0f;
  };
  void project(Corner* c) const;
  int clip_polygon(Corner* poly, int n, std::uint32_t planes) const;

  const Mesh* mesh_ = nullptr;
  glm::mat4 clip_from_world_{1.0f}, view_from_world_{1.0f};
  glm::mat3 normal_from_world_{1.0f};
  float half_w_ = 0.0f, half_h_ = 0.0f;
  int width_ = 0, height_ = 0;
  bool cull_ = false;
  std::vector<Vertex> vertices_;
};

// True when every edge of the mesh is shared by exactly two triangles: a closed surface, whose back faces
// can never be seen, so culling them changes no pixel.
bool mesh_is_closed(const Mesh& mesh);

}  // namespace spanshade::raster::detail
