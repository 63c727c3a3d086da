// The terms every method sums per pixel, written once over lane type F: the clamps of the dot products, the
// specular power and the sum over lights (unclamped: the output stage clamps, the rgba channels after the
// colour), with their constants taken from Prepared once per kernel call (Shading).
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

// x^n for x in [0, 1] and integer n >= 0, by repeated squaring (n = 32: five multiplies). For the per-batch
// bounds; the pixels use power() below.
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

// An integer exponent n = odd 2^squarings with `odd` odd (n = 0: odd 0), split once per kernel call. The pixels
// square by a jump into a straight run of multiplies (one predicted indirect branch per vector instead of a
// loop's branch per bit, which measured as costly as the rest of a specular pixel): exponents that are powers
// of two take no other branch.
struct PowerPlan {
  std::int32_t odd, squarings;
  explicit PowerPlan(std::int32_t n) noexcept
      : odd(n > 0 ? n >> __builtin_ctz(static_cast<unsigned>(n)) : 0),
        squarings(n > 0 ? __builtin_ctz(static_cast<unsigned>(n)) : 0) {}
};
static_assert(kMaxExponent <= 4096.0f, "power() squares at most 12 times");

template <class F>
SPANSHADE_INLINE F power(F x, const PowerPlan& plan) noexcept {
  if (__builtin_expect(plan.odd != 1, 0)) x = pow_int(x, plan.odd);  // odd 0: x^0 = 1
  switch (plan.squarings) {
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

// x^n for x in [0, 1] and real n > 0: exp(n log x), with 0^n = 0.
inline float pow_general(float x, float n) noexcept { return x > 0.0f ? std::exp(n * std::log(x)) : 0.0f; }
#if SPANSHADE_ISA_SIMD
template <class A>
SPANSHADE_INLINE FB<A> pow_general(FB<A> x, float n) noexcept {
  const FB<A> safe = xsimd::max(x, FB<A>(1e-30f));
  return xsimd::select(x > FB<A>(0.0f), xsimd::exp(FB<A>(n) * xsimd::log(safe)), FB<A>(0.0f));
}
#endif

// a b + c: one rounding (FMA, where the ISA has it) unless the method must round the same on every ISA
// (exact-ieee: Fused = false, two roundings everywhere).
template <bool Fused, class F>
SPANSHADE_INLINE F madd(F a, F b, F c) noexcept {
  if constexpr (Fused) {
    return vfma(a, b, c);
  } else {
    return a * b + c;
  }
}

// The output stage's constants (output_stage.inl), as lanes: 255 c per channel and what rgba_of rounds with.
template <class Arch>
struct OutputLanes {
  using F = typename Lanes<Arch>::F;
  F zero, one;
  F red, green, blue;
  F round, round_alpha;            // 2^23, and 2^23 + 0xFF00 for blue (its bits 8-15 become alpha)
  F full, round_full, full_alpha;  // 255, the top of a channel, and 2^23 + 255, 2^23 + 0xFF00 + 255 (fused)
  F top;                           // the float output's clamp (Prepared::top)
  std::uint32_t keep;              // Prepared::rgba_keep
  SPANSHADE_INLINE explicit OutputLanes(const Prepared& p) noexcept
      : zero(broadcast<F>(0.0f)),
        one(broadcast<F>(1.0f)),
        red(broadcast<F>(p.colour[0] * 255.0f)),
        green(broadcast<F>(p.colour[1] * 255.0f)),
        blue(broadcast<F>(p.colour[2] * 255.0f)),
        round(broadcast<F>(8388608.0f)),
        round_alpha(broadcast<F>(8388608.0f + 65280.0f)),
        full(broadcast<F>(255.0f)),
        round_full(broadcast<F>(8388608.0f + 255.0f)),
        full_alpha(broadcast<F>(8388608.0f + 65280.0f + 255.0f)),
        top(broadcast<F>(p.top)),
        keep(p.rgba_keep) {}
};

// What the pixel loops read of Prepared, as lanes, set once per kernel call: read from Prepared inside a loop,
// each would be loaded again after every store (an output pointer may point anywhere).
template <class Arch, Variant V>
struct Shading : OutputLanes<Arch> {
  using F = typename Lanes<Arch>::F;
  const Prepared& p;  // everything else, for the per-span and per-batch work
  int lights;         // light_count<V>(p); read through count(), a constant for the one-light variants
  F ambient;
  F ks[kMaxLights];
  PowerPlan plan;
  float exponent;
  SPANSHADE_INLINE explicit Shading(const Prepared& prepared) noexcept
      : OutputLanes<Arch>(prepared),
        p(prepared),
        lights(light_count<V>(prepared)),
        ambient(broadcast<F>(prepared.ambient)),
        plan(prepared.int_exponent),
        exponent(prepared.exponent) {
    for (int l = 0; l < kMaxLights; ++l) ks[l] = broadcast<F>(l < prepared.light_count ? prepared.lights[l].ks : 0.0f);
  }
  SPANSHADE_INLINE int count() const noexcept {
    if constexpr (kOneLight<V>) {
      return 1;
    } else {
      return lights;
    }
  }
};

// The specular term of light l added to sum: sum + ks clamp(s, 0, 1)^n.
template <Variant V, bool Fused, class Sh, class F>
SPANSHADE_INLINE F add_specular(const Sh& sh, F sum, F s, int l) noexcept {
  const F c = vmin(vmax(s, sh.zero), sh.one);  // value first: maxps scrubs NaN
  if constexpr (kIntExponent<V>) {
    return madd<Fused>(sh.ks[l], power(c, sh.plan), sum);
  } else {
    return madd<Fused>(sh.ks[l], pow_general(c, sh.exponent), sum);
  }
}

// Unclamped intensity from unit-normal dot products (r = 1) given per light: d = kd L.N, s = H.N.
// Used by the methods whose normals are already unit (or deliberately not normalized).
template <class Arch, Variant V, bool Fused, class DotFn>
SPANSHADE_INLINE typename Lanes<Arch>::F shade_unit(const Shading<Arch, V>& sh, DotFn&& dots) noexcept {
  using F = typename Lanes<Arch>::F;
  F sum = sh.ambient;
  for (int l = 0; l < sh.count(); ++l) {
    F d, s;
    dots(l, d, s);
    sum = sum + vmax(d, sh.zero);
    if constexpr (kSpecular<V>) sum = add_specular<V, Fused>(sh, sum, s, l);
  }
  return sum;
}

// The same from Prepared, for the paths that take it per pixel (the careful path, the positional kernels):
// two roundings, the same on every ISA, as exact-ieee needs there.
template <class Arch, Variant V, class DotFn>
SPANSHADE_INLINE typename Lanes<Arch>::F shade_unit(const Prepared& p, DotFn&& dots) noexcept {
  return shade_unit<Arch, V, false>(Shading<Arch, V>(p), dots);
}
template <Variant V, class F>
SPANSHADE_INLINE F specular_term(const Prepared& p, F s, float ks) noexcept {
  const F c = vmin(vmax(s, broadcast<F>(0.0f)), broadcast<F>(1.0f));  // value first: maxps scrubs NaN
  if constexpr (kIntExponent<V>) {
    return broadcast<F>(ks) * power(c, PowerPlan(p.int_exponent));
  } else {
    return broadcast<F>(ks) * pow_general(c, p.exponent);
  }
}
