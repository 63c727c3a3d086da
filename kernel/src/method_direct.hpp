// Methods that evaluate every pixel directly from its index (no state carried along the span):
// exact-naive, exact, exact-ieee, lyon and the no-normalization floor.
// Included inside namespace spanshade::SPANSHADE_ISA_NS by kernels.hpp.

// Exact Phong in dot form: I = ambient + r sum_l max(a + i b, 0) + sum_l ks clamp((e + i f) r)^n,
// r = 1/sqrt(q0 + i (q1 + i q2)) (docs/MATH.md §5.3, Duff / Bishop-Weimer).
//   Ieee = false: rsqrt estimate + one Newton step, FMA where the ISA has it (`exact`, the baseline).
//   Ieee = true:  IEEE sqrt and one division, no FMA: bit-identical across ISAs (`exact-ieee`).
//   Spans whose |P|^2 comes near zero, or whose ends are far apart, take the vector form (see shade_exact).
// Zen 4 measured: on AVX-512, IEEE sqrt + division is faster than rsqrt14 + a Newton step (its dependent
// chain of three FMAs is longer), so the fastest `exact` uses it there (spot_1k frames: 0.98 vs 1.03 ns/px).
#if SPANSHADE_ISA_SIMD
template <class Arch>
inline constexpr bool kSqrtBeatsRsqrt = std::is_base_of_v<xsimd::avx512f, Arch>;
#else
template <class Arch>
inline constexpr bool kSqrtBeatsRsqrt = false;
#endif

// How a dot-form loop gets r = 1/|P(i)|.
enum class RFrom {
  rsqrt_nr,   // exact: hardware estimate + Newton step
  ieee,       // exact-ieee: IEEE sqrt and division
  unit,       // adaptive tier 0 batches: r = 1 (the constant already folded into the dot products)
};

// Per-span coefficients, broadcast to every lane (one span per loop).
template <class Arch, class S>
struct Broadcast {
  using F = typename Lanes<Arch>::F;
  const S& s;
  F q0() const noexcept { return broadcast<F>(s.q0()); }
  F q1() const noexcept { return broadcast<F>(s.q1()); }
  F q2() const noexcept { return broadcast<F>(s.q2()); }
  F a(int l) const noexcept { return broadcast<F>(s.a(l)); }
  F b(int l) const noexcept { return broadcast<F>(s.b(l)); }
  F e(int l) const noexcept { return broadcast<F>(s.e(l)); }
  F f(int l) const noexcept { return broadcast<F>(s.f(l)); }
  F a2(int l) const noexcept { return broadcast<F>(s.a2(l)); }
  F e2(int l) const noexcept { return broadcast<F>(s.e2(l)); }
};

// One vector of pixels with no normalization: the dot products of the unnormalized normal as they are.
template <class Arch, Variant V, class Coef>
SPANSHADE_INLINE typename Lanes<Arch>::F floor_pixel(const Prepared& p, const Coef& c, typename Lanes<Arch>::F idx) noexcept {
  using F = typename Lanes<Arch>::F;
  return shade_unit<Arch, V>(p, [&](int l, F& d, F& sp) SPANSHADE_LAMBDA_INLINE {
    d = vfma(c.b(l), idx, c.a(l));
    sp = vfma(c.f(l), idx, c.e(l));
  });
}

// adaptive tier 1 (and tier 0 in mixed batches): the normalized dot products as quadratics in i, fitted
// through three normalized nodes by classify_lanes; no per-pixel normalization. Summed as floor_pixel sums:
// with a2 = e2 = 0 (tier 0) fma(0, i, b) = b exactly, so a span shades to the same bits in a batch of tier-0
// spans (floor_pixel) and in a mixed one (this loop): shade_spans() == shade_span() (found by the fuzzer).
template <class Arch, Variant V, class Coef>
SPANSHADE_INLINE typename Lanes<Arch>::F fitted_pixel(const Prepared& p, const Coef& c, typename Lanes<Arch>::F idx) noexcept {
  using F = typename Lanes<Arch>::F;
  return shade_unit<Arch, V>(p, [&](int l, F& d, F& sp) SPANSHADE_LAMBDA_INLINE {
    d = vfma(vfma(c.a2(l), idx, c.b(l)), idx, c.a(l));
    sp = vfma(vfma(c.e2(l), idx, c.f(l)), idx, c.e(l));
  });
}

