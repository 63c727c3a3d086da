// Lane operations the kernels are written in, for one ISA: xsimd batches for the SIMD ISAs and plain
// float for `scalar`, so every method is written once (kernels.hpp) and compiled once per ISA.
// Included only by isa_*.cpp, after SPANSHADE_ISA_NS is defined, so nothing here is shared between
// translation units built with different -m flags (STYLE.md, xsimd pitfall 5).
#ifndef SPANSHADE_ISA_NS
#error "ops.hpp is included only from isa_*.cpp, which define SPANSHADE_ISA_NS"
#endif

#include <cmath>
#include <cstdint>
#include <cstring>
#include <type_traits>

#if defined(__x86_64__) || defined(__i386__)
#include <immintrin.h>
#elif defined(__aarch64__)
#include <arm_neon.h>
#endif
#if SPANSHADE_ISA_SIMD
#include <xsimd/xsimd.hpp>
#endif

// Per-pixel helpers must inline into their loops: a call per vector passes batches through memory and
// costs as much as the arithmetic (measured: adaptive's floor path lost 40% when gcc stopped inlining).
#define SPANSHADE_INLINE inline __attribute__((always_inline))
#define SPANSHADE_LAMBDA_INLINE __attribute__((always_inline))  // after a lambda's parameter list

