// The lean reference design, built here so that the library can be timed beside it in one process: a
// plain SIMD span kernel as someone would write it from scratch for this job, sharing no code with the library.
//   W spans at a time (W = lane count): their records copied into lanes; per lane the dot-form coefficients
//   a = kd L.n0, b = kd L.dn, e = H.n0, f = H.dn (each halved, see below), q0 = n0.n0, q1 = 2 n0.dn, q2 = dn.dn;
//   then for each span a plain loop over its vectors: i = iota + p, N.L = a + b i, N.H = e + f i,
//   |P|^2 = q0 + (q1 + q2 i) i by FMA, one rsqrt and one Newton step y (3 - q y^2) whose 1/2 is folded into
//   the halved coefficients, the shading, and a masked store for the last vector (its lanes past the span's end
//   at the last pixel's index in the specular variants, as in the library). No branch per pixel; per span
//   only the loop count. `floor` is the same loop without the rsqrt (and without the halving).
// It keeps none of the library's contracts (NaN/Inf, tiny and huge normals, near-zero |P|, the rare paths):
// it is the cost those contracts must fit inside. Its shading model, clamps and RGBA8 rounding are the
// library's (spanshade.h), so its output can be checked against the library's before it is timed.
#pragma once

#include <spanshade/spanshade.h>

#include <cstdint>

namespace spanshade::bench::lean {

// The reference's constants, derived from a ShadingSetup as prepare() derives the library's.
struct Scene {
  std::int32_t lights = 1;
  float l[kMaxLights][3] = {}, h[kMaxLights][3] = {};  // unit light and half vectors
  float kd[kMaxLights] = {}, ks[kMaxLights] = {};      // diffuse and specular times the light's intensity
  float ambient = 0.0f;
  std::int32_t exponent = 0;  // integer specular exponent (repeated squaring at run time)
  float colour[3] = {1.0f, 1.0f, 1.0f};
};
// The lights and material the library and the reference are compared with (bench_lean.cpp's timings and
// loop_count.cpp's instruction counts): 1 or 4 directional lights, diffuse or specular n = 32, a coloured
// material, a half_vector viewer.
ShadingSetup comparison_setup(bool specular, int lights);
// The scene of a setup (directional lights, an integer exponent); false if it is not one the reference shades.
bool scene_of(const ShadingSetup& setup, Scene* out);

enum class Kind : int { exact, floor };
enum class Output : int { intensity, rgba, both };
inline constexpr int kKinds = 2, kOutputs = 3;

// Shades spans [0, n) of jobs, writing the outputs `Output` names (the jobs' pointers for them must be set).
using Kernel = void (*)(const Scene& scene, const SpanJob* jobs, std::int32_t n);

// The reference kernel for an ISA (nullptr if that ISA was not compiled into the benchmarks), specialized like
// the library's: diffuse only or with specular, one light or up to four.
Kernel kernel_for(Isa isa, Kind kind, bool specular, bool one_light, Output out);

}  // namespace spanshade::bench::lean
