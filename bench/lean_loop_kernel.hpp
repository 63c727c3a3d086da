// The reference design (lean_loop.hpp), written once over a lane type and compiled once per ISA by
// lean_loop_<isa>.cpp, which defines LEAN_NS and LEAN_SIMD (and, for SIMD ISAs, LEAN_ARCH, the xsimd arch).
#ifndef LEAN_NS
#error "lean_loop_kernel.hpp is included only from lean_loop_<isa>.cpp"
#endif

#include <cstdint>
#include <cstring>
#include <type_traits>

#if defined(__x86_64__) || defined(__i386__)
#include <immintrin.h>
#endif
#if LEAN_SIMD
#include <xsimd/xsimd.hpp>
#endif

#include "lean_loop.hpp"

namespace spanshade::bench::lean::LEAN_NS {

#if LEAN_SIMD
using F = xsimd::batch<float, LEAN_ARCH>;
using I = xsimd::batch<std::int32_t, LEAN_ARCH>;
constexpr int W = static_cast<int>(F::size);
inline F fma(F a, F b, F c) { return xsimd::fma(a, b, c); }
inline F fnma(F a, F b, F c) { return xsimd::fnma(a, b, c); }  // c - a b
inline F max(F a, F b) { return xsimd::max(a, b); }
inline F min(F a, F b) { return xsimd::min(a, b); }
template <class G = F>
inline G rsqrt_estimate(G q) {
  if constexpr (W == 16) {
    return _mm512_rsqrt14_ps(q);
  } else if constexpr (W == 8) {
    return _mm256_rsqrt_ps(q);
  } else {
    return _mm_rsqrt_ps(q);
  }
}
inline I bits(F x) { return xsimd::bitwise_cast<I>(x); }
inline F load(const float* p) { return F::load_aligned(p); }
inline void store(float* p, F v) { v.store_unaligned(p); }
inline void store(std::uint32_t* p, I v) { v.store_unaligned(reinterpret_cast<std::int32_t*>(p)); }
// Lanes [0, n) of v to p[0, n), nothing past them.
template <class T, class V>
inline void store_first(T* p, V v, int n) {
  if constexpr (W == 16) {
    const __mmask16 m = static_cast<__mmask16>((1u << n) - 1u);
    if constexpr (std::is_same_v<T, float>) {
      _mm512_mask_storeu_ps(p, m, v);
    } else {
      _mm512_mask_storeu_epi32(p, m, v);
    }
  } else if constexpr (W == 8) {
    const __m256i m = _mm256_cmpgt_epi32(_mm256_set1_epi32(n), _mm256_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7));
    if constexpr (std::is_same_v<T, float>) {
      _mm256_maskstore_ps(p, m, v);
    } else {
      _mm256_maskstore_epi32(reinterpret_cast<int*>(p), m, v);
    }
  } else {
    alignas(16) T tmp[W];
    std::memcpy(tmp, &v, sizeof tmp);
    for (int k = 0; k < n; ++k) p[k] = tmp[k];
  }
}
alignas(64) constexpr float kIota[16] = {0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15};
inline F iota() { return F::load_aligned(kIota); }
#else
using F = float;
using I = std::int32_t;
constexpr int W = 1;
inline F fma(F a, F b, F c) { return a * b + c; }  // baseline x86-64 has no FMA
inline F fnma(F a, F b, F c) { return c - a * b; }
inline F max(F a, F b) { return a > b ? a : b; }
inline F min(F a, F b) { return a < b ? a : b; }
#if defined(__SSE__)
inline F rsqrt_estimate(F q) { return _mm_cvtss_f32(_mm_rsqrt_ss(_mm_set_ss(q))); }
#else
inline F rsqrt_estimate(F q) { return 1.0f / __builtin_sqrtf(q); }
#endif
inline I bits(F x) {
  I i;
  std::memcpy(&i, &x, sizeof i);
  return i;
}
inline F load(const float* p) { return *p; }
inline void store(float* p, F v) { *p = v; }
inline void store(std::uint32_t* p, I v) { *p = static_cast<std::uint32_t>(v); }
template <class T, class V>
inline void store_first(T* p, V v, int) {
  store(p, v);
}
inline F iota() { return 0.0f; }
#endif

