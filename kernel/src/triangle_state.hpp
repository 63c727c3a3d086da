// What shade_triangle() computes once per triangle, before any span: the normal field and the dot products
// as plane equations in screen space, and for `adaptive` the normalization the whole triangle needs.
// Computed in double by triangle_state.cpp (baseline flags, shared by every ISA: every ISA sees the same
// planes, so exact-ieee stays bit-identical across ISAs on triangles too).
#pragma once

#include <cstdint>

#include "shader_state.hpp"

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
  std::int32_t bx, by;           // planes are relative to the pixel centre (bx + 0.5, by + 0.5), the
                                 //   pixel of the triangle's centroid: the same for any set of spans
  float n[3], gx[3], gy[3];      // N(dx, dy) = n + dx gx + dy gy, dx = x - bx, dy = y - by (pixels)
  double nd[3], gxd[3], gyd[3];  // the same in double, for spans that leave the fast path (any distance)
  float bary[3][3];              // barycentric v = bary[v][0] + dx bary[v][1] + dy bary[v][2]
  float a[kMaxLights][3];        // kd L.N as a plane: a[l][0] + dx a[l][1] + dy a[l][2]
  float e[kMaxLights][3];        // H.N as a plane
  float q2;                      // gx.gx: |N|^2 along a span is q0 + i (q1 + i q2)
  // N(dx, dy) x gx = cross0 + dy crossy (the normal of a span's great circle), and its dot products with each
  // light's L and H (for the amplitude of N.L and N.H along the arc): planes in dy. Filled for adaptive's
  // triangles decided per span (tier 2) only.
  float cross0[3], crossy[3];
  float l_cross[kMaxLights][2], h_cross[kMaxLights][2];
  // adaptive only (2 for every other method):
  //   0: |N| varies so little over the triangle that one constant stands in for 1/|N|: `scaled_a`, `scaled_e`
  //      are a and e times that constant, and the pixels cost what the no-normalization floor costs;
  //   2: decided per span: tier 1 from the planes (triangle_fit_batch), else exact or the span kernels.
  std::int32_t tier;
  float scaled_a[kMaxLights][3], scaled_e[kMaxLights][3];
};

// The state of triangle t. adaptive_tiers: the kernel is adaptive's own, which reads `tier` and the arc planes;
// every other kernel (exact's, which adaptive shades with on the x86 SIMD ISAs) leaves them unread, and without
// the flag such a triangle paid for adaptive's double-precision bounds (3-4 % of its shading).
void triangle_state(const Prepared& p, const Triangle& t, TriangleState* out, bool adaptive_tiers) noexcept;

// Positional scenes: the triangle's normal and homogeneous position as planes in screen space, in double,
// relative to vertex 0: A(X, Y) = a + (X - x0) gx + (Y - y0) gy. Zero screen area: the vertex mean, no
// gradient; non-finite data: NaN (the span shades ambient only).
struct TrianglePlanes {
  double x0, y0;
  double n[3], ngx[3], ngy[3];
  double w[4], wgx[4], wgy[4];
};
// A span's n0, dn, p0, dp are the planes at its first pixel centre, rounded once to float (pos_load_triangle).
void triangle_planes(const Triangle& t, TrianglePlanes* out) noexcept;

}  // namespace spanshade::detail