namespace spanshade::SPANSHADE_ISA_NS {

struct ScalarArch {};  // tag: one lane, plain float

template <class Arch>
struct Lanes {
#if SPANSHADE_ISA_SIMD
  using F = xsimd::batch<float, Arch>;
  using I = xsimd::batch<std::int32_t, Arch>;
  static constexpr int kWidth = static_cast<int>(F::size);
#endif
};
template <>
struct Lanes<ScalarArch> {
  using F = float;
  using I = std::int32_t;
  static constexpr int kWidth = 1;
};

// ---- plain float (the `scalar` ISA) ----
inline float vmax(float a, float b) noexcept { return a > b ? a : b; }  // maxps semantics: second operand on NaN
inline float vmin(float a, float b) noexcept { return a < b ? a : b; }
inline float vsqrt(float a) noexcept { return std::sqrt(a); }
inline float vdiv(float a, float b) noexcept { return a / b; }
// a*b + c; contracted to one rounding only where the ISA has FMA (never used by exact-ieee).
inline float vfma(float a, float b, float c) noexcept { return a * b + c; }
inline float vfnma(float a, float b, float c) noexcept { return c - a * b; }  // c - a*b, likewise
inline float vselect(bool m, float a, float b) noexcept { return m ? a : b; }
inline void vstore(float* p, float v) noexcept { *p = v; }
inline std::int32_t vbits(float v) noexcept {  // the float's bit pattern, as movd would give it
  std::int32_t i;
  std::memcpy(&i, &v, sizeof i);
  return i;
}
inline void vstore_u32(std::uint32_t* p, std::uint32_t v) noexcept { *p = v; }
inline void vstore_i32(std::int32_t* p, std::int32_t v) noexcept { *p = v; }
// Integer lanes and masks (the setup's tests on the bits of floats).
inline std::int32_t vimax(std::int32_t a, std::int32_t b) noexcept { return a > b ? a : b; }
inline std::int32_t viselect(bool m, std::int32_t a, std::int32_t b) noexcept { return m ? a : b; }
inline bool int_mask(bool m) noexcept { return m; }  // a float lane mask as an integer one
inline bool any_lane(bool m) noexcept { return m; }
// r | g << 8 | b << 16, each channel in its low byte and b's bits 8-15 all ones (alpha 255 after the shift,
// rgba_of): anything in bits 24-31 above a channel (rgba_of's exponent bits) is shifted out for g and b and
// covered by alpha for r.
inline std::uint32_t vpack_rgba(std::int32_t r, std::int32_t g, std::int32_t b) noexcept {
  return static_cast<std::uint32_t>(r) | static_cast<std::uint32_t>(g) << 8 | static_cast<std::uint32_t>(b) << 16;
}
// 1/sqrt(q) to ~2e-7 relative: hardware estimate + one Newton-Raphson step (docs/MATH.md §7.6).
#if defined(__SSE__)
inline float rsqrt_estimate(float q) noexcept { return _mm_cvtss_f32(_mm_rsqrt_ss(_mm_set_ss(q))); }
inline float vrsqrt_nr(float q) noexcept {
  const float r = rsqrt_estimate(q);
  return r * (1.5f - (0.5f * q) * (r * r));
}
#else
inline float vrsqrt_nr(float q) noexcept { return 1.0f / std::sqrt(q); }
#endif

inline float vrcp_nr(float x) noexcept { return 1.0f / x; }

#if SPANSHADE_ISA_SIMD
// ---- xsimd batches ----
template <class A>
using FB = xsimd::batch<float, A>;
template <class A>
using IB = xsimd::batch<std::int32_t, A>;

template <class A>
inline FB<A> vmax(FB<A> a, FB<A> b) noexcept {
  return xsimd::max(a, b);
}
template <class A>
inline FB<A> vmin(FB<A> a, FB<A> b) noexcept {
  return xsimd::min(a, b);
}
template <class A>
inline FB<A> vsqrt(FB<A> a) noexcept {
  return xsimd::sqrt(a);
}
template <class A>
inline FB<A> vdiv(FB<A> a, FB<A> b) noexcept {
  return a / b;
}
// a*b + c and c - a*b with one rounding where the ISA has FMA. Explicit for AVX-512: xsimd 8.1 has no AVX-512
// fma and falls back to a*b + c, which -ffp-contract=off (kept for exact-ieee) leaves as two operations.
template <class A>
inline FB<A> vfma(FB<A> a, FB<A> b, FB<A> c) noexcept {
#if defined(__AVX512F__)
  if constexpr (std::is_base_of_v<xsimd::avx512f, A>) return FB<A>(_mm512_fmadd_ps(a, b, c));
#endif
  return xsimd::fma(a, b, c);
}
template <class A>
inline FB<A> vfnma(FB<A> a, FB<A> b, FB<A> c) noexcept {
#if defined(__AVX512F__)
  if constexpr (std::is_base_of_v<xsimd::avx512f, A>) return FB<A>(_mm512_fnmadd_ps(a, b, c));
#endif
  return xsimd::fnma(a, b, c);
}
template <class A>
inline FB<A> vselect(xsimd::batch_bool<float, A> m, FB<A> a, FB<A> b) noexcept {
  return xsimd::select(m, a, b);
}
template <class A>
inline void vstore(float* p, FB<A> v) noexcept {
  v.store_unaligned(p);
}
template <class A>
inline IB<A> vbits(FB<A> v) noexcept {
  return xsimd::bitwise_cast<IB<A>>(v);
}  // no instruction
template <class A>
inline void vstore_u32(std::uint32_t* p, IB<A> v) noexcept {
  v.store_unaligned(reinterpret_cast<std::int32_t*>(p));
}
template <class A>
inline void vstore_i32(std::int32_t* p, IB<A> v) noexcept {
  v.store_unaligned(p);
}
template <class A>
inline IB<A> vimax(IB<A> a, IB<A> b) noexcept {
  return xsimd::max(a, b);
}
template <class A>
inline IB<A> viselect(xsimd::batch_bool<std::int32_t, A> m, IB<A> a, IB<A> b) noexcept {
  return xsimd::select(m, a, b);
}
template <class A>
inline xsimd::batch_bool<std::int32_t, A> int_mask(xsimd::batch_bool<float, A> m) noexcept {
  return xsimd::bool_cast(m);
}
template <class A, class T>
inline bool any_lane(xsimd::batch_bool<T, A> m) noexcept {
  return xsimd::any(m);
}
template <class A>
inline IB<A> vpack_rgba(IB<A> r, IB<A> g, IB<A> b) noexcept {
  return r | (g << 8) | (b << 16);
}

#if defined(__aarch64__)
// ---- NEON (xsimd::neon64, the one SIMD ISA of AArch64 builds): these overloads win over the templates ----
// Written on the intrinsics and forced inline: gcc for AArch64 did not inline xsimd 8.1's NEON bit casts and
// shifts (each is a call through its type dispatcher), which put calls and spills in every pixel loop.
using NeonF = FB<xsimd::neon64>;
using NeonI = IB<xsimd::neon64>;
// x86's maxps/minps: a > b ? a : b, the second operand on NaN (the kernels scrub NaN with it) and on +0 vs -0.
// NEON's fmax/fmin return NaN for a NaN operand, so they would not give the same bits.
SPANSHADE_INLINE NeonF vmax(NeonF a, NeonF b) noexcept { return vbslq_f32(vcgtq_f32(a, b), a, b); }
SPANSHADE_INLINE NeonF vmin(NeonF a, NeonF b) noexcept { return vbslq_f32(vcltq_f32(a, b), a, b); }
// xsimd 8.1 takes float sqrt and division on NEON from ARMv7 (estimate + Newton steps, not correctly
// rounded); AArch64 has IEEE fsqrt and fdiv, which exact-ieee needs for its bits.
SPANSHADE_INLINE NeonF vsqrt(NeonF a) noexcept { return vsqrtq_f32(a); }
SPANSHADE_INLINE NeonF vdiv(NeonF a, NeonF b) noexcept { return vdivq_f32(a, b); }
// So that `batch / batch` in a kernel is ambiguous here (a compile error) instead of xsimd's inexact division.
void operator/(const NeonF&, const NeonF&) = delete;
SPANSHADE_INLINE NeonF vfma(NeonF a, NeonF b, NeonF c) noexcept { return vfmaq_f32(c, a, b); }
SPANSHADE_INLINE NeonF vfnma(NeonF a, NeonF b, NeonF c) noexcept { return vfmsq_f32(c, a, b); }
SPANSHADE_INLINE NeonF vselect(xsimd::batch_bool<float, xsimd::neon64> m, NeonF a, NeonF b) noexcept {
  return vbslq_f32(m, a, b);
}
SPANSHADE_INLINE NeonI vbits(NeonF v) noexcept { return vreinterpretq_s32_f32(v); }
SPANSHADE_INLINE void vstore(float* p, NeonF v) noexcept { vst1q_f32(p, v); }
SPANSHADE_INLINE void vstore_u32(std::uint32_t* p, NeonI v) noexcept { vst1q_u32(p, vreinterpretq_u32_s32(v)); }
// The same word as the x86 ISAs' r | g << 8 | b << 16, by shift-and-insert: sli(x, y, n) = y << n with x's low
// n bits, so r's and g's exponent bits (above their low byte) are overwritten, and b's bits 8-15 (all ones,
// rgba_of) give alpha.
SPANSHADE_INLINE NeonI vpack_rgba(NeonI r, NeonI g, NeonI b) noexcept {
  const int32x4_t rg = vsliq_n_s32(r, g, 8);
  return vsliq_n_s32(rg, b, 16);
}
// 1/x and 1/sqrt(q) to ~2e-7 relative, as on x86: NEON's estimates carry 8 bits (x86's 12), so two Newton
// steps instead of one. FRECPS gives 2 - x r and FRSQRTS (3 - a b) / 2, each in one rounding.
SPANSHADE_INLINE NeonF vrcp_nr(NeonF x) noexcept {
  float32x4_t r = vrecpeq_f32(x);
  r = vmulq_f32(r, vrecpsq_f32(x, r));
  return vmulq_f32(r, vrecpsq_f32(x, r));
}
SPANSHADE_INLINE NeonF vrsqrt_nr(NeonF q) noexcept {
  float32x4_t r = vrsqrteq_f32(q);
  r = vmulq_f32(r, vrsqrtsq_f32(vmulq_f32(q, r), r));
  return vmulq_f32(r, vrsqrtsq_f32(vmulq_f32(q, r), r));
}
#else
// Hardware reciprocal square root estimate per x86 ISA (xsimd 8.1 has none for AVX-512: pitfall 3).
template <class A>
inline FB<A> rsqrt_estimate(FB<A> q) noexcept {
  if constexpr (std::is_base_of_v<xsimd::avx512f, A>) {
    return FB<A>(_mm512_rsqrt14_ps(q));
  } else if constexpr (std::is_base_of_v<xsimd::avx, A>) {
    return FB<A>(_mm256_rsqrt_ps(q));
  } else {
    return FB<A>(_mm_rsqrt_ps(q));
  }
}
// 1/x to ~2e-7 relative: hardware estimate + one Newton-Raphson step.
template <class A>
inline FB<A> vrcp_nr(FB<A> x) noexcept {
  FB<A> r;
  if constexpr (std::is_base_of_v<xsimd::avx512f, A>) {
    r = FB<A>(_mm512_rcp14_ps(x));
  } else if constexpr (std::is_base_of_v<xsimd::avx, A>) {
    r = FB<A>(_mm256_rcp_ps(x));
  } else {
    r = FB<A>(_mm_rcp_ps(x));
  }
  return r * vfnma(x, r, FB<A>(2.0f));  // r (2 - x r)
}

template <class A>
inline FB<A> vrsqrt_nr(FB<A> q) noexcept {
  const FB<A> r = rsqrt_estimate(q);
  return r * vfnma(FB<A>(0.5f) * q, r * r, FB<A>(1.5f));  // r (3 - q r^2) / 2
}
#endif  // __aarch64__
#endif

// Bounds built on vrcp_nr and vrsqrt_nr (~2e-7 relative on every ISA) and a few products multiply by this:
// 1e-6 relative is several times their rounding, so the bound stays an upper bound.
inline constexpr float kEstimateRoundUp = 1.000001f;
// A floor under a squared length before vrcp_nr or vrsqrt_nr: a zero-length vector gives a finite estimate
// (not Inf, whose product with 0 is NaN), and the dot products it scales are 0 anyway.
inline constexpr float kSquareFloor = 1e-30f;

template <class F>
inline F broadcast(float v) noexcept {
  return F(v);
}

// |x|'s bits: for finite x ordered as |x| is (integer max and compares on them are float ones, with no flush
// of denormals); NaN and Inf above 0x7F7FFFFF.
template <class F>
SPANSHADE_INLINE auto abs_bits(F x) noexcept {
  return vbits(x) & decltype(vbits(x))(0x7FFFFFFF);
}

#if defined(__x86_64__) || defined(__i386__)
// 1/sqrt(q) from q4 = 4 q, to ~2e-7 relative: y (3 - q4 y^2) with y the estimate of 1/sqrt(q4), the Newton step
// of vrsqrt_nr with its 1/2 folded into q4 (one multiply fewer; `exact` stores its |P|^2 times 4, kQuadQ).
template <class F>
SPANSHADE_INLINE F vrsqrt_nr_quad(F q4) noexcept {
  const F y = rsqrt_estimate(q4);
  return y * vfnma(q4 * y, y, broadcast<F>(3.0f));
}
inline constexpr bool kHasQuadRsqrt = true;
#else
inline constexpr bool kHasQuadRsqrt = false;  // NEON's estimate needs two Newton steps (vrsqrt_nr)
#endif

// A power of two 2^-k per lane, k a multiple of 8 chosen from q's exponent, so that q 2^-2k lies in [2^-8, 2^8)
// (q > 0 finite; 2^64 for q = 0, 2^-64 for Inf/NaN). Exact scaling on the bits: 1 for q in [2^-8, 2^8).
inline float pow2_scale_for(float q) noexcept {
  std::int32_t bits;
  std::memcpy(&bits, &q, sizeof bits);
  const std::int32_t e = ((bits >> 23) & 0xFF) - 127;
  const std::int32_t half = (((e + 136) >> 4) - 8) * 8;  // e + 136 >= 9; a multiply: half may be negative
  const std::int32_t out = (127 - half) << 23;
  float r;
  std::memcpy(&r, &out, sizeof r);
  return r;
}
#if SPANSHADE_ISA_SIMD
template <class A>
inline FB<A> pow2_scale_for(FB<A> q) noexcept {
  const IB<A> e = ((xsimd::bitwise_cast<IB<A>>(q) >> 23) & IB<A>(0xFF)) - IB<A>(127);
  const IB<A> half = (((e + IB<A>(136)) >> 4) - IB<A>(8)) << 3;
  return xsimd::bitwise_cast<FB<A>>((IB<A>(127) - half) << 23);
}
#endif

// Lane k holds base + k: the pixel indices of one vector.
alignas(64) inline constexpr float kLaneIndex[16] = {0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15};

template <class Arch>
inline typename Lanes<Arch>::F iota() noexcept {
  if constexpr (Lanes<Arch>::kWidth == 1) {
    return 0.0f;
  } else {
    return Lanes<Arch>::F::load_aligned(kLaneIndex);
  }
}

}  // namespace spanshade::SPANSHADE_ISA_NS