// The scene's constants as lanes, set up once per call.
template <bool Specular, bool OneLight>
struct Consts {
  int lights;
  std::int32_t exponent;
  F zero, one, three, ambient;
  F ks[kMaxLights];
  // RGBA8 (spanshade.h: round(255 clamp(I c, 0, 1)), the clamp after the colour): x + 2^23 rounds x to an
  // integer in the low mantissa bits, the clamp then on the sum (top: 2^23 + 255).
  F red, green, blue, round, round_alpha, top, top_alpha;
  explicit Consts(const Scene& s)
      : lights(OneLight ? 1 : s.lights),
        exponent(s.exponent),
        zero(0.0f),
        one(1.0f),
        three(3.0f),
        ambient(s.ambient),
        red(255.0f * s.colour[0]),
        green(255.0f * s.colour[1]),
        blue(255.0f * s.colour[2]),
        round(8388608.0f),
        round_alpha(8388608.0f + 65280.0f),  // blue's bits 8-15 are 0xFF: alpha after the shift by 16
        top(8388608.0f + 255.0f),
        top_alpha(8388608.0f + 65280.0f + 255.0f) {
    for (int l = 0; l < kMaxLights; ++l) ks[l] = F(s.ks[l]);
  }
};

// x^n for integer n at run time: n = m 2^s with m odd, x^m by repeated squaring when m > 1 (rare), then s
// squarings by a jump into a straight run of multiplies (a branch per bit, in a loop, costs as much as the rest
// of a specular pixel).
inline F power(F x, std::int32_t n) {
  if (n == 0) return F(1.0f);
  const int s = __builtin_ctz(static_cast<unsigned>(n));
  if (__builtin_expect(n >> s != 1, 0)) {
    F r = x, y = x;
    for (std::int32_t m = (n >> s) >> 1; m != 0; m >>= 1) {
      y = y * y;
      if (m & 1) r = r * y;
    }
    x = r;
  }
  switch (s) {
    case 12: x = x * x; [[fallthrough]];
    case 11: x = x * x; [[fallthrough]];
    case 10: x = x * x; [[fallthrough]];
    case 9: x = x * x; [[fallthrough]];
    case 8: x = x * x; [[fallthrough]];
    case 7: x = x * x; [[fallthrough]];
    case 6: x = x * x; [[fallthrough]];
    case 5: x = x * x; [[fallthrough]];
    case 4: x = x * x; [[fallthrough]];
    case 3: x = x * x; [[fallthrough]];
    case 2: x = x * x; [[fallthrough]];
    case 1: x = x * x; [[fallthrough]];
    default: return x;
  }
}

// One span's coefficients, broadcast to every lane.
struct Coef {
  F q0, q1, q2;
  F a[kMaxLights], b[kMaxLights], e[kMaxLights], f[kMaxLights];
};

template <Kind K, bool Specular, bool OneLight>
inline F pixel(const Consts<Specular, OneLight>& c, const Coef& s, F i) {
  F r2;
  if constexpr (K == Kind::exact) {
    const F q = fma(fma(s.q2, i, s.q1), i, s.q0);
    const F y = rsqrt_estimate(q);
    r2 = y * fnma(q * y, y, c.three);  // 2 / |P|: the halved coefficients make it 1 / |P|
  }
  F diffuse = max(fma(s.b[0], i, s.a[0]), c.zero);
  for (int l = 1; l < (OneLight ? 1 : c.lights); ++l) diffuse = diffuse + max(fma(s.b[l], i, s.a[l]), c.zero);
  F sum = K == Kind::exact ? fma(diffuse, r2, c.ambient) : diffuse + c.ambient;
  if constexpr (Specular) {
    for (int l = 0; l < (OneLight ? 1 : c.lights); ++l) {
      F nh = fma(s.f[l], i, s.e[l]);
      if constexpr (K == Kind::exact) nh = nh * r2;
      sum = fma(c.ks[l], power(min(max(nh, c.zero), c.one), c.exponent), sum);
    }
  }
  return sum;  // unclamped: the output clamps (the intensity to 1, each channel after its colour)
}

template <Output O, bool Specular, bool OneLight>
inline void put(const Consts<Specular, OneLight>& c, const SpanJob& job, std::int32_t at, int n, F v) {
  if constexpr (O != Output::rgba) {
    const F clamped = min(v, c.one);
    if (n == W) {
      store(job.intensity + at, clamped);
    } else {
      store_first(job.intensity + at, clamped, n);
    }
  }
  if constexpr (O != Output::intensity) {
    const I r = bits(min(fma(v, c.red, c.round), c.top)), g = bits(min(fma(v, c.green, c.round), c.top));
    const I b = bits(min(fma(v, c.blue, c.round_alpha), c.top_alpha));
    const I packed = r | (g << 8) | (b << 16);
    if (n == W) {
      store(job.rgba + at, packed);
    } else {
      store_first(job.rgba + at, packed, n);
    }
  }
}

