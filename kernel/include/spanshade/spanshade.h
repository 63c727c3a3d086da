// spanshade: Phong shading of one raster span, vectorized, with an error you can state.
//
// A rasterizer calls prepare() once per draw call (material, lights, viewer, method, tolerance) and then
// shade_span() once per span with what it has at hand: the pixel count and the unnormalized interpolated
// normal at the first pixel centre plus its per-pixel step (affine in screen x). Outputs are caller-owned.
//
//   spanshade::ShadingSetup setup;                      // defaults: one light, diffuse only
//   setup.method = spanshade::Method::adaptive;
//   setup.tolerance_lsb = 0.5f;
//   spanshade::Shader shader;
//   if (spanshade::prepare(setup, &shader) != spanshade::Status::ok) { ... status_message(...) ... }
//   for each span:  spanshade::shade_span(shader, span, intensity_row + x0, rgba_row + x0);
//
// Shading model (Blinn-Phong), per pixel with unit normal N, unit direction to the viewer V, and per light l the
// unit direction to the light L_l, the half vector H_l = normalize(L_l + V) and a light factor g_l:
// per colour channel c (r, g, b), with the material's ambient, diffuse and specular colours A, D, S and light
// l's colour C_l (the classic fixed-function model; every colour white by default but A, which is D's):
//   I_c = ambient A_c + sum_l g_l intensity_l C_l,c (diffuse D_c max(N.L_l, 0) + specular S_c max(N.H_l, 0)^n)
//   rgba8 channel c = round(255 * clamp(I_c, 0, 1)), alpha 255: the clamp after the colours (highlights whiten),
//   packed as r | g << 8 | b << 16 | a << 24 (bytes R, G, B, A in memory on little-endian machines), or with
//   ShadingSetup::format = PixelFormat::bgra8 as b | g << 8 | r << 16 | a << 24 (the 32-bit 0xAARRGGBB word);
//   round is to nearest, ties to even, in the default floating-point rounding mode.
//   The float output (ShadingSetup::float_format) has no colour: I is I_c with every colour 1, and
//   FloatFormat::intensity writes clamp(I, 0, 1), FloatFormat::two_terms the two unclamped factors
//   T_d = ambient + sum_l g_l intensity_l diffuse max(N.L_l, 0) and T_s = sum_l g_l intensity_l specular
//   max(N.H_l, 0)^n, for hosts that compute clamp(texel T_d + T_s) themselves.
//   Cost: the kernels compute one intensity per pixel and scale it by a colour per channel, so a setup whose
//   channels are proportional (A = D = S times a light colour common to all lights; every diffuse-only material
//   with white lights) costs what a grey one does. Any other setup shades once per distinct channel (at most
//   three times) and merges the channels into the packed words; two_terms shades twice (docs/EXPERIMENTS.md 19).
//   Specular is not gated by N.L (pure Phong term); 0^0 = 1.
//
// Failures: every entry point validates all of its arguments before it writes anything. A call that
// returns anything but Status::ok has written no output at all (prepare(): the Shader is left unprepared,
// and shading with it returns bad_shader). Invalid *values* in otherwise valid spans (NaN or Inf normals,
// normals of zero length) are not failures: they have a defined result (see Span).
//
// Directional lights and an infinite viewer have constant L, V and H (g = 1). Point and spot lights and a
// local viewer need the surface position of every pixel (Span::p0, dp): then L, V and H vary along the span
// too and all three are normalized per pixel, as the paper's introduction describes. For a point or spot
// light at distance d (the TRUE distance, in the units of the positions):
//   g = 1 / (k_c + k_l d + k_q d^2)                     (Light::attenuation; off by default: 1, 0, 0)
//   spot: g *= max(-L.S, 0)^spot_exponent where -L.S >= cos(spot_cutoff_deg), else 0  (S = unit spot_axis)
// H = (L + V) / |L + V| with |L + V|^2 = 2 + 2 L.V; where L = -V (no half vector) N.H counts as 0. A pixel at
// a light's own position (d = 0) gets nothing from that light.