namespace spanshade::SPANSHADE_ISA_NS {
// Loads W consecutive floats (any alignment).
template <class Arch>
inline typename Lanes<Arch>::F vload_lanes(const float* ptr) noexcept {
  if constexpr (Lanes<Arch>::kWidth == 1) {
    return *ptr;
  } else {
    return Lanes<Arch>::F::load_unaligned(ptr);
  }
}
}  // namespace spanshade::SPANSHADE_ISA_NS

namespace spanshade::SPANSHADE_ISA_NS {
// Lane masks for a partial store, by one load: lanes [0, valid) of kFirstLanes8 + 8 - valid are all ones, the
// rest zero; kFirstLanes16[valid] has bits [0, valid) set.
alignas(64) inline constexpr std::int32_t kFirstLanes8[16] = {-1, -1, -1, -1, -1, -1, -1, -1, 0, 0, 0, 0, 0, 0, 0, 0};
inline constexpr std::uint16_t kFirstLanes16[17] = {0x0,   0x1,   0x3,   0x7,   0xF,    0x1F,   0x3F,   0x7F,  0xFF,
                                                    0x1FF, 0x3FF, 0x7FF, 0xFFF, 0x1FFF, 0x3FFF, 0x7FFF, 0xFFFF};
// Stores lanes [0, valid) of v to p[0, valid), touching nothing past them. AVX-512 and AVX2 have masked
// stores that never fault on masked-off lanes; NEON stores lanes 0-1 as one pair and lanes 0 or 2 alone
// (valid < 4 here); SSE4.1 and scalar go through a stack buffer.
template <class Arch, class V, class T>
SPANSHADE_INLINE void store_first(T* p, V v, int valid) noexcept {
  constexpr int W = Lanes<Arch>::kWidth;
  if constexpr (W == 1) {
    (void)valid;
    *p = v;
  }
#if SPANSHADE_ISA_SIMD && defined(__aarch64__)
  else if constexpr (std::is_same_v<T, float>) {
    const float32x4_t x = v;
    if (valid >= 2) {
      vst1_f32(p, vget_low_f32(x));
    } else {
      vst1q_lane_f32(p, x, 0);
    }
    if (valid == 3) vst1q_lane_f32(p + 2, x, 2);
  } else {
    const uint32x4_t x = vreinterpretq_u32_s32(v);
    if (valid >= 2) {
      vst1_u32(p, vget_low_u32(x));
    } else {
      vst1q_lane_u32(p, x, 0);
    }
    if (valid == 3) vst1q_lane_u32(p + 2, x, 2);
  }
#elif SPANSHADE_ISA_SIMD
  else if constexpr (std::is_base_of_v<xsimd::avx512f, Arch>) {
    const __mmask16 mask = static_cast<__mmask16>(kFirstLanes16[valid]);
    if constexpr (std::is_same_v<T, float>) {
      _mm512_mask_storeu_ps(p, mask, v);
    } else {
      _mm512_mask_storeu_epi32(p, mask, v);
    }
  } else if constexpr (std::is_base_of_v<xsimd::avx2, Arch>) {
    const __m256i mask = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(kFirstLanes8 + 8 - valid));
    if constexpr (std::is_same_v<T, float>) {
      _mm256_maskstore_ps(p, mask, v);
    } else {
      _mm256_maskstore_epi32(reinterpret_cast<int*>(p), mask, v);
    }
  } else {
    alignas(64) T tmp[W];
    v.store_aligned(reinterpret_cast<std::conditional_t<std::is_same_v<T, float>, float, std::int32_t>*>(tmp));
    for (int k = 0; k < valid; ++k) p[k] = tmp[k];
  }
#endif
}
}  // namespace spanshade::SPANSHADE_ISA_NS

namespace spanshade::SPANSHADE_ISA_NS {
// Stores a vector of small whole numbers held as floats into W int32 slots (state and tier codes).
template <class Arch>
SPANSHADE_INLINE void store_codes(std::int32_t* out, typename Lanes<Arch>::F codes) noexcept {
  if constexpr (Lanes<Arch>::kWidth == 1) {
    *out = static_cast<std::int32_t>(codes);
  } else {
#if SPANSHADE_ISA_SIMD
    xsimd::to_int(codes).store_unaligned(out);
#endif
  }
}
}  // namespace spanshade::SPANSHADE_ISA_NS
