// One rasterized frame: the spans a rasterizer hands to a span shader, before any shading.
#pragma once

#include <glm/vec3.hpp>
#include <spanshade/spanshade.h>

#include <cstddef>
#include <cstdint>
#include <vector>

namespace spanshade::raster {

// One horizontal run of pixels of one triangle on row y: pixels x0 .. x0+count-1. n0 is the interpolated,
// unnormalized view-space normal at the first pixel centre and dn its per-pixel step: the field of the
// triangle's vertex normals divided by clip w, affine in screen x (docs/MATH.md §1.3), whose direction is the
// perspective-correct normal. p0 and dp are the view-space position in homogeneous form (X/w, Y/w, Z/w, 1/w)
// at the first pixel centre and its per-pixel step, affine in screen x the same way: what point and spot
// lights and a local viewer shade from. Exactly the spanshade::Span a kernel takes (to_span()).
struct SpanRecord {
  std::int32_t y = 0;
  std::int32_t x0 = 0;
  std::int32_t count = 0;
  float n0[3] = {0.0f, 0.0f, 0.0f};
  float dn[3] = {0.0f, 0.0f, 0.0f};
  float p0[4] = {0.0f, 0.0f, 0.0f, 1.0f};
  float dp[4] = {0.0f, 0.0f, 0.0f, 0.0f};
  std::uint32_t triangle = 0;  // index into Mesh::triangles and Frame::triangle_normals
};

// The kernel's span for a record: count, normal and position interpolants.
inline spanshade::Span to_span(const SpanRecord& r) {
  spanshade::Span s;
  s.count = r.count;
  for (int k = 0; k < 3; ++k) {
    s.n0[k] = r.n0[k];
    s.dn[k] = r.dn[k];
  }
  for (int k = 0; k < 4; ++k) {
    s.p0[k] = r.p0[k];
    s.dp[k] = r.dp[k];
  }
  return s;
}

// The view-space unit vertex normals of a drawn triangle (after the two-sided flip, see frame_context.hpp);
// zero for triangles culled or outside the view.
struct TriangleNormals {
  glm::vec3 n[3];
};

struct Frame {
  std::int32_t width = 0;
  std::int32_t height = 0;
  std::uint32_t triangle_count = 0;               // triangles of the mesh drawn
  std::vector<TriangleNormals> triangle_normals;  // triangle_count entries
  // Per triangle, the screen-space triangle its attribute planes come from (the projected triangle, or for
  // one crossing the near plane the clipped polygon's largest fan triangle) with its normals: the
  // spanshade::Triangle that shade_triangle() takes for this triangle's spans. triangle_count entries;
  // those that cover nothing keep the default.
  std::vector<spanshade::Triangle> plane_triangles;
  std::vector<SpanRecord> spans;  // every span, sorted by row, then by triangle order
  // The depth-visible runs: the maximal pieces of each span whose pixels survived the depth test against
  // the whole frame. Each covered pixel lies in exactly one run; shading the runs shades each pixel once.
  // Same order as spans (row, triangle, x).
  std::vector<SpanRecord> visible;

  double mean_span_length() const;    // pixels per span over `spans` (0 if none)
  std::uint64_t span_pixels() const;  // sum of span counts
  std::uint64_t visible_pixels() const;
};

}  // namespace spanshade::raster
