// The output stage every method ends in: a vector of W pixels' unclamped intensities written as float
// intensity clamp(I, 0, 1), packed RGBA8 round(255 clamp(I c, 0, 1)) per channel (spanshade.h), or both, each
// at the cost of what it writes (the loop is compiled once per kind of output, chosen per span), and the loop
// over a span's vectors that feeds it.
// Included inside namespace spanshade::SPANSHADE_ISA_NS by kernels.hpp.

// Which outputs a span writes (its non-null pointers).
enum class Out { intensity, rgba, both };

// Packed 8-bit RGBA of an unclamped intensity vector I >= 0, the clamp after the colour (a highlight on a
// coloured material whitens). Each clamped channel x = min(I c 255, 255) lies in [0, 255], so x + 2^23 rounds it
// to an integer (to nearest, ties to even, in the default rounding mode) and leaves that integer in the low
// mantissa bits, under the exponent bits 0x4B000000: no float-to-int conversion. Blue adds 2^23 + 0xFF00
// instead (an integer in the same binade: the same rounding), so its bits 8-15 are 0xFF, which the shift by 16
// puts in the alpha byte. vpack_rgba's shifts push g's and b's exponent bits out of the word; alpha covers r's.
// Fused (every method but exact-ieee): I c 255 + 2^23 in one FMA, one rounding of the exact product, then the
// clamp on the rounded sum (the same where x <= 255, 255 above); exact-ieee rounds the product first and
// clamps it, the same on every ISA.
template <class Arch, bool Fused>
SPANSHADE_INLINE auto rgba_of(const OutputLanes<Arch>& o, typename Lanes<Arch>::F intensity) noexcept {
  if constexpr (Fused) {
    const auto r = vbits(vmin(vfma(intensity, o.red, o.round), o.round_full));
    const auto g = vbits(vmin(vfma(intensity, o.green, o.round), o.round_full));
    const auto b = vbits(vmin(vfma(intensity, o.blue, o.round_alpha), o.full_alpha));
    return vpack_rgba(r, g, b);
  } else {
    const auto r = vbits(vmin(intensity * o.red, o.full) + o.round);
    const auto g = vbits(vmin(intensity * o.green, o.full) + o.round);
    const auto b = vbits(vmin(intensity * o.blue, o.full) + o.round_alpha);
    return vpack_rgba(r, g, b);
  }
}

// Writes W pixels at [at, at + W) of the outputs O names.
template <class Arch, Out O, bool Fused>
SPANSHADE_INLINE void put(const OutputLanes<Arch>& o, const SpanArgs& args, std::int32_t at,
                          typename Lanes<Arch>::F intensity) noexcept {
  if constexpr (O != Out::rgba) vstore(args.intensity + at, vmin(intensity, o.one));
  if constexpr (O != Out::intensity) vstore_u32(args.rgba + at, rgba_of<Arch, Fused>(o, intensity));
}

// Writes lanes [0, valid) to pixels [at, at + valid), touching nothing past them: a masked store (AVX2,
// AVX-512) or a stack buffer (SSE4.1). The same arithmetic as a full vector, so a pixel's value does not
// depend on where in the span it sits.
template <class Arch, Out O, bool Fused>
SPANSHADE_INLINE void put_first(const OutputLanes<Arch>& o, const SpanArgs& args, std::int32_t at, int valid,
                                typename Lanes<Arch>::F intensity) noexcept {
  if constexpr (O != Out::rgba) store_first<Arch>(args.intensity + at, vmin(intensity, o.one), valid);
  if constexpr (O != Out::intensity) store_first<Arch>(args.rgba + at, rgba_of<Arch, Fused>(o, intensity), valid);
}

// A colour channel pass (ShaderState::passes) merging its bytes into the words the earlier passes wrote: the
// packed vector through a stack buffer, each word's kept bits from memory.
template <class Arch, class U>
__attribute__((noinline)) void merge_rgba(std::uint32_t* out, U words, int valid, std::uint32_t keep) noexcept {
  alignas(64) std::uint32_t fresh[Lanes<Arch>::kWidth];
  vstore_u32(fresh, words);
  for (int j = 0; j < valid; ++j) out[j] = (out[j] & keep) | (fresh[j] & ~keep);
}

// The index the lanes past the span's end take in its last vector, where the loop clamps it (ClampTail: the
// specular variants): its last pixel's. Their results are never stored, but extrapolated far past the end their
// N.H could fall in (0, 0.066), whose 32nd power is a denormal, and each denormal result costs a microcode assist
// (Zen 5: a 2-px shade_span() call on avx512 took 19.3 ns, 12.3 with FTZ/DAZ; docs/EXPERIMENTS.md §26). Clamped,
// they repeat a stored pixel's work. Diffuse terms have no power: clamped too, their frames ran 0.93-0.99x.
template <class Arch>
SPANSHADE_INLINE typename Lanes<Arch>::F last_index(const SpanArgs& args) noexcept {
  return broadcast<typename Lanes<Arch>::F>(static_cast<float>(args.count - 1));
}

