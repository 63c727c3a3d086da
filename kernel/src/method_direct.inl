// Methods that evaluate every pixel directly from its index (no state carried along the span):
// exact-naive, exact, exact-ieee, lyon and the no-normalization floor.
// Included inside namespace spanshade::SPANSHADE_ISA_NS by kernels.hpp.

// Exact Phong in dot form: I = ambient + r sum_l max(a + i b, 0) + sum_l ks clamp((e + i f) r)^n,
// r = 1/sqrt(q0 + i (q1 + i q2)) (docs/MATH.md §5.3, Duff / Bishop-Weimer).
//   `exact`: rsqrt estimate + one Newton step on |P|^2 stored times 4 (vrsqrt_nr_quad), FMA where the ISA has
//            it; IEEE sqrt and division where that is faster (kSqrtBeatsRsqrt).
//   `exact-ieee`: IEEE sqrt and one division, no FMA: bit-identical across ISAs.
//   Spans whose |P|^2 comes near zero, or whose ends are far apart, take the vector form (see shade_exact).

// How a dot-form loop gets r = 1/|P(i)|.
enum class RFrom {
  rsqrt_nr,       // exact: hardware estimate + Newton step, or IEEE sqrt and division (kSqrtBeatsRsqrt)
  rsqrt_nr_quad,  // exact on its own setup: the same from |P|^2 stored times 4 (SetupNeeds::quad_q)
  ieee,           // exact-ieee: IEEE sqrt and division
  unit,           // floor, and adaptive's tier 0: r = 1 (adaptive folds its constant into the dot products)
};
// The mode of `exact` on the setup of kernel Arch and method M.
template <class Arch, Method M>
inline constexpr RFrom kExactMode = kQuadQ<Arch, M> ? RFrom::rsqrt_nr_quad : RFrom::rsqrt_nr;

// One span's coefficients broadcast to every lane, read once per span so that the loop keeps them in registers.
template <class Arch, Variant V>
struct Coef {
  using F = typename Lanes<Arch>::F;
  static constexpr int kLights = kOneLight<V> ? 1 : kMaxLights;
  F q0, q1, q2;
  F a[kLights], b[kLights], e[kLights], f[kLights];
};
template <class Arch, Variant V, bool Q = true, class Sh, class S>
SPANSHADE_INLINE Coef<Arch, V> coef_of(const Sh& sh, const S& s) noexcept {
  using F = typename Lanes<Arch>::F;
  Coef<Arch, V> c;
  if constexpr (Q) {
    c.q0 = broadcast<F>(s.q0());
    c.q1 = broadcast<F>(s.q1());
    c.q2 = broadcast<F>(s.q2());
  }
  for (int l = 0; l < sh.count(); ++l) {
    c.a[l] = broadcast<F>(s.a(l));
    c.b[l] = broadcast<F>(s.b(l));
    if constexpr (kSpecular<V>) {
      c.e[l] = broadcast<F>(s.e(l));
      c.f[l] = broadcast<F>(s.f(l));
    }
  }
  return c;
}

// One vector of pixels with no normalization: the dot products of the unnormalized normal as they are.
template <class Arch, Variant V, class C>
SPANSHADE_INLINE typename Lanes<Arch>::F floor_pixel(const Shading<Arch, V>& sh, const C& c,
                                                     typename Lanes<Arch>::F idx) noexcept {
  using F = typename Lanes<Arch>::F;
  return shade_unit<Arch, V, true>(sh, [&](int l, F& d, F& sp) SPANSHADE_LAMBDA_INLINE {
    d = vfma(c.b[l], idx, c.a[l]);
    if constexpr (kSpecular<V>) sp = vfma(c.f[l], idx, c.e[l]);
  });
}