// Threads: prepare() and shade_span() touch no global mutable state except the process-wide default ISA,
// which is chosen once (CPU features + SPANSHADE_ISA) under a thread-safe static. A Shader is immutable;
// share it freely between threads. shade_span() never allocates and never writes outside [0, count).
//
// Floating-point state: the kernels neither read nor change MXCSR's control bits; the caller's rounding mode
// must be round-to-nearest (the default). Spans of tiny, denormal or huge normals are rescaled per span on
// their bits (see Span), spans that come near zero length keep every |P|^2 in the normal range (the careful
// path), and prepare() flushes coefficients and direction components below 2^-126 to 0 itself, so the caller's
// FTZ/DAZ change no 8-bit output: only terms below 2^-126 that FTZ/DAZ flush can differ (tested bit for bit
// over the magnitude sweep, every method and ISA). (MXCSR's sticky exception flags are set by the arithmetic,
// as by any float code.)
// ABI and versions: the library is 0.x; a minor version may change the API and the ABI (find_package asks
// for the same minor version). Within one minor version, only additions: new enumerators at the end, new
// functions. Struct layouts of the input types (ShadingSetup and its members, Span, SpanJob, Triangle,
// TriangleSpan) are mirrored by spanshade_c.h and change only with the minor version; Shader is opaque.
#ifndef SPANSHADE_SPANSHADE_H
#define SPANSHADE_SPANSHADE_H

#include <cstdint>

#if defined(_WIN32)
#define SPANSHADE_API
#else
#define SPANSHADE_API __attribute__((visibility("default")))
#endif