// The pixel loop: pixel(idx) for each vector of the span (idx: the lanes' pixel indices as floats, exact up
// to 2^24), full vectors stored whole, the last partial one masked. No branch per pixel but the loop's own.
template <class Arch, Out O, bool Fused, bool ClampTail, class PixelFn>
SPANSHADE_INLINE void span_loop(const OutputLanes<Arch>& o, const SpanArgs& args, PixelFn&& pixel) noexcept {
  using F = typename Lanes<Arch>::F;
  constexpr int W = Lanes<Arch>::kWidth;
  F idx = iota<Arch>();
  const F step = broadcast<F>(static_cast<float>(W));
  const std::int32_t full = args.count & -W;  // W is a power of two
  for (std::int32_t at = 0; at < full; at += W) {
    put<Arch, O, Fused>(o, args, at, pixel(idx));
    idx = idx + step;
  }
  if constexpr (W > 1) {
    if (full < args.count) {
      const F tail = ClampTail ? vmin(idx, last_index<Arch>(args)) : idx;
      put_first<Arch, O, Fused>(o, args, full, args.count - full, pixel(tail));
    }
  }
}

// Writes lanes [0, valid) of one vector at pixel `at`, for the methods that produce pixels in their own order
// (segments, staged chunks) and the rare paths: the outputs tested per call. The only store that serves the
// passes of the colour model (Prepared::generic_output): the float clamp at `top`, rgba merged under `keep`.
template <class Arch, bool Fused>
SPANSHADE_INLINE void emit(const OutputLanes<Arch>& o, const SpanArgs& args, std::int32_t at, std::int32_t valid,
                           typename Lanes<Arch>::F intensity) noexcept {
  constexpr int W = Lanes<Arch>::kWidth;
  if (args.intensity) {
    const auto clamped = vmin(intensity, o.top);
    if (valid == W) {
      vstore(args.intensity + at, clamped);
    } else {
      store_first<Arch>(args.intensity + at, clamped, valid);
    }
  }
  if (args.rgba) {
    const auto words = rgba_of<Arch, Fused>(o, intensity);
    if (o.keep != 0) {
      merge_rgba<Arch>(args.rgba + at, words, valid, o.keep);
    } else if (valid == W) {
      vstore_u32(args.rgba + at, words);
    } else {
      store_first<Arch>(args.rgba + at, words, valid);
    }
  }
}

// The span's pixel loop for the outputs it has. Tight: a loop compiled for each kind of output, chosen by one
// test per span (the common paths); else one loop that tests the outputs per vector (the rare paths, and the
// methods no report times closely: a third of the code).
template <class Arch, bool Fused, bool Tight = true, bool ClampTail = false, class PixelFn>
SPANSHADE_INLINE void for_each_vector(const OutputLanes<Arch>& o, const SpanArgs& args, PixelFn&& pixel) noexcept {
  if constexpr (!Tight) {
    using F = typename Lanes<Arch>::F;
    constexpr int W = Lanes<Arch>::kWidth;
    F idx = iota<Arch>();
    const F step = broadcast<F>(static_cast<float>(W)), last = last_index<Arch>(args);
    for (std::int32_t at = 0; at < args.count; at += W) {
      emit<Arch, Fused>(o, args, at, args.count - at < W ? args.count - at : W,
                        pixel(ClampTail && W > 1 ? vmin(idx, last) : idx));
      idx = idx + step;
    }
  } else if (args.rgba == nullptr) {
    if (args.intensity != nullptr) span_loop<Arch, Out::intensity, Fused, ClampTail>(o, args, pixel);
  } else if (args.intensity == nullptr) {
    span_loop<Arch, Out::rgba, Fused, ClampTail>(o, args, pixel);
  } else {
    span_loop<Arch, Out::both, Fused, ClampTail>(o, args, pixel);
  }
}

// The same from Prepared, for the paths that take it (the careful path, the positional kernels): the loop
// that tests the outputs per vector, two roundings per channel (the same on every ISA, as exact-ieee needs).
template <class Arch, bool ClampTail = false, class PixelFn>
SPANSHADE_INLINE void for_each_vector(const Prepared& p, const SpanArgs& args, PixelFn&& pixel) noexcept {
  for_each_vector<Arch, false, false, ClampTail>(OutputLanes<Arch>(p), args, pixel);
}
template <class Arch>
SPANSHADE_INLINE void emit(const Prepared& p, const SpanArgs& args, std::int32_t at, std::int32_t valid,
                           typename Lanes<Arch>::F intensity) noexcept {
  emit<Arch, false>(OutputLanes<Arch>(p), args, at, valid, intensity);
}

// Shades every pixel of the span with ambient only (bad input, see Span in spanshade.h). Unfused: exact-ieee
// takes this path too, and the value is the same for every method.
template <class Arch>
SPANSHADE_INLINE void shade_ambient(const Prepared& p, const SpanArgs& args) noexcept {
  const auto value = broadcast<typename Lanes<Arch>::F>(p.ambient);
  for_each_vector<Arch>(p, args, [&](typename Lanes<Arch>::F) SPANSHADE_LAMBDA_INLINE { return value; });
}