// One vector of pixels of exact Phong in dot form, or with Mode = unit the floor's (adaptive's tier 0 runs it
// on dot products that already carry the span's constant).
template <class Arch, Variant V, RFrom Mode, class C>
SPANSHADE_INLINE typename Lanes<Arch>::F dot_form_pixel(const Shading<Arch, V>& sh, const C& c,
                                                        typename Lanes<Arch>::F idx) noexcept {
  using F = typename Lanes<Arch>::F;
  if constexpr (Mode == RFrom::unit) {
    return floor_pixel<Arch, V>(sh, c, idx);
  } else {
    constexpr bool kFused = Mode != RFrom::ieee;
    const F q = madd<kFused>(madd<kFused>(c.q2, idx, c.q1), idx, c.q0);
    F r;
    if constexpr (Mode == RFrom::rsqrt_nr_quad) {
      r = vrsqrt_nr_quad(q);  // q holds 4 |P|^2
    } else if constexpr (Mode == RFrom::ieee || kSqrtBeatsRsqrt<Arch>) {
      r = vdiv(sh.one, vsqrt(q));
    } else {
      r = vrsqrt_nr(q);
    }
    // The sums start from the first light's term (0 + x is an addition the compiler may not drop: -0).
    F diffuse = vmax(madd<kFused>(c.b[0], idx, c.a[0]), sh.zero);
    for (int l = 1; l < sh.count(); ++l) diffuse = diffuse + vmax(madd<kFused>(c.b[l], idx, c.a[l]), sh.zero);
    // r > 0, so max(a + i b, 0) r = max((a + i b) r, 0): one multiply for all lights.
    F sum = madd<kFused>(diffuse, r, sh.ambient);
    if constexpr (kSpecular<V>) {
      for (int l = 0; l < sh.count(); ++l)
        sum = add_specular<V, kFused>(sh, sum, madd<kFused>(c.f[l], idx, c.e[l]) * r, l);
    }
    return sum;
  }
}

template <class Arch, Variant V, RFrom Mode, bool Tight = true, class S>
SPANSHADE_INLINE void dot_form_loop(const Shading<Arch, V>& sh, const SpanArgs& args, const S& s) noexcept {
  using F = typename Lanes<Arch>::F;
  const auto c = coef_of<Arch, V, Mode != RFrom::unit>(sh, s);
  for_each_vector<Arch, Mode != RFrom::ieee, Tight, kSpecular<V>>(
      sh, args, [&](F idx) SPANSHADE_LAMBDA_INLINE { return dot_form_pixel<Arch, V, Mode>(sh, c, idx); });
}

// Mode: rsqrt_nr or rsqrt_nr_quad (`exact`, as its setup stored |P|^2), or ieee (`exact-ieee`).
template <class Arch, Variant V, RFrom Mode, bool Tight = true, class S>
SPANSHADE_INLINE void shade_exact(const Shading<Arch, V>& sh, const SpanArgs& args, const S& s) noexcept {
  if (s.near_zero()) {
    // Ends far apart or a normal passing near zero: the dot form's |P|^2 = q0 + i (q1 + i q2) cancels there
    // (0.9 LSB at 179.5 deg, hundreds near 180), and so does P = n0 + i dn itself: the careful path.
    shade_exact_careful<Arch, V>(sh.p, args, s);
  } else {
    dot_form_loop<Arch, V, Mode, Tight>(sh, args, s);
  }
}