template <Kind K, bool Specular, bool OneLight, Output O>
void kernel(const Scene& scene, const SpanJob* jobs, std::int32_t n) {
  const Consts<Specular, OneLight> c(scene);
  const int lights = OneLight ? 1 : scene.lights;
  const float half = K == Kind::exact ? 0.5f : 1.0f;
  for (std::int32_t first = 0; first < n; first += W) {
    const int in_batch = n - first < W ? static_cast<int>(n - first) : W;
    // The records, copied into lanes (unused lanes repeat the last span).
    alignas(64) float rec[6][W];
    for (int j = 0; j < W; ++j) {
      const Span& sp = jobs[first + (j < in_batch ? j : in_batch - 1)].span;
      for (int k = 0; k < 3; ++k) {
        rec[k][j] = sp.n0[k];
        rec[3 + k][j] = sp.dn[k];
      }
    }
    const F n0[3] = {load(rec[0]), load(rec[1]), load(rec[2])}, dn[3] = {load(rec[3]), load(rec[4]), load(rec[5])};
    const auto dot = [](const F* x, const F* y) { return fma(x[0], y[0], fma(x[1], y[1], x[2] * y[2])); };
    const auto dot_const = [](const float* x, const F* y) {
      return fma(F(x[0]), y[0], fma(F(x[1]), y[1], F(x[2]) * y[2]));
    };
    alignas(64) float lane[3 + 4 * kMaxLights][W];
    store(lane[0], dot(n0, n0));
    store(lane[1], F(2.0f) * dot(n0, dn));
    store(lane[2], dot(dn, dn));
    for (int l = 0; l < lights; ++l) {
      const F kd(half * scene.kd[l]);
      store(lane[3 + 4 * l], kd * dot_const(scene.l[l], n0));
      store(lane[4 + 4 * l], kd * dot_const(scene.l[l], dn));
      if constexpr (Specular) {
        store(lane[5 + 4 * l], F(half) * dot_const(scene.h[l], n0));
        store(lane[6 + 4 * l], F(half) * dot_const(scene.h[l], dn));
      }
    }
    for (int j = 0; j < in_batch; ++j) {
      const SpanJob& job = jobs[first + j];
      Coef s;
      s.q0 = F(lane[0][j]);
      s.q1 = F(lane[1][j]);
      s.q2 = F(lane[2][j]);
      for (int l = 0; l < lights; ++l) {
        s.a[l] = F(lane[3 + 4 * l][j]);
        s.b[l] = F(lane[4 + 4 * l][j]);
        if constexpr (Specular) {
          s.e[l] = F(lane[5 + 4 * l][j]);
          s.f[l] = F(lane[6 + 4 * l][j]);
        }
      }
      const std::int32_t count = job.span.count;
      F i = iota();
      std::int32_t at = 0;
      for (; at + W <= count; at += W) {
        put<O>(c, job, at, W, pixel<K>(c, s, i));
        i = i + F(static_cast<float>(W));
      }
      // The lanes past the end take the last pixel's index in the specular variants, as the library's do: else
      // their N.H, extrapolated, could fall where its 32nd power is a denormal (docs/EXPERIMENTS.md 26).
      if (at < count) {
        const F tail = Specular ? min(i, F(static_cast<float>(count - 1))) : i;
        put<O>(c, job, at, count - at, pixel<K>(c, s, tail));
      }
    }
  }
}

template <Kind K, bool Specular, bool OneLight>
constexpr Kernel pick(Output o) {
  return o == Output::intensity ? &kernel<K, Specular, OneLight, Output::intensity>
         : o == Output::rgba    ? &kernel<K, Specular, OneLight, Output::rgba>
                                : &kernel<K, Specular, OneLight, Output::both>;
}

inline Kernel kernel_for(Kind k, bool specular, bool one_light, Output o) {
  if (k == Kind::exact) {
    if (specular) return one_light ? pick<Kind::exact, true, true>(o) : pick<Kind::exact, true, false>(o);
    return one_light ? pick<Kind::exact, false, true>(o) : pick<Kind::exact, false, false>(o);
  }
  if (specular) return one_light ? pick<Kind::floor, true, true>(o) : pick<Kind::floor, true, false>(o);
  return one_light ? pick<Kind::floor, false, true>(o) : pick<Kind::floor, false, false>(o);
}

}  // namespace spanshade::bench::lean::LEAN_NS
