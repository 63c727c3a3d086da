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
// Shading model (Blinn-Phong, directional lights, infinite viewer), per pixel with unit normal N:
//   I = ambient + sum_l intensity_l * (diffuse * max(N.L_l, 0) + specular * max(N.H_l, 0)^exponent)
//   intensity output = clamp(I, 0, 1);  rgba8 = round(255 * clamp(I * colour_c, 0, 1)) per channel, alpha 255,
//   packed as r | g << 8 | b << 16 | a << 24 (bytes R, G, B, A in memory on little-endian machines), or with
//   ShadingSetup::format = PixelFormat::bgra8 as b | g << 8 | r << 16 | a << 24 (the 32-bit 0xAARRGGBB word);
//   round is to nearest, ties to even, in the default floating-point rounding mode.
//   Specular is not gated by N.L (pure Phong term); 0^0 = 1.
//
// Threads: prepare() and shade_span() touch no global mutable state except the process-wide default ISA,
// which is chosen once (CPU features + SPANSHADE_ISA) under a thread-safe static. A Shader is immutable;
// share it freely between threads. shade_span() never allocates and never writes outside [0, count).
//
// Floating-point state: the kernels neither read nor change MXCSR's control bits; the caller's rounding mode
// must be round-to-nearest (the default). Spans of tiny, denormal or huge normals are rescaled per span on
// their bits (see Span), so results are the same with or without the caller's FTZ/DAZ. (MXCSR's sticky
// exception flags are set by the arithmetic, as by any float code.)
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
  exact_naive,  // "exact-naive": per pixel P = n0 + i dn, one sqrt, three divisions (the paper's baseline). <= 1e-6 relative.
  exact,        // "exact": N.L, N.H linear in i, |P|^2 quadratic, one inverse square root per pixel (rsqrt +
                //   Newton step on SSE4.1/AVX2; IEEE sqrt + division on AVX-512, measured faster there on Zen 4),
                //   per-span setup vectorized across spans. The fastest exact kernel: every speedup is quoted
                //   against it. ISAs differ by <= 1 LSB.
  exact_ieee,   // "exact-ieee": the same arithmetic with IEEE sqrt and division only, no FMA:
                //   bit-identical output on every ISA and every x86 vendor.
  gouraud,      // "gouraud": shade both span ends exactly, interpolate the intensity. Error sin(psi/2)/2 diffuse.
  lyon,         // "lyon": 3-term Taylor series of 1/sqrt(P.P) (docs/MATH.md §5.6); direction exact, length approximate.
  angular,      // "angular": sphere-angle (Chebyshev) recurrence between the unit ends, stable form (ref. [6]):
                //   slerp, so it carries the slerp-vs-Phong gap of docs/MATH.md §3.2.
  bisection,    // "bisection": recursive bisection z <- sqrt(2+z) down to pixel level (ref. [5]): slerp.
  adaptive,     // "adaptive": normalize only where the tolerance says it matters, decided per span from its own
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
  floor,        // "floor": no normalization at all (linear unnormalized normal). Not a shading method: the
                //   speed floor the benchmarks time beside the others. Its error is unbounded.
};
inline constexpr int kMethodCount = 9;
inline constexpr int kShadingMethodCount = 8;  // methods before `floor`

SPANSHADE_API const char* method_name(Method m) noexcept;               // "exact-naive", ..., "floor"
SPANSHADE_API bool method_from_name(const char* name, Method* out) noexcept;
// True if the method reads ShadingSetup::tolerance_lsb (only `adaptive`).
SPANSHADE_API bool method_uses_tolerance(Method m) noexcept;

// ---- instruction sets ------------------------------------------------------------------------------------
enum class Isa : std::uint8_t { scalar, sse41, avx2, avx512, best = 255 };
inline constexpr int kIsaCount = 4;

SPANSHADE_API const char* isa_name(Isa isa) noexcept;                    // "scalar", "sse41", "avx2", "avx512", "best"
SPANSHADE_API bool isa_from_name(const char* name, Isa* out) noexcept;
SPANSHADE_API bool isa_compiled(Isa isa) noexcept;                       // built into this library
SPANSHADE_API bool isa_supported(Isa isa) noexcept;                      // compiled, and CPU + OS (XCR0) support it
// The ISA that Isa::best resolves to: SPANSHADE_ISA if set (read once), else the best supported one.
// If SPANSHADE_ISA is invalid or names an ISA the CPU lacks, default_isa_status() says so and prepare()
// with Isa::best fails with that status (never a silent fallback).
SPANSHADE_API Isa default_isa() noexcept;
enum class Status : std::uint8_t;
SPANSHADE_API Status default_isa_status() noexcept;

