// The end of every method's per-pixel work: clamp the dot products, raise the specular one to the
// exponent, sum the lights, and write the caller's outputs (the clamps of spanshade.h's formula: the
// intensity to [0, 1], each rgba channel after its colour). Written once over lane type F.
// Included inside namespace spanshade::SPANSHADE_ISA_NS by kernels.hpp.

// The number of lights: a constant for the one-light variants, so their light loops unroll away.
template <Variant V>
SPANSHADE_INLINE int light_count(const Prepared& p) noexcept {
  if constexpr (kOneLight<V>) {
    return 1;
  } else {
    return p.light_count;
  }
}

// x^n for x in [0, 1] and integer n >= 0, by repeated squaring (n = 32: five multiplies).
template <class F>
SPANSHADE_INLINE F pow_int(F x, std::int32_t n) noexcept {
  F result = broadcast<F>(1.0f);
  while (n > 0) {
    if (n & 1) result = result * x;
    n >>= 1;
    if (n > 0) x = x * x;
  }
  return result;
}

// x^n for x in [0, 1] and real n > 0: exp(n log x), with 0^n = 0.
inline float pow_general(float x, float n) noexcept { return x > 0.0f ? std::exp(n * std::log(x)) : 0.0f; }
#if SPANSHADE_ISA_SIMD
template <class A>
SPANSHADE_INLINE FB<A> pow_general(FB<A> x, float n) noexcept {
  const FB<A> safe = xsimd::max(x, FB<A>(1e-30f));
  return xsimd::select(x > FB<A>(0.0f), xsimd::exp(FB<A>(n) * xsimd::log(safe)), FB<A>(0.0f));
}
#endif

// The specular term of one light: ks * clamp(s, 0, 1)^n.
template <Variant V, class F>
SPANSHADE_INLINE F specular_term(const Prepared& p, F s, float ks) noexcept {
  const F c = vmin(vmax(s, broadcast<F>(0.0f)), broadcast<F>(1.0f));  // value first: maxps scrubs NaN
  if constexpr (kIntExponent<V>) {
    return broadcast<F>(ks) * pow_int(c, p.int_exponent);
  } else {
    return broadcast<F>(ks) * pow_general(c, p.exponent);
  }
}

// Packed 8-bit RGBA of an unclamped intensity vector I >= 0: round(255 clamp(I c, 0, 1)) per channel, the clamp
// after the colour (spanshade.h), so a highlight on a coloured material whitens (clamping I first capped G at
// 128 for c = 0.5, I = 1.3: issue 16 item 1). Each clamped channel x = min(I c 255, 255) lies in [0, 255], so
// x + 2^23 rounds it to an integer (to nearest, ties to even, in the default rounding mode) and leaves that
// integer in the low mantissa bits, under the exponent bits 0x4B000000: no float-to-int conversion.
// vpack_rgba's shifts push g's and b's exponent bits out of the word; alpha covers r's.
template <class Arch>
SPANSHADE_INLINE auto rgba_of(const Prepared& p, typename Lanes<Arch>::F intensity) noexcept {
  using F = typename Lanes<Arch>::F;
  const F round_to_integer = broadcast<F>(8388608.0f);  // 2^23
  const F full = broadcast<F>(255.0f);
  const auto r = vbits(vmin(intensity * broadcast<F>(p.colour[0] * 255.0f), full) + round_to_integer);
  const auto g = vbits(vmin(intensity * broadcast<F>(p.colour[1] * 255.0f), full) + round_to_integer);
  const auto b = vbits(vmin(intensity * broadcast<F>(p.colour[2] * 255.0f), full) + round_to_integer);
  return vpack_rgba(r, g, b);
}

// Writes lanes [0, valid) of the (unclamped, >= 0) intensity vector to pixels [base, base + valid) of the outputs:
// min(I, 1) as the intensity, rgba_of(I) as the packed colour.
// Full vectors store directly; a partial one goes through a masked store (AVX2, AVX-512) or a stack
// buffer (SSE4.1), so a pixel's value is the same arithmetic whether it sits in the body or the tail,
// and nothing past `count` is touched.
template <class Arch>
SPANSHADE_INLINE void emit(const Prepared& p, const SpanArgs& args, std::int32_t base, std::int32_t valid,
                 typename Lanes<Arch>::F intensity) noexcept {
  using F = typename Lanes<Arch>::F;
  constexpr int W = Lanes<Arch>::kWidth;
  if (args.intensity) {
    const F clamped = vmin(intensity, broadcast<F>(1.0f));
    if (valid == W) {
      vstore(args.intensity + base, clamped);
    } else {
      store_first<Arch>(args.intensity + base, clamped, valid);
    }
  }
  if (args.rgba) {
    const auto packed = rgba_of<Arch>(p, intensity);
    if (valid == W) {
      vstore_u32(args.rgba + base, packed);
    } else {
      store_first<Arch>(args.rgba + base, packed, valid);
    }
  }
}

// Unclamped intensity from unit-normal dot products (r = 1) given per light: d = kd L.N, s = H.N.
// Used by the methods whose normals are already unit (or deliberately not normalized).
template <class Arch, Variant V, class DotFn>
SPANSHADE_INLINE typename Lanes<Arch>::F shade_unit(const Prepared& p, DotFn&& dots) noexcept {
  using F = typename Lanes<Arch>::F;
  F sum = broadcast<F>(p.ambient);
  for (int l = 0; l < light_count<V>(p); ++l) {
    F d, s;
    dots(l, d, s);
    sum = sum + vmax(d, broadcast<F>(0.0f));
    if constexpr (kSpecular<V>) sum = sum + specular_term<V>(p, s, p.lights[l].ks);
  }
  return sum;
}

// Shades every pixel of the span with ambient only (bad input, see Span in spanshade.h).
template <class Arch>
SPANSHADE_INLINE void shade_ambient(const Prepared& p, const SpanArgs& args) noexcept {
  using F = typename Lanes<Arch>::F;
  constexpr int W = Lanes<Arch>::kWidth;
  const F value = broadcast<F>(p.ambient);
  for (std::int32_t base = 0; base < args.count; base += W) {
    emit<Arch>(p, args, base, args.count - base < W ? args.count - base : W, value);
  }
}

// Runs pixel(idx) over the span one vector at a time; idx holds the lanes' pixel indices as floats.
template <class Arch, class PixelFn>
SPANSHADE_INLINE void for_each_vector(const Prepared& p, const SpanArgs& args, PixelFn&& pixel) noexcept {
  using F = typename Lanes<Arch>::F;
  constexpr int W = Lanes<Arch>::kWidth;
  const F lanes = iota<Arch>();
  for (std::int32_t base = 0; base < args.count; base += W) {
    const F idx = lanes + broadcast<F>(static_cast<float>(base));
    emit<Arch>(p, args, base, args.count - base < W ? args.count - base : W, pixel(idx));
  }
}