// The paper's baseline: per pixel P = n0 + i dn, |P| by one sqrt, N = P/|P| by three divisions (spans that
// come near zero length take the careful path, as every exact method does: the baseline's own form loses
// the direction there).
template <class Arch, Variant V, bool Tight = true, class S>
SPANSHADE_INLINE void shade_exact_naive(const Shading<Arch, V>& sh, const SpanArgs& args, const S& s) noexcept {
  using F = typename Lanes<Arch>::F;
  const Prepared& p = sh.p;
  if (s.near_zero()) {
    shade_exact_careful<Arch, V>(p, args, s);
    return;
  }
  const F n0[3] = {broadcast<F>(s.n0(0)), broadcast<F>(s.n0(1)), broadcast<F>(s.n0(2))};
  const F dn[3] = {broadcast<F>(s.dn(0)), broadcast<F>(s.dn(1)), broadcast<F>(s.dn(2))};
  F ld[kMaxLights][3], hd[kMaxLights][3], kd[kMaxLights];
  for (int l = 0; l < sh.count(); ++l) {
    kd[l] = broadcast<F>(p.lights[l].kd);
    for (int c = 0; c < 3; ++c) {
      ld[l][c] = broadcast<F>(p.lights[l].l[c]);
      hd[l][c] = broadcast<F>(p.lights[l].h[c]);
    }
  }
  for_each_vector<Arch, true, Tight, kSpecular<V>>(sh, args, [&](F idx) SPANSHADE_LAMBDA_INLINE {
    const F px = n0[0] + idx * dn[0], py = n0[1] + idx * dn[1], pz = n0[2] + idx * dn[2];
    const F len = vsqrt(px * px + py * py + pz * pz);
    const auto live = len > sh.zero;
    const F safe = vselect(live, len, sh.one);
    const F nx = vselect(live, vdiv(px, safe), sh.zero);
    const F ny = vselect(live, vdiv(py, safe), sh.zero);
    const F nz = vselect(live, vdiv(pz, safe), sh.zero);
    return shade_unit<Arch, V, true>(sh, [&](int l, F& d, F& sp) SPANSHADE_LAMBDA_INLINE {
      d = kd[l] * (nx * ld[l][0] + ny * ld[l][1] + nz * ld[l][2]);
      sp = nx * hd[l][0] + ny * hd[l][1] + nz * hd[l][2];
    });
  });
}

// No normalization at all: the dot products of the unnormalized, linearly interpolated normal.
// Not a shading method (its error is unbounded); the speed floor every method is measured against.
template <class Arch, Variant V, bool Tight = true, class S>
SPANSHADE_INLINE void shade_floor(const Shading<Arch, V>& sh, const SpanArgs& args, const S& s) noexcept {
  dot_form_loop<Arch, V, RFrom::unit, Tight>(sh, args, s);
}

// Lyon-style: 1/|P| by the 3-term Taylor series about |P| = 1, r ~ (15 - 10 s + 3 s^2)/8 with s = |P|^2
// (docs/MATH.md §5.6). The direction is exactly standard Phong's; only the length is approximate. The span is
// first scaled by c = (|P(0)| |P(m)|)^(-1/2), which changes no direction and makes the end lengths
// reciprocal, so the series is expanded where it is most accurate. 15 - 10 s + 3 s^2 > 0 for every s.
// Spans that come near zero length take the careful exact path: the series diverges there (|P|^2 far from the
// ends' geometric mean), and FMA against separate roundings would split the ISAs by tens of codes there.
template <class Arch, Variant V, bool Tight = true, class S>
SPANSHADE_INLINE void shade_lyon(const Shading<Arch, V>& sh, const SpanArgs& args, const S& s) noexcept {
  using F = typename Lanes<Arch>::F;
  if (s.near_zero()) {
    shade_exact_careful<Arch, V>(sh.p, args, s);
    return;
  }
  const float c2 = 1.0f / (std::sqrt(s.q0()) * std::sqrt(s.qm()));  // c^2 = 1 / (|P(0)| |P(m)|)
  const float c = std::sqrt(c2);
  const F sq0 = broadcast<F>(c2 * s.q0()), sq1 = broadcast<F>(c2 * s.q1()), sq2 = broadcast<F>(c2 * s.q2());
  const F k2 = broadcast<F>(3.0f * c / 8.0f), k1 = broadcast<F>(-10.0f * c / 8.0f), k0 = broadcast<F>(15.0f * c / 8.0f);
  const auto co = coef_of<Arch, V, false>(sh, s);
  for_each_vector<Arch, true, Tight, kSpecular<V>>(sh, args, [&](F idx) SPANSHADE_LAMBDA_INLINE {
    const F sl = vfma(vfma(sq2, idx, sq1), idx, sq0);
    const F r = vfma(vfma(k2, sl, k1), sl, k0);  // c (15 - 10 s + 3 s^2) / 8, applied to the unscaled P
    return shade_unit<Arch, V, true>(sh, [&](int l, F& d, F& sp) SPANSHADE_LAMBDA_INLINE {
      d = vfma(co.b[l], idx, co.a[l]) * r;
      if constexpr (kSpecular<V>) sp = vfma(co.f[l], idx, co.e[l]) * r;
    });
  });
}