namespace spanshade {

// ---- methods ------------------------------------------------------------------------------------------
// Every method shades the same model; they differ only in how the per-pixel normal is made unit.
// Error figures are against float64 standard Phong, normalize(n0 + i*dn), in 8-bit LSB (1/255).
enum class Method : std::uint8_t {
  exact_naive,  // "exact-naive": per pixel P = n0 + i dn, one sqrt, three divisions (the paper's baseline). <= 1e-6
                // relative.
  exact,        // "exact": N.L, N.H linear in i, |P|^2 quadratic, one inverse square root per pixel (rsqrt +
                //   Newton step on SSE4.1/AVX2/AVX-512, two on NEON; IEEE sqrt + division on scalar, faster there),
                //   per-span setup vectorized across spans. The fastest exact kernel: every speedup is quoted
                //   against it. ISAs differ by <= 1 LSB.
  exact_ieee,   // "exact-ieee": the same arithmetic with IEEE sqrt and division only, no FMA:
                //   bit-identical output on every ISA and every CPU vendor, x86 and AArch64 alike.
  gouraud,      // "gouraud": shade both span ends exactly, interpolate the intensity. Diffuse error, unit ends psi
                //   apart: <= kd max(sin(psi/2)/2, 1 - cos(psi/2)) per light (the terminator; beyond ~106 deg the
                //   interpolated normal's shortfall 1 - |P| dominates; docs/MATH.md §5.5). Highlights inside a
                //   span are lost.
  lyon,       // "lyon": 3-term Taylor series of 1/sqrt(P.P) (docs/MATH.md §5.6); direction exact, length approximate.
              //   Spans that come near zero length (the series diverges there) are shaded as exact.
  angular,    // "angular": sphere-angle (Chebyshev) recurrence between the unit ends, stable form (ref. [6]):
              //   slerp, so it carries the slerp-vs-Phong gap of docs/MATH.md §3.2.
  bisection,  // "bisection": recursive bisection z <- sqrt(2+z) down to pixel level (ref. [5]): slerp.
  adaptive,   // "adaptive": normalize only where the tolerance says it matters, decided per span from its own
              //   residual (value-aware bounds against float64 standard Phong, computed in SIMD across spans;
              //   shade_triangle() first tries tier 0 for the whole triangle from its vertex normals):
              //   tier 0: |P| varies so little over the span that one constant stands in for 1/|P| (direction
              //           exactly Phong's; the pixels cost what the no-normalization floor costs);
              //   tier 1: normalize at three nodes only (the ends and the midpoint: one level of the paper's
              //           bisection) and fill each normalized dot product with the quadratic through them
              //           (one FMA per pixel more than the floor), bounded by its third derivative along the
              //           span's great circle;
              //   tier 2: spans >= 128 px take the paper's bisection z <- sqrt(2+z) with docs/MATH.md's corrections
              //           (residual d <= d_max, linear dot products inside segments, slerp/Phong gap bounded),
              //           everything else exact per pixel.
              //   Max error <= tolerance_lsb against standard Phong on every pixel. Only tier-2 bisected spans
              //   follow slerp (so the paper's d bound against slerp applies to them alone).
              //   Where the decisions cost more than they save, adaptive shades with exact's kernels (exact's
              //   output bit for bit): every scene on sse41, avx2 and avx512, and on scalar and neon the spans
              //   shorter than the measured break-even (48 px directional, 24 px positional), so that no entry
              //   is slower than exact's (docs/EXPERIMENTS.md 18, 20).
  floor,      // "floor": no normalization at all (linear unnormalized normal). Not a shading method: the
              //   speed floor the benchmarks time beside the others. Its error is unbounded.
};
// Positional scenes (a point or spot light, or a local viewer): exact-naive normalizes N, L, V and H per pixel
// with sqrt and divisions; exact evaluates every dot product (P.Q, P.R, Q.R, |P|^2, |Q|^2, |R|^2) as a
// quadratic in i with one inverse square root per vector and one for H (|H|^2 = 2 + 2 L.V); exact-ieee the
// same with IEEE sqrt and division, no FMA (bit-identical across ISAs); adaptive fits kd N.L and N.H of each
// light per span with the quadratic through their exact values at the ends and the middle, bounded by a
// third-derivative bound in which N, L and V all turn (docs/MATH.md §11.3), and shades exact the spans that
// miss the tolerance and every span of a scene with attenuation or spot cones (on scalar and neon; on the x86
// SIMD ISAs it shades with exact's kernels, as above); floor takes every length as 1.
// gouraud, lyon, angular and bisection are refused by prepare() (Status::unsupported_method).
inline constexpr int kMethodCount = 9;
inline constexpr int kShadingMethodCount = 8;  // methods before `floor`

SPANSHADE_API const char* method_name(Method m) noexcept;  // "exact-naive", ..., "floor"
SPANSHADE_API bool method_from_name(const char* name, Method* out) noexcept;
// True if the method reads ShadingSetup::tolerance_lsb (only `adaptive`).
SPANSHADE_API bool method_uses_tolerance(Method m) noexcept;

// ---- instruction sets ------------------------------------------------------------------------------------
// x86 builds compile scalar, sse41, avx2 and avx512; AArch64 builds compile scalar and neon (Advanced SIMD,
// 4 lanes). An ISA of the other architecture is never compiled: forcing it fails with isa_not_compiled.
enum class Isa : std::uint8_t { scalar, sse41, avx2, avx512, neon, best = 255 };
inline constexpr int kIsaCount = 5;

SPANSHADE_API const char* isa_name(Isa isa) noexcept;  // "scalar", "sse41", "avx2", "avx512", "neon", "best"
SPANSHADE_API bool isa_from_name(const char* name, Isa* out) noexcept;
SPANSHADE_API bool isa_compiled(Isa isa) noexcept;   // built into this library
SPANSHADE_API bool isa_supported(Isa isa) noexcept;  // compiled, and CPU + OS (XCR0) support it
                                                     // (neon: always, on AArch64)
// The ISA that Isa::best resolves to: SPANSHADE_ISA if set (read once), else the best supported one.
// If SPANSHADE_ISA is invalid or names an ISA the CPU lacks, default_isa_status() says so and prepare()
// with Isa::best fails with that status (never a silent fallback).
SPANSHADE_API Isa default_isa() noexcept;
enum class Status : std::uint8_t;
SPANSHADE_API Status default_isa_status() noexcept;

// ---- status ----------------------------------------------------------------------------------------------
enum class Status : std::uint8_t {
  ok,
  bad_method,             // Method value out of range
  bad_isa,                // Isa value out of range
  isa_not_compiled,       // forced ISA not built into this library
  isa_not_supported,      // forced ISA not supported by this CPU or OS
  bad_env_isa,            // SPANSHADE_ISA names no ISA
  env_isa_not_supported,  // SPANSHADE_ISA names an ISA this CPU or OS lacks
  bad_tolerance,          // tolerance_lsb NaN, negative or infinite
  bad_exponent,           // exponent NaN, negative, in (0, 1), infinite or > kMaxExponent
  bad_coefficient,        // ambient/diffuse/specular/light intensity NaN, infinite or negative; a colour
                          //   channel (material or light) NaN or outside [0, 1] (ambient_colour: or all three
                          //   negative); ambient, diffuse * intensity or specular * intensity above
                          //   kMaxCoefficient
  bad_light_count,        // light_count < 1 or > kMaxLights
  bad_light_direction,    // a light or view direction is zero, NaN or infinite
  unsupported_light,      // light kind out of range
  unsupported_viewer,     // viewer kind out of range, or half_vector with a point or spot light
  null_argument,          // a required pointer is null
  bad_count,              // span count < 0 or > kMaxSpanPixels
  bad_shader,             // shade_span() called with a Shader that prepare() did not fill
  bad_light_position,     // a point/spot light or local viewer position is NaN or infinite
  bad_attenuation,        // attenuation k_c, k_l, k_q not all finite and >= 0, or all zero
  bad_spot,               // spot axis zero or non-finite, cut-off outside [0, 90] (and not 180), or exponent
                          //   NaN, negative or > kMaxExponent
  unsupported_method,     // the method does not shade this kind of scene (see Method)
  bad_format,             // ShadingSetup::format or float_format value out of range
};
SPANSHADE_API const char* status_message(Status s) noexcept;

// ---- shading setup -----------------------------------------------------------------------------------------
inline constexpr int kMaxLights = 4;
inline constexpr float kMaxExponent = 4096.0f;
// Largest ambient, diffuse * intensity and specular * intensity prepare() accepts (2^64): beyond it the
// kernels' float sums over a span could overflow. (Any value above 1 - ambient already saturates where lit.)
inline constexpr float kMaxCoefficient = 0x1p64f;
inline constexpr std::int32_t kMaxSpanPixels = 1 << 20;

enum class LightKind : std::uint8_t {
  directional,  // direction[] points from the surface towards the light; normalized by prepare()
  point,        // position[], in the space of Span::p0 / Triangle::position (typically view space)
  spot,         // a point light with a cone: position[], spot_axis[], spot_cutoff_deg, spot_exponent
};
struct Light {
  LightKind kind = LightKind::directional;
  float direction[3] = {0.0f, 0.0f, 1.0f};  // directional only
  float position[3] = {0.0f, 0.0f, 0.0f};   // point and spot only; finite
  float intensity = 1.0f;                   // scales this light's diffuse and specular terms
  // point and spot: intensity / (k_c + k_l d + k_q d^2) with d the true distance from the surface point to
  // the light; each finite and >= 0, not all zero. {1, 0, 0} (the default) is no attenuation and costs nothing.
  float attenuation[3] = {1.0f, 0.0f, 0.0f};  // k_c, k_l, k_q
  // spot only: the cone's axis S from the light outwards (any non-zero length; normalized by prepare()), its
  // half-angle in degrees, in [0, 90] or exactly 180 (no cone, as OpenGL), and the falloff exponent on -L.S
  // in [0, kMaxExponent] (0: a hard-edged cone).
  float spot_axis[3] = {0.0f, 0.0f, -1.0f};
  float spot_cutoff_deg = 45.0f;
  float spot_exponent = 0.0f;
  float colour[3] = {1.0f, 1.0f, 1.0f};  // r, g, b in [0, 1]: scales this light's terms per rgba channel
};

enum class ViewerKind : std::uint8_t {
  infinite,     // direction[] points from the surface towards the viewer; H_l = normalize(L_l + V)
  half_vector,  // the caller gives H_l directly in Light-order in ShadingSetup::half_vectors (directional only)
  local,        // position[] (the eye), in the space of Span::p0: V = normalize(eye - surface point) per pixel
};
struct Viewer {
  ViewerKind kind = ViewerKind::infinite;
  float direction[3] = {0.0f, 0.0f, 1.0f};  // infinite only
  float position[3] = {0.0f, 0.0f, 0.0f};   // local only; finite
};

struct Material {
  float ambient = 0.1f;
  float diffuse = 0.9f;
  float specular = 0.0f;   // 0 selects the diffuse-only kernels (the specular term is left out entirely)
  float exponent = 32.0f;  // Blinn-Phong exponent n: 0 or [1, kMaxExponent]; integers use repeated squaring.
                           //   (0 < n < 1 is refused: cos^n has an infinite slope at N.H = 0, no error bound.)
  // The colours, r, g, b each in [0, 1] (outside: bad_coefficient); they scale the rgba output only.
  float colour[3] = {1.0f, 1.0f, 1.0f};             // the diffuse colour D
  float specular_colour[3] = {1.0f, 1.0f, 1.0f};    // S: white, so highlights take the light's colour
  float ambient_colour[3] = {-1.0f, -1.0f, -1.0f};  // A; all three negative (the default): A = D
};

// How the packed 8-bit output (the uint32_t rgba pointers) is laid out. Both cost the same: prepare() only
// permutes which channel's colour goes to which byte, the kernels are the same.
enum class PixelFormat : std::uint8_t {
  rgba8,  // r | g << 8 | b << 16 | a << 24: bytes R, G, B, A in memory (little-endian), OpenGL's GL_RGBA bytes
  bgra8,  // b | g << 8 | r << 16 | a << 24: the word 0xAARRGGBB, bytes B, G, R, A in memory: SDL's XRGB8888/
          //   ARGB8888 surfaces, Windows DIBs, most framebuffers
};
inline constexpr int kPixelFormatCount = 2;
SPANSHADE_API const char* pixel_format_name(PixelFormat f) noexcept;  // "rgba8", "bgra8"

// What the float output (the float* intensity pointers) receives.
enum class FloatFormat : std::uint8_t {
  intensity,  // count floats: clamp(I, 0, 1)
  two_terms,  // 2 count floats: T_d of pixels 0 .. count-1, then T_s of the same pixels (unclamped, >= 0)
};
inline constexpr int kFloatFormatCount = 2;
SPANSHADE_API const char* float_format_name(FloatFormat f) noexcept;  // "intensity", "two-terms"

struct ShadingSetup {
  Material material;
  Light lights[kMaxLights];
  std::int32_t light_count = 1;
  Viewer viewer;
  float half_vectors[kMaxLights][3] = {};  // only for ViewerKind::half_vector
  Method method = Method::exact;
  // Error budget of `adaptive`, in 8-bit LSB of the intensity (1 LSB = 1/255). 0 means "exact".
  float tolerance_lsb = 0.5f;
  // Isa::best: the process default (see default_isa()); any other value forces that ISA or fails.
  Isa isa = Isa::best;
  PixelFormat format = PixelFormat::rgba8;  // the packed output's byte order
  FloatFormat float_format = FloatFormat::intensity;
};

struct SpanJob;
struct Triangle;
struct TriangleSpan;

// A prepared shading state: fill it with prepare(); it is then immutable, copyable (as bytes) and safe to
// share between threads. Its contents are private to the library.
// ABI: kShaderSize and the 8-byte alignment are part of the ABI (a change to either is an ABI break, and
// bumps the minor version while the version is 0.x); what the library keeps inside may change in any version,
// so never read or write the bytes. The C API's spanshade_shader has the same size and alignment.
inline constexpr int kShaderSize = 4096;
struct Shader {
  alignas(8) unsigned char storage[kShaderSize] = {};  // zero: unprepared
};

// Validates the setup and picks the kernel specialized for it (method, ISA, diffuse-only or specular,
// integer or general exponent, one light or several). All parameter errors are reported here, never per pixel.
SPANSHADE_API Status prepare(const ShadingSetup& setup, Shader* out) noexcept;

// What prepare() chose. For a Shader prepare() did not fill: shader_prepared() is false, shader_isa()
// returns Isa::best and shader_method() Method::exact.
SPANSHADE_API bool shader_prepared(const Shader& shader) noexcept;
SPANSHADE_API Isa shader_isa(const Shader& shader) noexcept;  // the ISA Isa::best resolved to, or the forced one
SPANSHADE_API Method shader_method(const Shader& shader) noexcept;

// ---- spans ---------------------------------------------------------------------------------------------------
// One span of `count` pixels. Pixel i has the unnormalized interpolated normal n0 + i*dn (the normal at the
// first pixel centre and its per-pixel step; edge-interpolated normals, affine in screen x).
// Inputs that are NaN/Inf in any component shade the whole span with ambient only; a normal of zero length
// at a pixel shades that pixel with ambient only (whatever the exponent: 0^0 = 1 lights nothing there), as does
// a normal shorter than 2^-90 of the span's longest end component. Normals of any finite magnitude are accepted,
// and an end n0 + (count-1) dn beyond float range too (each span is rescaled by a power of two, which changes
// nothing but the range).
//
// Positions (read only by shaders with a point or spot light or a local viewer; directional scenes ignore
// them and pay nothing for them): pixel i is at the homogeneous point p0 + i*dp = (X/w, Y/w, Z/w, 1/w), with
// X, Y, Z the surface position in the space of the light and viewer positions (typically view space) and w
// the clip-space w: the perspective-correct interpolants a rasterizer carries, affine in screen x. The kernel
// works with light_pos * (1/w) - (X/w, Y/w, Z/w) and eye * (1/w) - (X/w, Y/w, Z/w), which are affine in i and
// have exactly the directions of L and V (normalization removes w). An orthographic or affine host passes
// w = 1, i.e. p0 = (X, Y, Z, 1), dp = (dX, dY, dZ, 0). Likewise passing n/w as the normal (n0 = n_a/w_a, ...)
// gives the perspective-correct normalized normal. A pixel whose 1/w is not > 0 (behind the eye), and a span
// whose p0 or dp is NaN or infinite, is shaded with ambient only.
struct Span {
  std::int32_t count = 0;
  float n0[3] = {0.0f, 0.0f, 1.0f};
  float dn[3] = {0.0f, 0.0f, 0.0f};
  float p0[4] = {0.0f, 0.0f, 0.0f, 1.0f};
  float dp[4] = {0.0f, 0.0f, 0.0f, 0.0f};
};
// The span whose first pixel has normal na and whose last pixel (count-1) has normal nb (dn computed in double,
// one rounding; if it is beyond float range, both normals are halved: the same directions).
SPANSHADE_API Span span_between(std::int32_t count, const float na[3], const float nb[3]) noexcept;

// Shades one span. intensity (count floats; two_terms: 2 count) and rgba (count uint32) are caller-owned; either
// may be null. Writes exactly those entries of each non-null output and nothing else. count == 0 writes nothing.
// Returns bad_count for count < 0 or > kMaxSpanPixels, bad_shader for an unprepared Shader (nothing written).
// Numerical contract, per method, against float64 normalize(n0 + i*dn) (standard Phong):
//   exact-naive, exact, exact-ieee: float32 rounding on every pixel of every span, whatever its conditioning
//   kappa_i = (|n0| + i |dn|) / |P_i| (the dot form runs only where kappa <= 12; spans that come near zero length
//   or whose ends are far apart take a careful path recentred on their shortest pixel, docs/MATH.md §5.1):
//   derived bound (Sum kd + n Sum ks) 4e-5 + 1e-6 for exponent n (tests/support/bounds.hpp; the measured errors, far
//   smaller, are in `spanshade stability`'s tables by magnitude and by conditioning); exact-ieee bit-identical
//   on all ISAs for diffuse and integer exponents (non-integer exponents use each ISA's exp/log: 1 ulp apart);
//   adaptive: <= tolerance_lsb, at every exponent up to kMaxExponent; tolerance 0 runs exact's kernels (bit
//   for bit exact); between ISAs within 1 LSB in rgba at tolerance_lsb <= 0.5 (the default: each ISA within
//   0.98 tolerance of Phong, so the two lie less than 1 LSB apart before rounding) and within 2 tolerance_lsb
//   + 1 LSB at any tolerance (each ISA within the tolerance of Phong; their tier choices may differ);
//   positional scenes (point/spot lights, local viewer): exact-naive, exact, exact-ieee within float32 rounding
//   of the inputs (measured <= 1.6e-5 absolute, n = 32, on `spanshade accuracy`'s adversarial spans) except that
//   near L = -V the half vector is ill-conditioned, its rounding growing as 1/|L + V| (docs/MATH.md §11.2), and
//   pixels within float rounding of a spot cone's edge or of 1/w = 0 may fall on either side; adaptive <=
//   tolerance_lsb;
//   every other method within 1 LSB in rgba between ISAs; gouraud, lyon, angular, bisection: as docs/MATH.md
//   §5 derives.
SPANSHADE_API Status shade_span(const Shader& shader, const Span& span, float* intensity, std::uint32_t* rgba) noexcept;

// A span and where its pixels go, for shade_spans().
struct SpanJob {
  Span span;
  float* intensity = nullptr;     // span.count floats (two_terms: 2 span.count), or null
  std::uint32_t* rgba = nullptr;  // span.count packed pixels, or null
};

// Shades n spans with one shader: the same output, bit for bit, as n calls of shade_span(), and the
// entry point to use when a rasterizer can hand over a batch (a row, a triangle, a tile): per-span work
// is shared across the batch. Validates every job first: bad_count (any count out of range) or
// null_argument shades no job. n <= 0 does nothing. A host that shades from a per-span hook, one run at a
// time, gets the same batches through a SpanQueue (spanshade/span_queue.h), one per thread.
SPANSHADE_API Status shade_spans(const Shader& shader, const SpanJob* jobs, std::int32_t n) noexcept;

// ---- triangles ---------------------------------------------------------------------------------------------
// The fastest entry point when the rasterizer can hand over a triangle with its spans (forward rendering, or
// a deferred pass that groups its visible runs by triangle). Per triangle, once: the normal field and every
// dot product as plane equations in screen space, and (for `adaptive`) the normalization decided for the
// whole triangle from its vertex normals. Per span: a few multiply-adds from the planes, no setup batch.
//
// A triangle in screen space: vertex positions in pixels (pixel centres at integer + 0.5, the convention of
// TriangleSpan) and vertex normals of any length (typically unit). The normal at (x, y) is the affine
// interpolation of the vertex normals (screen-space barycentrics, no perspective correction; docs/MATH.md §1.3;
// pass n/w for perspective-correct normals, as for Span). position[v] is vertex v's homogeneous surface
// position (X/w, Y/w, Z/w, 1/w), the convention of Span::p0, interpolated the same way; read only by
// positional shaders (point and spot lights, local viewer).
struct Triangle {
  float x[3] = {0.0f, 1.0f, 0.0f};
  float y[3] = {0.0f, 0.0f, 1.0f};
  float normal[3][3] = {{0.0f, 0.0f, 1.0f}, {0.0f, 0.0f, 1.0f}, {0.0f, 0.0f, 1.0f}};
  float position[3][4] = {{0.0f, 0.0f, 0.0f, 1.0f}, {0.0f, 0.0f, 0.0f, 1.0f}, {0.0f, 0.0f, 0.0f, 1.0f}};
};
// Pixels x .. x + count - 1 of row y of a triangle; pixel i has its centre at (x + i + 0.5, y + 0.5).
struct TriangleSpan {
  std::int32_t x = 0;
  std::int32_t y = 0;
  std::int32_t count = 0;
  float* intensity = nullptr;     // count floats (two_terms: 2 count), or null
  std::uint32_t* rgba = nullptr;  // count packed pixels, or null
};

// Shades n spans of one triangle. Each span shades as the Span n0 = N(x + 0.5, y + 0.5), dn = dN/dx (p0, dp likewise)
// would, with the same numerical contract per method against float64 standard Phong of the triangle's normal field
// (outputs may differ from shade_span() on such a Span by the float rounding of the plane equations).
// The per-triangle decisions hold for pixel centres inside the triangle (on its edges included); spans that
// reach outside it, and triangles the fast path cannot take (zero screen area, slivers whose planes would
// lose precision in float, non-finite data, normals that come near zero, extreme magnitudes), are shaded span
// by span with the shade_span() kernels: the contract holds for every span. Each span's output depends only
// on the triangle and that span, not on the other spans of the call. Validates every count first (bad_count, nothing
// shaded); n <= 0 does nothing.
SPANSHADE_API Status shade_triangle(const Shader& shader, const Triangle& tri, const TriangleSpan* spans,
                                    std::int32_t n) noexcept;

}  // namespace spanshade

#endif  // SPANSHADE_SPANSHADE_H