// One vector of pixels of exact Phong in dot form (or, with Mode = unit, adaptive's tier-0 batches: the
// floor's pixels on dot products that already carry the span's constant).
template <class Arch, Variant V, RFrom Mode, class Coef>
SPANSHADE_INLINE typename Lanes<Arch>::F dot_form_pixel(const Prepared& p, const Coef& c, typename Lanes<Arch>::F idx) noexcept {
  using F = typename Lanes<Arch>::F;
  if constexpr (Mode == RFrom::unit) {
    return floor_pixel<Arch, V>(p, c, idx);
  } else {
    constexpr bool Ieee = Mode == RFrom::ieee || kSqrtBeatsRsqrt<Arch>;
    const auto madd = [](F x, F y, F z) SPANSHADE_LAMBDA_INLINE { return Ieee ? x * y + z : vfma(x, y, z); };
    const F q = madd(madd(c.q2(), idx, c.q1()), idx, c.q0());
    const F r = Ieee ? vdiv(broadcast<F>(1.0f), vsqrt(q)) : vrsqrt_nr(q);
    // The sums start from the first light's term (0 + x is an addition the compiler may not drop: -0).
    F diffuse = vmax(madd(c.b(0), idx, c.a(0)), broadcast<F>(0.0f));
    F spec = broadcast<F>(0.0f);
    if constexpr (kSpecular<V>) spec = specular_term<V>(p, madd(c.f(0), idx, c.e(0)) * r, p.lights[0].ks);
    for (int l = 1; l < light_count<V>(p); ++l) {
      diffuse = diffuse + vmax(madd(c.b(l), idx, c.a(l)), broadcast<F>(0.0f));
      if constexpr (kSpecular<V>) spec = spec + specular_term<V>(p, madd(c.f(l), idx, c.e(l)) * r, p.lights[l].ks);
    }
    // r > 0, so max(a + i b, 0) r = max((a + i b) r, 0): one multiply for all lights.
    const F lit = madd(diffuse, r, broadcast<F>(p.ambient));
    if constexpr (kSpecular<V>) {
      return lit + spec;
    } else {
      return lit;
    }
  }
}

template <class Arch, Variant V, class S>
SPANSHADE_INLINE void fitted_loop(const Prepared& p, const SpanArgs& args, const S& s) noexcept {
  using F = typename Lanes<Arch>::F;
  const Broadcast<Arch, S> c{s};
  for_each_vector<Arch>(p, args, [&](F idx) SPANSHADE_LAMBDA_INLINE { return fitted_pixel<Arch, V>(p, c, idx); });
}

template <class Arch, Variant V, RFrom Mode, class S>
SPANSHADE_INLINE void dot_form_loop(const Prepared& p, const SpanArgs& args, const S& s) noexcept {
  using F = typename Lanes<Arch>::F;
  const Broadcast<Arch, S> c{s};
  for_each_vector<Arch>(p, args, [&](F idx) SPANSHADE_LAMBDA_INLINE { return dot_form_pixel<Arch, V, Mode>(p, c, idx); });
}

template <class Arch, Variant V, bool Ieee, class S>
SPANSHADE_INLINE void shade_exact(const Prepared& p, const SpanArgs& args, const S& s) noexcept {
  constexpr RFrom mode = Ieee ? RFrom::ieee : RFrom::rsqrt_nr;
  if (s.near_zero()) {
    // Ends far apart or a normal passing near zero: the dot form's |P|^2 = q0 + i (q1 + i q2) cancels there
    // (0.9 LSB at 179.5 deg, hundreds near 180), and so does P = n0 + i dn itself: the careful path.
    shade_exact_careful<Arch, V>(p, args, s);
  } else {
    dot_form_loop<Arch, V, mode>(p, args, s);
  }
}

