// What shade_triangle() computes once per triangle, before any span: the normal field and the dot products
// as plane equations in screen space, and for `adaptive` the normalization the whole triangle needs.
// Computed in double by triangle_state.cpp (baseline flags, shared by every ISA: every ISA sees the same
// planes, so exact-ieee stays bit-identical across ISAs on triangles too).
#pragma once

#include <cstdint>

#include <spanshade/spanshade.h>

namespace spanshade::detail {

enum class TrianglePath : std::int32_t {
  planes,    // the fast path: spans evaluated from the planes below
  per_span,  // zero screen area, non-finite data, normals near zero or of extreme magnitude: every span goes
             //   through the shade_span() kernels, as the Span n0 = N(x, y), dn = gx
};

// Bounds the fast path relies on.
inline constexpr float kInsideSlack = 1e-4f;  // barycentrics >= -kInsideSlack count as inside (float rounding)

struct TriangleState {
  TrianglePath path;
  std::int32_t bx, by;               // planes are relative to the pixel centre (bx + 0.5, by + 0.5)
  float n[3], gx[3], gy[3];          // N(dx, dy) = n + dx gx + dy gy, dx = x - bx, dy = y - by (pixels)
  float bary[3][3];                  // barycentric v = bary[v][0] + dx bary[v][1] + dy bary[v][2]
  float a[kMaxLights][3];            // kd L.N as a plane: a[l][0] + dx a[l][1] + dy a[l][2]
  float e[kMaxLights][3];            // H.N as a plane
  float q2;                          // gx.gx: |N|^2 along a span is q0 + i (q1 + i q2)
  // adaptive only (tier 2 for every other method):
  //   0: |N| varies so little over the triangle that one constant stands in for 1/|N|: `scaled_a`, `scaled_e`
  //      are a and e times that constant, and the pixels cost what the no-normalization floor costs;
  //   1: one Newton step from a constant, r = c0 + c1 |N|^2 (a quadratic along each span);
  //   2: exact per pixel.
  std::int32_t tier;
  float c0, c1;
  float scaled_a[kMaxLights][3], scaled_e[kMaxLights][3];
};

// The state of triangle t whose spans are measured from pixel (bx, by) (the caller passes its first span's).
void triangle_state(const Prepared& p, const Triangle& t, std::int32_t bx, std::int32_t by,
                    TriangleState* out) noexcept;

}  // namespace spanshade::detail
