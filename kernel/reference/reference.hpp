// The float64 references every method is judged against (docs/MATH.md §2):
//   phong: standard per-pixel Phong, normalize(n0 + i dn) in double (= normalize((1-t) Na' + t Nb'));
//   slerp: slerp between the normalized span ends, the limit of the paper's bisection (its own bound).
// Same shading model as the kernels (spanshade.h); GLM dvec3 for the vector math. Not part of the
// installed library: tests, benchmarks and tools link it.
#pragma once

#include <spanshade/spanshade.h>

#include <glm/vec3.hpp>

namespace spanshade::reference {

// Shading constants in double, derived from a setup the way prepare() derives them.
struct Lighting {
  int light_count = 0;
  glm::dvec3 l[kMaxLights], h[kMaxLights];
  double kd[kMaxLights] = {}, ks[kMaxLights] = {};
  double ambient = 0.0, exponent = 1.0;
  glm::dvec3 colour{1.0};
  // Positional scenes (a point or spot light or a local viewer): per pixel L, V and H from the positions.
  bool positional = false;
  bool local_viewer = false;
  glm::dvec3 view{0.0, 0.0, 1.0}, eye{0.0};
  LightKind kind[kMaxLights] = {};
  glm::dvec3 position[kMaxLights];
  glm::dvec3 attenuation[kMaxLights];  // k_c, k_l, k_q
  glm::dvec3 spot_axis[kMaxLights];    // unit
  double spot_cos[kMaxLights] = {};    // cos(cut-off); -2 for no cone
  double spot_exponent[kMaxLights] = {};
};
Lighting lighting_from(const ShadingSetup& setup);
// Colour channel c (0 r, 1 g, 2 b) of spanshade.h's colour model as a grey Lighting: ambient A_c, and per light
// kd D_c C_l,c and ks S_c C_l,c; its unclamped intensity is I_c, and the channel to_lsb(I_c, 1).
Lighting channel_lighting(const ShadingSetup& setup, int c);

// Intensity of a unit normal (zero vector: ambient only), clamped to [0, 1]; and before the clamp (the I of
// spanshade.h's rgba formula).
double shade_unit(const Lighting& lit, const glm::dvec3& n);
double shade_unit_unclamped(const Lighting& lit, const glm::dvec3& n);

// Standard Phong at pixel i of the span; non-finite inputs give ambient only, as in the kernels. Clamped to
// [0, 1] (the intensity output), or not (the I the rgba channels are computed from).
double phong_pixel(const Lighting& lit, const Span& span, int i);
double phong_pixel_unclamped(const Lighting& lit, const Span& span, int i);
// In positional scenes L, V and H are those of the pixel's true position (span.p0 + i span.dp, divided by its
// 1/w), with attenuation by the true distance and the spot cone; a pixel with 1/w <= 0 gets ambient only.
// Positional scenes: -L.S minus cos(cut-off) at pixel i for each spot light, the smallest in magnitude (a
// pixel within float rounding of a cone's edge may fall on either side of it in float: tests skip those).
// Returns 1 when the scene has no spot light.
double spot_edge_distance(const Lighting& lit, const Span& span, int i);
// Standard Phong of an unnormalized normal n at the homogeneous position (X/w, Y/w, Z/w, 1/w), both in double
// (a triangle's planes evaluated at a pixel centre): shade_unit() of n's direction in directional scenes,
// the positional pixel (as phong_pixel) otherwise. A zero or non-finite normal gives ambient only. Clamped.
double phong_at(const Lighting& lit, const glm::dvec3& n, const double position[4]);
// A screen-space Triangle's normal and homogeneous position fields (shade_triangle()'s input) as planes in
// double: standard Phong at any point (x, y) of the screen (pixel centres at integer + 0.5).
struct TrianglePlanes {
  explicit TrianglePlanes(const Triangle& tri);
  double phong(const Lighting& lit, double x, double y) const;  // phong_at() of the fields at (x, y)
  double x0 = 0.0, y0 = 0.0;
  glm::dvec3 n0{0.0}, n_dx{0.0}, n_dy{0.0};
  double p0[4] = {}, p_dx[4] = {}, p_dy[4] = {};
};
// Phong for every pixel of the span (out: span.count values).
void phong_span(const Lighting& lit, const Span& span, double* out);
// Slerp between the unit ends, t = i / (count - 1) (out: span.count values).
void slerp_span(const Lighting& lit, const Span& span, double* out);

// 8-bit channel value of spanshade.h's formula: round(255 * clamp(I * c, 0, 1)) for the unclamped intensity I.
int to_lsb(double intensity, double colour);

}  // namespace spanshade::reference