// The paper's baseline: per pixel P = n0 + i dn, |P| by one sqrt, N = P/|P| by three divisions (spans that
// come near zero length take the careful path, as every exact method does: the baseline's own form loses
// the direction there).
template <class Arch, Variant V, class S>
SPANSHADE_INLINE void shade_exact_naive(const Prepared& p, const SpanArgs& args, const S& s) noexcept {
  using F = typename Lanes<Arch>::F;
  if (s.near_zero()) {
    shade_exact_careful<Arch, V>(p, args, s);
    return;
  }
  for_each_vector<Arch>(p, args, [&](F idx) SPANSHADE_LAMBDA_INLINE {
    const F px = broadcast<F>(s.n0(0)) + idx * broadcast<F>(s.dn(0));
    const F py = broadcast<F>(s.n0(1)) + idx * broadcast<F>(s.dn(1));
    const F pz = broadcast<F>(s.n0(2)) + idx * broadcast<F>(s.dn(2));
    const F len = vsqrt(px * px + py * py + pz * pz);
    const auto live = len > broadcast<F>(0.0f);
    const F safe = vselect(live, len, broadcast<F>(1.0f));
    const F nx = vselect(live, vdiv(px, safe), broadcast<F>(0.0f));
    const F ny = vselect(live, vdiv(py, safe), broadcast<F>(0.0f));
    const F nz = vselect(live, vdiv(pz, safe), broadcast<F>(0.0f));
    return shade_unit<Arch, V>(p, [&](int l, F& d, F& sp) SPANSHADE_LAMBDA_INLINE {
      const detail::PreparedLight& L = p.lights[l];
      d = broadcast<F>(L.kd) * (nx * broadcast<F>(L.l[0]) + ny * broadcast<F>(L.l[1]) + nz * broadcast<F>(L.l[2]));
      sp = nx * broadcast<F>(L.h[0]) + ny * broadcast<F>(L.h[1]) + nz * broadcast<F>(L.h[2]);
    });
  });
}

// No normalization at all: the dot products of the unnormalized, linearly interpolated normal.
// Not a shading method (its error is unbounded); the speed floor every method is measured against.
template <class Arch, Variant V, class S>
SPANSHADE_INLINE void shade_floor(const Prepared& p, const SpanArgs& args, const S& s) noexcept {
  using F = typename Lanes<Arch>::F;
  const Broadcast<Arch, S> c{s};
  for_each_vector<Arch>(p, args, [&](F idx) SPANSHADE_LAMBDA_INLINE { return floor_pixel<Arch, V>(p, c, idx); });
}

// Lyon-style: 1/|P| by the 3-term Taylor series about |P| = 1, r ~ (15 - 10 s + 3 s^2)/8 with s = |P|^2
// (docs/MATH.md §5.6). The direction is exactly standard Phong's; only the length is approximate. The span is
// first scaled by c = (|P(0)| |P(m)|)^(-1/2), which changes no direction and makes the end lengths
// reciprocal, so the series is expanded where it is most accurate. 15 - 10 s + 3 s^2 > 0 for every s.
// Spans that come near zero length take the careful exact path: the series diverges there (|P|^2 far from the
// ends' geometric mean), and FMA against separate roundings split the ISAs by 37 codes (issue 14 item 9).
template <class Arch, Variant V, class S>
SPANSHADE_INLINE void shade_lyon(const Prepared& p, const SpanArgs& args, const S& s) noexcept {
  using F = typename Lanes<Arch>::F;
  if (s.near_zero()) {
    shade_exact_careful<Arch, V>(p, args, s);
    return;
  }
  const float c2 = 1.0f / (std::sqrt(s.q0()) * std::sqrt(s.qm()));  // c^2 = 1 / (|P(0)| |P(m)|)
  const float c = std::sqrt(c2);
  const F sq0 = broadcast<F>(c2 * s.q0()), sq1 = broadcast<F>(c2 * s.q1()), sq2 = broadcast<F>(c2 * s.q2());
  const F k2 = broadcast<F>(3.0f * c / 8.0f), k1 = broadcast<F>(-10.0f * c / 8.0f),
          k0 = broadcast<F>(15.0f * c / 8.0f);
  for_each_vector<Arch>(p, args, [&](F idx) SPANSHADE_LAMBDA_INLINE {
    const F sl = vfma(vfma(sq2, idx, sq1), idx, sq0);
    const F r = vfma(vfma(k2, sl, k1), sl, k0);  // c (15 - 10 s + 3 s^2) / 8, applied to the unscaled P
    return shade_unit<Arch, V>(p, [&](int l, F& d, F& sp) SPANSHADE_LAMBDA_INLINE {
      d = vfma(broadcast<F>(s.b(l)), idx, broadcast<F>(s.a(l))) * r;
      sp = vfma(broadcast<F>(s.f(l)), idx, broadcast<F>(s.e(l))) * r;
    });
  });
}