// ---- status ----------------------------------------------------------------------------------------------
enum class Status : std::uint8_t {
  ok,
  bad_method,           // Method value out of range
  bad_isa,              // Isa value out of range
  isa_not_compiled,     // forced ISA not built into this library
  isa_not_supported,    // forced ISA not supported by this CPU or OS
  bad_env_isa,          // SPANSHADE_ISA names no ISA
  env_isa_not_supported,// SPANSHADE_ISA names an ISA this CPU or OS lacks
  bad_tolerance,        // tolerance_lsb NaN, negative or infinite
  bad_exponent,         // exponent NaN, negative, in (0, 1), infinite or > kMaxExponent
  bad_coefficient,      // ambient/diffuse/specular/colour/light intensity NaN, infinite or negative
  bad_light_count,      // light_count < 1 or > kMaxLights
  bad_light_direction,  // a light or view direction is zero, NaN or infinite
  unsupported_light,    // light kind not implemented by this version
  unsupported_viewer,   // viewer kind not implemented by this version
  null_argument,        // a required pointer is null
  bad_count,            // span count < 0 or > kMaxSpanPixels
  bad_shader,           // shade_span() called with a Shader that prepare() did not fill
  bad_format,           // ShadingSetup::format value out of range
};
SPANSHADE_API const char* status_message(Status s) noexcept;

// ---- shading setup -----------------------------------------------------------------------------------------
inline constexpr int kMaxLights = 4;
inline constexpr float kMaxExponent = 4096.0f;
inline constexpr std::int32_t kMaxSpanPixels = 1 << 20;

enum class LightKind : std::uint8_t {
  directional,  // direction[] points from the surface towards the light; normalized by prepare()
  point,        // position[] in the space of Span::p0 (reserved: needs per-pixel positions; not implemented yet)
};
struct Light {
  LightKind kind = LightKind::directional;
  float direction[3] = {0.0f, 0.0f, 1.0f};
  float position[3] = {0.0f, 0.0f, 0.0f};
  float intensity = 1.0f;  // scales this light's diffuse and specular terms
};

enum class ViewerKind : std::uint8_t {
  infinite,     // direction[] points from the surface towards the viewer; H_l = normalize(L_l + V)
  half_vector,  // the caller gives H_l directly in Light-order in ShadingSetup::half_vectors
  local,        // position[] (reserved: needs per-pixel positions; not implemented yet)
};
struct Viewer {
  ViewerKind kind = ViewerKind::infinite;
  float direction[3] = {0.0f, 0.0f, 1.0f};
  float position[3] = {0.0f, 0.0f, 0.0f};
};

struct Material {
  float ambient = 0.1f;
  float diffuse = 0.9f;
  float specular = 0.0f;   // 0 selects the diffuse-only kernels (the specular term is left out entirely)
  float exponent = 32.0f;  // Blinn-Phong exponent n: 0 or [1, kMaxExponent]; integers use repeated squaring.
                           //   (0 < n < 1 is refused: cos^n has an infinite slope at N.H = 0, no error bound.)
  float colour[3] = {1.0f, 1.0f, 1.0f};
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
};

namespace detail {
// Constants prepare() derives; shade_span() reads them. Internal: layout may change between versions.
struct PreparedLight {
  float l[3];      // unit direction to the light
  float h[3];      // unit half vector
  float kd;        // diffuse * intensity
  float ks;        // specular * intensity
};
struct Prepared {
  PreparedLight lights[kMaxLights];
  std::int32_t light_count;
  float ambient;
  float colour[3];                // in the output's byte order (PixelFormat): colour[c] goes to bits 8c
  float exponent;
  std::int32_t int_exponent;      // exponent when it is an integer, else -1
  float tolerance_lsb;
  float d_max;                    // adaptive: residual budget d_max (docs/MATH.md §4.3), 0 if adaptive never bisects
  float stop_e0[16];              // adaptive: stop at the first level j with 1 - cos(psi) <= stop_e0[j]
  float budget;                   // adaptive: the tolerance in intensity units, less a float32 margin
  float gap_max;                  // adaptive: largest direction gap (rad) left for the slerp/Phong and
                                  //   end-length terms (docs/MATH.md §3.2, §3.3); beyond it, exact fallback
  bool specular;                  // any ks > 0
  Method method;
  Isa isa;
};
struct SpanArgs {
  std::int32_t count;
  const float* n0;
  const float* dn;
  float* intensity;
  std::uint32_t* rgba;
};
}  // namespace detail
struct SpanJob;
struct Triangle;
struct TriangleSpan;
namespace detail {
using SpanFn = void (*)(const Prepared&, const SpanJob* jobs, std::int32_t n) noexcept;
using TriangleFn = void (*)(const Prepared&, const Triangle& tri, const TriangleSpan* spans, std::int32_t n) noexcept;
}  // namespace detail

// A prepared shading state. Fill it with prepare(); it is then immutable, copyable and thread-safe.
struct Shader {
  detail::Prepared prepared{};
  detail::SpanFn fn = nullptr;
  detail::TriangleFn triangle_fn = nullptr;
  std::uint32_t magic = 0;
};

// Validates the setup and picks the kernel specialized for it (method, ISA, diffuse-only or specular,
// integer or general exponent, one light or several). All parameter errors are reported here, never per pixel.
SPANSHADE_API Status prepare(const ShadingSetup& setup, Shader* out) noexcept;

// ---- spans ---------------------------------------------------------------------------------------------------
// One span of `count` pixels. Pixel i has the unnormalized interpolated normal n0 + i*dn (the normal at the
// first pixel centre and its per-pixel step; edge-interpolated normals, affine in screen x).
// Inputs that are NaN/Inf in any component shade the whole span with ambient only; a normal of zero length
// at a pixel shades that pixel with ambient only. Normals of any finite magnitude are accepted (each span is
// rescaled by a power of two, which changes nothing but the range).
struct Span {
  std::int32_t count = 0;
  float n0[3] = {0.0f, 0.0f, 1.0f};
  float dn[3] = {0.0f, 0.0f, 0.0f};
};
// The span whose first pixel has normal na and whose last pixel (count-1) has normal nb.
SPANSHADE_API Span span_between(std::int32_t count, const float na[3], const float nb[3]) noexcept;

// Shades one span. intensity (count floats) and rgba (count uint32) are caller-owned; either may be null.
// Writes exactly `count` entries of each non-null output and nothing else. count == 0 writes nothing.
// Returns bad_count for count < 0 or > kMaxSpanPixels, bad_shader for an unprepared Shader (nothing written).
// Numerical contract, per method, against float64 normalize(n0 + i*dn) (standard Phong):
//   exact-naive, exact, exact-ieee: float32 rounding, <= 2e-6 + 1e-7 n absolute on the intensity for specular
//   exponent n (n = 0 diffuse only; measured 2.6e-6 at n = 32) on spans whose ends are less than ~150 deg apart;
//   exact-ieee bit-identical on all ISAs for diffuse and integer exponents (non-integer exponents use each ISA's
//   exp/log: 1 ulp apart); every method within 1 LSB in rgba between ISAs;
//   adaptive: <= tolerance_lsb (and for tolerance 0, as exact);
//   gouraud, lyon, angular, bisection: as docs/MATH.md §5 derives, within 1 LSB between ISAs.
SPANSHADE_API Status shade_span(const Shader& shader, const Span& span, float* intensity,
                                std::uint32_t* rgba) noexcept;

// A span and where its pixels go, for shade_spans().
struct SpanJob {
  Span span;
  float* intensity = nullptr;     // span.count floats, or null
  std::uint32_t* rgba = nullptr;  // span.count packed pixels, or null
};

// Shades n spans with one shader: the same output, bit for bit, as n calls of shade_span(), and the
// entry point to use when a rasterizer can hand over a batch (a row, a triangle, a tile): per-span work
// is shared across the batch. Stops at the first span that fails (those before it are shaded) and
// returns its status; n <= 0 does nothing. A host that shades from a per-span hook, one run at a time, gets
// the same batches through a SpanQueue (spanshade/span_queue.h), one per thread.
SPANSHADE_API Status shade_spans(const Shader& shader, const SpanJob* jobs, std::int32_t n) noexcept;

// ---- triangles ---------------------------------------------------------------------------------------------
// The fastest entry point when the rasterizer can hand over a triangle with its spans (forward rendering, or
// a deferred pass that groups its visible runs by triangle). Per triangle, once: the normal field and every
// dot product as plane equations in screen space, and (for `adaptive`) the normalization decided for the
// whole triangle from its vertex normals. Per span: a few multiply-adds from the planes, no setup batch.
//
// A triangle in screen space: vertex positions in pixels (pixel centres at integer + 0.5, the convention of
// TriangleSpan) and vertex normals of any length (typically unit). The normal at (x, y) is the affine
// interpolation of the vertex normals (screen-space barycentrics, no perspective correction; docs/MATH.md §1.3).
struct Triangle {
  float x[3] = {0.0f, 1.0f, 0.0f};
  float y[3] = {0.0f, 0.0f, 1.0f};
  float normal[3][3] = {{0.0f, 0.0f, 1.0f}, {0.0f, 0.0f, 1.0f}, {0.0f, 0.0f, 1.0f}};
};
// Pixels x .. x + count - 1 of row y of a triangle; pixel i has its centre at (x + i + 0.5, y + 0.5).
struct TriangleSpan {
  std::int32_t x = 0;
  std::int32_t y = 0;
  std::int32_t count = 0;
  float* intensity = nullptr;     // count floats, or null
  std::uint32_t* rgba = nullptr;  // count packed pixels, or null
};

// Shades n spans of one triangle. Each span shades as the Span n0 = N(x + 0.5, y + 0.5), dn = dN/dx would,
// with the same numerical contract per method against float64 standard Phong of the triangle's normal field
// (outputs may differ from shade_span() on such a Span by the float rounding of the plane equations).
// The per-triangle decisions hold for pixel centres inside the triangle (on its edges included); spans that
// reach outside it, and triangles the fast path cannot take (zero screen area, slivers whose planes would
// lose precision in float, non-finite data, normals that come near zero, extreme magnitudes), are shaded span
// by span with the shade_span() kernels: the contract holds for every span. Each span's output depends only
// on the triangle and that span, not on the other spans of the call. Validates every count first (bad_count, nothing shaded); n <= 0 does nothing.
SPANSHADE_API Status shade_triangle(const Shader& shader, const Triangle& tri, const TriangleSpan* spans,
                                    std::int32_t n) noexcept;

}  // namespace spanshade

#endif  // SPANSHADE_SPANSHADE_H
