// `adaptive`: normalize only where the tolerance says it matters. Decided per span, in SIMD lanes across
// the batch of spans (classify_lanes), from the span's own residual:
//   tier 0: the span's P(i) = n0 + i dn has exactly standard Phong's direction, so only its length matters.
//           If |P| varies little enough over the span (value-aware: weighted by the largest N.L and
//           (N.H)^n the span can reach), one constant s ~ 1/|P| folded into the dot products replaces the
//           normalization: the pixels cost what the no-normalization floor costs.
//   tier 1: otherwise normalize at three nodes only, the span's ends and its midpoint (one level of the
//           paper's bisection), and fill each normalized dot product kd L.N and H.N between them with the
//           quadratic through the three: one more FMA per dot product and pixel than the floor, no per-pixel
//           normalization. Along the span N = P/|P| runs along a great circle, N.L = R cos(phi - phi0)
//           with tan phi = k (i - i*), k = |dn| / (distance from 0 to the line P(i)) = |dn|^2 / |n0 x dn|;
//           |d^3/di^3| <= 4.95 R k^3 (from phi' = k cos^2 phi), so the quadratic through i = 0, m/2, m errs
//           by at most m^3 4.95 R k^3 / (72 sqrt 3) = 0.0397 R (m k)^3, R = kd |L in the arc's plane| (N.L)
//           or |H in the arc's plane| (N.H).
//   tier 2: otherwise long spans take the paper's bisection, short ones exact per-pixel shading.
// Both residual tests are bounds on the error against float64 standard Phong, so max error <= tolerance.
//
// The paper's bisection, for long spans (tier 2), with docs/MATH.md's corrections (§4):
//   1. normalize the ends; fall back to exact where the arc is not worth following: psi > 45 deg, or the
//      slerp/Phong gap plus the end-length term exceeds its share of the tolerance (docs/MATH.md §3.2-§3.3, §4.3);
//   2. pick the stop level j: the first with d_(j+1) = 1 - cos(psi/2^(j+1)) <= d_max, by comparing
//      1 - cos psi = |Nb - Na|^2 / 2 with precomputed thresholds (no sqrt chain, no cancellation),
//      bounded by j <= min(13, ceil(log2 m)); no such j: exact;
//   3. bisect to level j with z <- sqrt(2 + z), one 1/z per level (formula (1));
//   4. inside each segment the unnormalized normal is linear, so the unclamped dot products are too:
//      each pixel is B + p G per dot product (one FMA), clamped after interpolation (docs/MATH.md §4.4-§4.5).
// The error against float64 standard Phong is then within tolerance_lsb (prepare() splits the budget).
// Included inside namespace spanshade::SPANSHADE_ISA_NS by kernels.hpp.

// adaptive's batch: the common setup and what classify_lanes decides for each span.
struct AdaptiveBatch : SpanBatch {
  alignas(64) std::int32_t tier[kBatch];  // which normalization each span needs
  alignas(64) float fit_error[kBatch];    // tier 1's error bound for the whole span (it scales with length^3)
  alignas(64) float a2[kMaxLights][kBatch],
      e2[kMaxLights][kBatch];  // tiers 0-1: kd L.N ~ a + i (b + i a2), likewise H.N
};
// One span of an AdaptiveBatch: SpanSetup's accessors and the tier's. adaptive's spans are always lanes of an
// AdaptiveBatch (kernels.hpp's BatchOf), so the downcast in fits() is to the batch's own type.
struct AdaptiveSpan : SpanSetup {
  const AdaptiveBatch& fits() const noexcept { return static_cast<const AdaptiveBatch&>(batch); }
  int tier() const noexcept { return fits().tier[k]; }
  float fit_error() const noexcept { return fits().fit_error[k]; }
  float a2(int l) const noexcept { return fits().a2[l][k]; }
  float e2(int l) const noexcept { return fits().e2[l][k]; }
};

// Tiers 0-1 of one span, broadcast: the dot products' quadratics kd L.N ~ a + i (b + i a2), likewise H.N.
template <class Arch, Variant V>
struct FitCoef : Coef<Arch, V> {
  typename Lanes<Arch>::F a2[Coef<Arch, V>::kLights], e2[Coef<Arch, V>::kLights];
};
template <class Arch, Variant V, class Sh, class S>
SPANSHADE_INLINE FitCoef<Arch, V> fit_coef_of(const Sh& sh, const S& s) noexcept {
  using F = typename Lanes<Arch>::F;
  FitCoef<Arch, V> c;
  for (int l = 0; l < sh.count(); ++l) {
    c.a[l] = broadcast<F>(s.a(l));
    c.b[l] = broadcast<F>(s.b(l));
    c.a2[l] = broadcast<F>(s.a2(l));
    if constexpr (kSpecular<V>) {
      c.e[l] = broadcast<F>(s.e(l));
      c.f[l] = broadcast<F>(s.f(l));
      c.e2[l] = broadcast<F>(s.e2(l));
    }
  }
  return c;
}

// Tier 1 (and tier 0 in mixed batches): the normalized dot products as quadratics in i, fitted
// through three normalized nodes by classify_lanes; no per-pixel normalization. Summed as floor_pixel sums:
// with a2 = e2 = 0 (tier 0) fma(0, i, b) = b exactly, so a span shades to the same bits in a batch of tier-0
// spans (floor_pixel) and in a mixed one (this loop): shade_spans() == shade_span().
template <class Arch, Variant V, class C>
SPANSHADE_INLINE typename Lanes<Arch>::F fitted_pixel(const Shading<Arch, V>& sh, const C& c,
                                                      typename Lanes<Arch>::F idx) noexcept {
  using F = typename Lanes<Arch>::F;
  return shade_unit<Arch, V, true>(sh, [&](int l, F& d, F& sp) SPANSHADE_LAMBDA_INLINE {
    d = vfma(vfma(c.a2[l], idx, c.b[l]), idx, c.a[l]);
    if constexpr (kSpecular<V>) sp = vfma(vfma(c.e2[l], idx, c.f[l]), idx, c.e[l]);
  });
}

// The same for coefficients read through accessors (c.a(l), ...: the positional kernels' PosFitCoef), unfused.
template <class Arch, Variant V, class Acc>
SPANSHADE_INLINE typename Lanes<Arch>::F fitted_pixel(const Prepared& p, const Acc& c,
                                                      typename Lanes<Arch>::F idx) noexcept {
  using F = typename Lanes<Arch>::F;
  return shade_unit<Arch, V>(p, [&](int l, F& d, F& sp) SPANSHADE_LAMBDA_INLINE {
    d = vfma(vfma(c.a2(l), idx, c.b(l)), idx, c.a(l));
    sp = vfma(vfma(c.e2(l), idx, c.f(l)), idx, c.e(l));
  });
}

template <class Arch, Variant V, bool Tight = true, class S>
SPANSHADE_INLINE void fitted_loop(const Shading<Arch, V>& sh, const SpanArgs& args, const S& s) noexcept {
  using F = typename Lanes<Arch>::F;
  const auto c = fit_coef_of<Arch, V>(sh, s);
  for_each_vector<Arch, true, Tight, kSpecular<V>>(
      sh, args, [&](F idx) SPANSHADE_LAMBDA_INLINE { return fitted_pixel<Arch, V>(sh, c, idx); });
}

// Tier 1's fit bound per unit amplitude R and per (m k)^3 (docs/MATH.md §5.9): the quadratic through
// i = 0, m/2, m errs by at most m^3 max|f'''| / (72 sqrt 3), and |f'''| <= 4.95 R k^3: 4.95 / (72 sqrt 3) = 0.039693,
// rounded up in the last digit kept. The triangle kernel's tier 1 (triangle_kernel.inl) uses the same bound.
inline constexpr float kFitCubic = 0.0397f;
static_assert(kFitCubic * 72.0f * 1.7320508f >= 4.95f, "kFitCubic below 4.95 / (72 sqrt 3)");
// Added to each bound of classify_lanes (tier 0's e0, the fit's delta, the amplitude R, the arc's top), all of
// order 1 and each a handful of float32 operations on Newton-refined estimates (~2e-7 relative): several
// times their rounding.
inline constexpr float kBoundMargin = 1e-6f;
// The amplitude R = sqrt(1 - (D.w)^2) of a light or half vector D: 1 - (D.w)^2 carries a few 1e-7 of rounding
// (D.w from a float cross product and an estimate of 1/|n0 x dn|), so where it is near 0 its root alone could
// come out 0 for a true R of ~5e-4, and kd R would then bound nothing at a large kd. Added under the root, it
// keeps R an upper bound (R >= 1e-3: such a light's share of the fit error is still tiny).
inline constexpr float kAmplitudeRounding = 1e-6f;
// slerp vs nlerp of unit ends: the gap psi^3 / (36 sqrt 3) is the leading term; the exact maximum is at most
// 1.032 times it up to psi = 45 deg (docs/MATH.md §3.2's sweep), so 1.05 bounds it there.
inline constexpr float kSlerpGapSlack = 1.05f;
// tan(22.5 deg): tier 2 bisects only arcs of at most 45 deg (wider ones are shaded exact).
inline constexpr float kMaxTanHalfArc = 0.41421356f;

// Upper bound on the direction gap (rad) between the method's arc and standard Phong for this span.
//   slerp vs nlerp of unit ends: <= 1.05 psi^3 / (36 sqrt 3) for psi <= 45 deg (docs/MATH.md §3.2, with margin);
//   unit ends vs unnormalized ends: <= 2 tan(psi/2) |sqrt(rho) - 1| / (sqrt(rho) + 1), rho = |P(m)| / |P(0)|
//   (the largest parameter shift between the two nlerps times the largest angular speed of nlerp).
// psi is bounded above by 2 tan(psi/2), which needs no trigonometry.
inline float arc_gap_bound(const SpanSetup& s, float tan_half) noexcept {
  const float psi_up = 2.0f * tan_half;
  const float slerp_gap = kSlerpGapSlack * psi_up * psi_up * psi_up * (1.0f / (36.0f * 1.7320508f));
  const float root_rho = std::sqrt(std::sqrt(s.qm() / s.q0()));
  const float shift = std::fabs(root_rho - 1.0f) / (root_rho + 1.0f);
  return slerp_gap + psi_up * shift;
}

// Spans shorter than this never bisect: on SIMD, exact pixels beat segment setup (docs/MATH.md §8, break-even).
inline constexpr std::int32_t kBisectMinPixels = 128;

// Below this, exact shading beats the segments' scalar node chain (measured on AVX-512: 64 px at psi 30 deg
// 0.45x exact, 256 px 0.80x, 512 px about even, 2048 px 1.29x).
inline constexpr std::int32_t kSegmentMinPixels = 512;

// 1 for lanes whose setup state is not kSpanOk, else 0.
template <class Arch>
SPANSHADE_INLINE typename Lanes<Arch>::F state_of(const SpanBatch& s, int v) noexcept {
#if SPANSHADE_ISA_SIMD
  using F = typename Lanes<Arch>::F;
  const auto codes = xsimd::to_float(Lanes<Arch>::I::load_unaligned(&s.state[v]));
  return xsimd::select(codes == F(0.0f), F(0.0f), F(1.0f));
#else
  return s.state[v] == kSpanOk ? 0.0f : 1.0f;
#endif
}

// The tier of lanes [v, v + W) of the batch and the constants the tier needs (see the top of this file).
// Careful: the batch went through careful_setup, whose lanes not in state kSpanOk keep the guarded exact path.
template <class Arch, Variant V, bool Careful>
inline void classify_lanes(const Prepared& p, AdaptiveBatch& s, int v) noexcept {
  using F = typename Lanes<Arch>::F;
  const F zero = broadcast<F>(0.0f), one = broadcast<F>(1.0f), half = broadcast<F>(0.5f);
  // The bounds below take fourth powers of the normals (q1^2, q2^2, |n0 x dn|^2) and compare with fixed floors,
  // so they are computed on the span scaled by an exact power of two per lane (pow2_scale_for: |P|^2 into
  // [2^-8, 2^8); 1 at unit scale). Unscaled, spans the setup does not rescale (largest component in
  // [2^-40, 2^40]) would leave float range here: at |n| ~ 2^-30 the cross product's floor would hide the span's
  // curvature and tier 1 would pass spans it should not (a test in test_contracts.cpp shades such spans).
  const F shrink = pow2_scale_for(vmax(vload_lanes<Arch>(&s.q0[v]), vload_lanes<Arch>(&s.qm[v])));
  const F shrink2 = shrink * shrink;  // the same for |P|^2
  const F q0 = vload_lanes<Arch>(&s.q0[v]) * shrink2, q1 = vload_lanes<Arch>(&s.q1[v]) * shrink2;
  const F q2 = vload_lanes<Arch>(&s.q2[v]) * shrink2, qm = vload_lanes<Arch>(&s.qm[v]) * shrink2;
  const F mf = vload_lanes<Arch>(&s.mf[v]);
  // Range of |P|^2 over the span: the ends, or the vertex of the convex quadratic when it lies inside.
  // Estimates with one Newton step (rcp, rsqrt: ~2e-7 relative) instead of IEEE sqrt and division: this runs
  // for every span, and the bounds below round them up (kEstimateRoundUp, kBoundMargin).
  const F qmax = vmax(q0, qm);
  const auto inside = (q1 < zero) & ((zero - q1) < broadcast<F>(2.0f) * q2 * mf);
  const F qvertex = q0 - q1 * q1 * vrcp_nr(vmax(broadcast<F>(4.0f) * q2, broadcast<F>(kSquareFloor)));
  const F qmin = vmax(vselect(inside, qvertex, vmin(q0, qm)), broadcast<F>(kSquareFloor));
  const F inv_rmin = vrsqrt_nr(qmin) * broadcast<F>(kEstimateRoundUp);
  // With s = sqrt(2 / (qmin + qmax)), x = s^2 |P|^2 lies in [1 - w, 1 + w], w = (qmax - qmin) / (qmax + qmin).
  //   tier 0, r = s:                 |sqrt(x) - 1| <= w / (2 - w) <= w (1 + w) / 2   (w <= 1/2; wider: e0 = 1)
  const F inv_sum = vrcp_nr(qmin + qmax);
  const F w_raw = (qmax - qmin) * inv_sum * broadcast<F>(kEstimateRoundUp);
  const F w = vmin(w_raw, half);
  const F e0 = vselect(w_raw < half, half * w * (one + w) + broadcast<F>(kBoundMargin), one);
  // Tier 1's bound (see the top of this file): (m k)^2 = m^2 |dn|^4 / |n0 x dn|^2, from the components (the
  // dot form 4 q0 q2 - q1^2 would cancel exactly where it matters).
  F n0[3], dn[3];
  for (int c = 0; c < 3; ++c) {
    n0[c] = vload_lanes<Arch>(&s.n0[c][v]) * shrink;
    dn[c] = vload_lanes<Arch>(&s.dn[c][v]) * shrink;
  }
  const F cx = n0[1] * dn[2] - n0[2] * dn[1], cy = n0[2] * dn[0] - n0[0] * dn[2], cz = n0[0] * dn[1] - n0[1] * dn[0];
  const F cross2 = vmax(cx * cx + cy * cy + cz * cz, broadcast<F>(kSquareFloor));
  const F mk2 = mf * mf * q2 * q2 * vrcp_nr(cross2) * broadcast<F>(kEstimateRoundUp);
  const F delta = broadcast<F>(kFitCubic) * mk2 * vsqrt(mk2) + broadcast<F>(kBoundMargin);  // per unit amplitude R
  // R of a direction D is its amplitude in the plane of the span's great circle: sqrt(1 - (D.w)^2) for the
  // plane's unit normal w = (n0 x dn) / |n0 x dn| (a light seen edge-on by the span's arc varies little).
  const F inv_cross2 = vrcp_nr(cross2);
  const auto amplitude = [&](const float* d) SPANSHADE_LAMBDA_INLINE {
    const F dw = broadcast<F>(d[0]) * cx + broadcast<F>(d[1]) * cy + broadcast<F>(d[2]) * cz;
    return vsqrt(vmax(one - dw * dw * inv_cross2, zero) + broadcast<F>(kAmplitudeRounding)) *
               broadcast<F>(kEstimateRoundUp) +
           broadcast<F>(kBoundMargin);
  };
  // Early rejection, before the nodes and the specular terms: both bounds below are sums of non-negative terms,
  // and rounded addition is monotone, so where the diffuse terms alone exceed the budget in both, the full sums
  // do too and the span is tier 2 (the same tier as without this test). Spans of kSegmentMinPixels or more
  // need the full fit_error (shade_segments), so they never take it. On strongly curved spans this skips most
  // of the classification (docs/EXPERIMENTS.md 23).
  const F budget = broadcast<F>(p.budget);
  const F e0_eff = vmin(e0, one);
  {
    F tier0_diffuse = zero, fit_diffuse = zero;
    for (int l = 0; l < light_count<V>(p); ++l) {
      const F a = vload_lanes<Arch>(&s.a[l][v]) * shrink, b = vload_lanes<Arch>(&s.b[l][v]) * shrink;
      tier0_diffuse = tier0_diffuse + vmax(zero, vmax(a, a + mf * b)) * inv_rmin * e0_eff;
      fit_diffuse = fit_diffuse + broadcast<F>(p.lights[l].kd) * amplitude(p.lights[l].l) * delta;
    }
    const auto rejected = (tier0_diffuse > budget) & (fit_diffuse > budget) &
                          (mf < broadcast<F>(static_cast<float>(kSegmentMinPixels - 1)));
    if (!any_lane(vselect(rejected, zero, one) > zero)) {
      for (int l = 0; l < light_count<V>(p); ++l) {
        vstore(&s.a2[l][v], zero);
        if constexpr (kSpecular<V>) vstore(&s.e2[l][v], zero);
      }
      vstore(&s.fit_error[v], fit_diffuse);  // a lower bound: no span that reads it (shade_segments) gets here
      store_codes<Arch>(&s.tier[v], broadcast<F>(2.0f));
      return;
    }
  }
  // Tier 1 nodes: 1/|P| at i = 0, m/2, m.
  const F hm = half * mf;
  const F r0 = vrsqrt_nr(q0), rh = vrsqrt_nr(q0 + hm * (q1 + hm * q2)), rm = vrsqrt_nr(qm);
  // The largest N.H over the span, two bounds (both hold; the smaller is kept):
  //   max(e, e + m f) / rmin: the linear dot product of P over its shortest length;
  //   the larger normalized end + theta^2 / 8: N.H = R cos(phi - phi0) along the arc (R <= 1), whose peak
  //   lies within theta / 2 of an end, and 1 - cos(theta / 2) <= theta^2 / 8, theta <= m k.
  // The second is what lets specular spans near a highlight take tier 1 (without it about half the pixels of
  // specular frames were shaded exact: docs/EXPERIMENTS.md 7.2).
  const F arc_rise = broadcast<F>(0.125f) * mk2;
  const auto top_of = [&](F e, F f) SPANSHADE_LAMBDA_INLINE {
    const F linear = vmax(e, e + mf * f) * inv_rmin;
    const F arc = vmax(e * r0, (e + mf * f) * rm) + arc_rise + broadcast<F>(kBoundMargin);
    return vmin(one, vmax(zero, vmin(arc, linear)));  // min's second operand on NaN: a node's NaN keeps the first
  };
  // Tier 0's error for a relative length error within +-e0: diffuse lit e0, with kd (N.L)+ <= max(0, a, a + m b)
  // / rmin over the span (a + i b is linear); specular, for N.H = x <= top and y in [x (1 - e0), x (1 + e0)]
  // clamped to [0, 1]: |y^n - x^n| <= min(1, top (1 + e0))^n min(1, n e0) (n >= 1; 0 for n = 0). Written as one
  // power, never as top^n ((1 + e0)^n - 1): at n = 4096 top^n underflows to 0 while the growth is huge, and
  // 0 * huge would let a span take tier 0 next to a highlight.
  F tier0_error = zero;
  for (int l = 0; l < light_count<V>(p); ++l) {
    const F a = vload_lanes<Arch>(&s.a[l][v]) * shrink, b = vload_lanes<Arch>(&s.b[l][v]) * shrink;
    tier0_error = tier0_error + vmax(zero, vmax(a, a + mf * b)) * inv_rmin * e0_eff;
    if constexpr (kSpecular<V>) {
      const F e = vload_lanes<Arch>(&s.e[l][v]) * shrink, f = vload_lanes<Arch>(&s.f[l][v]) * shrink;
      const F reach = vmin(one, top_of(e, f) * (one + e0_eff));
      const F reach_n = kIntExponent<V> ? pow_int(reach, p.int_exponent) : pow_general(reach, p.exponent);
      const F growth = vmin(one, broadcast<F>(p.exponent) * e0_eff);
      tier0_error = tier0_error + broadcast<F>(p.lights[l].ks) * reach_n * growth;
    }
  }
  F fit_error = zero;
  for (int l = 0; l < light_count<V>(p); ++l) {
    fit_error = fit_error + broadcast<F>(p.lights[l].kd) * amplitude(p.lights[l].l) * delta;
    if constexpr (kSpecular<V>) {
      // ks |x^n - y^n| <= ks n max(x, y)^(n - 1) |x - y| for x, y in [0, 1], n >= 1.
      const F e = vload_lanes<Arch>(&s.e[l][v]) * shrink, f = vload_lanes<Arch>(&s.f[l][v]) * shrink;
      const F top = vmin(one, top_of(e, f) + delta);
      const float n = p.exponent;
      const F slope = n >= 1.0f ? broadcast<F>(n) *
                                      (kIntExponent<V> ? pow_int(top, p.int_exponent - 1) : pow_general(top, n - 1.0f))
                                : zero;
      fit_error = fit_error + broadcast<F>(p.lights[l].ks) * slope * amplitude(p.lights[l].h) * delta;
    }
  }
  vstore(&s.fit_error[v], fit_error);
  const F tier = vselect(tier0_error <= budget, zero, vselect(fit_error <= budget, one, broadcast<F>(2.0f)));
  const auto flat = tier == zero, fitted = tier == one;
  // Tier 0 folds its constant into the dot products (a2 = e2 = 0): tiers 0 and 1 then run one loop,
  // d(i) = a + i (b + i a2), so a batch mixing them needs no branch per span, and a batch of tier 0 alone
  // runs the floor's loop (shade_batch_if_flat) with bit-identical results (0 i + b = b exactly).
  const F scale = vrsqrt_nr(half * (qmin + qmax));
  // Tier 1: the quadratic through the nodes' v0, vh, vm is v0 + i (c1 + i c2) with
  // c2 = 2 (v0 + vm - 2 vh) / m^2, c1 = (vm - v0) / m - c2 m.
  const F inv_m = vselect(mf > zero, vrcp_nr(vmax(mf, one)), zero);
  const auto fit = [&](float* row0, float* row1, float* row2) SPANSHADE_LAMBDA_INLINE {
    const F a_raw = vload_lanes<Arch>(row0 + v), b_raw = vload_lanes<Arch>(row1 + v);  // tier 2 keeps these
    const F a = a_raw * shrink, b = b_raw * shrink;
    const F v0 = a * r0, vh = (a + hm * b) * rh, vm = (a + mf * b) * rm;
    const F c2 = broadcast<F>(2.0f) * (v0 + vm - broadcast<F>(2.0f) * vh) * inv_m * inv_m;
    const F c1 = (vm - v0) * inv_m - c2 * mf;
    vstore(row0 + v, vselect(flat, a * scale, vselect(fitted, v0, a_raw)));
    vstore(row1 + v, vselect(flat, b * scale, vselect(fitted, c1, b_raw)));
    vstore(row2 + v, vselect(fitted, c2, zero));
  };
  for (int l = 0; l < light_count<V>(p); ++l) {
    fit(s.a[l], s.b[l], s.a2[l]);
    if constexpr (kSpecular<V>) fit(s.e[l], s.f[l], s.e2[l]);
  }
  // Spans that come near zero length (or are not shaded at all) keep the guarded exact path: tier 2.
  if constexpr (Careful) {
    store_codes<Arch>(&s.tier[v], vmax(tier, broadcast<F>(2.0f) * state_of<Arch>(s, v)));
  } else {
    store_codes<Arch>(&s.tier[v], tier);
  }
}

// Tier 1 by segments, for long spans whose whole-span quadratic misses the budget: segments of L pixels (a
// power-of-two number of vectors), each with its own three normalized nodes (its ends and midpoint, the
// paper's bisection one level further per halving). The bound of a segment is the span's (the same line, so
// the same k, and an |N| no smaller) times (L / m)^3, since it grows with the cube of the length.
inline constexpr float kSegmentMargin = 1e-5f;   // rounding of the segment nodes, in intensity
inline constexpr std::int32_t kMinSegment = 16;  // pixels: a multiple of every ISA's width

template <class Arch, Variant V, class S>
SPANSHADE_INLINE bool shade_segments(const Shading<Arch, V>& sh, const SpanArgs& args, const S& s) noexcept {
  using F = typename Lanes<Arch>::F;
  constexpr int W = Lanes<Arch>::kWidth;
  const Prepared& p = sh.p;
  const float room = p.budget - kSegmentMargin;
  if (s.count < kSegmentMinPixels || !(room > 0.0f) || !(s.fit_error() > 0.0f) || !(s.fit_error() < 1e30f))
    return false;
  // Largest L = kMinSegment 2^j with (L / m)^3 fit_error <= room (the same segments on every ISA).
  const float longest = static_cast<float>(s.m) * std::cbrt(room / s.fit_error());
  std::int32_t seg = kMinSegment;
  if (!(longest >= static_cast<float>(seg))) return false;
  while (static_cast<float>(2 * seg) <= longest && 2 * seg < s.count) seg *= 2;
  const auto inv_len = [&](float t) { return 1.0f / std::sqrt(s.q0() + t * (s.q1() + t * s.q2())); };
  const F lanes = iota<Arch>();
  float r_start = inv_len(0.0f);
  for (std::int32_t first = 0; first < s.count; first += seg) {
    const std::int32_t n = s.count - first < seg ? s.count - first : seg;
    const float t0 = static_cast<float>(first), ms = static_cast<float>(n - 1);
    const float th = t0 + 0.5f * ms, tm = t0 + ms;
    const float rh = inv_len(th), rm = inv_len(tm);
    const float inv_m = n > 1 ? 1.0f / ms : 0.0f;
    FitCoef<Arch, V> c{};  // the segment's quadratics, broadcast (zeroed: diffuse never fills e, f, e2)
    const auto fit = [&](float a, float b, F& k0, F& k1, F& k2) {
      const float v0 = (a + t0 * b) * r_start, vh = (a + th * b) * rh, vm = (a + tm * b) * rm;
      const float c2 = 2.0f * (v0 + vm - 2.0f * vh) * inv_m * inv_m;
      k2 = broadcast<F>(c2);
      k1 = broadcast<F>((vm - v0) * inv_m - c2 * ms);
      k0 = broadcast<F>(v0);
    };
    for (int l = 0; l < sh.count(); ++l) {
      fit(s.a(l), s.b(l), c.a[l], c.b[l], c.a2[l]);
      if constexpr (kSpecular<V>) fit(s.e(l), s.f(l), c.e[l], c.f[l], c.e2[l]);
    }
    for (std::int32_t base = 0; base < n; base += W) {
      const F idx = lanes + broadcast<F>(static_cast<float>(base));
      emit<Arch, true>(sh, args, first + base, n - base < W ? n - base : W, fitted_pixel<Arch, V>(sh, c, idx));
    }
    r_start = inv_len(static_cast<float>(first + seg));
  }
  return true;
}

// Tier 2 of a span: segments or the paper's bisection where they pay, else false (exact per pixel). Out of line:
// only spans of kBisectMinPixels or more get here.
template <class Arch, Variant V>
bool shade_adaptive_tier2(const Shading<Arch, V>& sh, const SpanArgs& args, const AdaptiveSpan& s) noexcept {
  using F = typename Lanes<Arch>::F;
  constexpr int W = Lanes<Arch>::kWidth;
  const Prepared& p = sh.p;
  if (!s.near_zero() && shade_segments<Arch, V>(sh, args, s)) return true;
  if (s.count < kBisectMinPixels || s.m == 0 || !(p.gap_max > 0.0f)) return false;
  UnitEnds u;
  if (!unit_ends(p, s, u)) return false;
  const float tan_half = std::sqrt(u.chord2) / u.z1;  // |Nb - Na| / |Nb + Na| = tan(psi/2)
  if (!(tan_half <= kMaxTanHalfArc)) return false;    // psi > 45 deg
  if (!(arc_gap_bound(s, tan_half) <= p.gap_max)) return false;

  const float one_minus_cos = 0.5f * u.chord2;
  const int full = ceil_log2(s.m);
  const int cap = full < detail::kMaxLevel ? full : detail::kMaxLevel;
  int level = 0;
  while (level <= cap && !(one_minus_cos <= p.stop_e0[level])) ++level;
  if (level > cap) return false;  // segments would be finer than pixels: exact is cheaper and exact

  const Bisection tree(p.light_count, u.z1, level);
  const float scale = static_cast<float>(std::int64_t{1} << level) / static_cast<float>(s.m);  // 2^j / m
  const F lanes = iota<Arch>();
  auto leaf = [&](std::int32_t i, const float* vp, const float* vg) {
    std::int32_t first, last;
    leaf_pixels(i, level, s.m, first, last);
    // v(p) = B + p G, with G = (v_(i+1) - v_i) 2^j / m and B = v_i - i (v_(i+1) - v_i) (docs/MATH.md §4.4).
    float base_v[kValues], grad[kValues];
    for (int k = 0; k < kValues; ++k) {
      const float delta = vg[k] - vp[k];
      grad[k] = delta * scale;
      base_v[k] = vp[k] - static_cast<float>(i) * delta;
    }
    for (std::int32_t px = first; px <= last; px += W) {
      const F idx = lanes + broadcast<F>(static_cast<float>(px));
      const F intensity = shade_unit<Arch, V, true>(sh, [&](int l, F& d, F& sp) SPANSHADE_LAMBDA_INLINE {
        d = vfma(broadcast<F>(grad[l]), idx, broadcast<F>(base_v[l]));
        sp = vfma(broadcast<F>(grad[kMaxLights + l]), idx, broadcast<F>(base_v[kMaxLights + l]));
      });
      emit<Arch, true>(sh, args, px, last + 1 - px < W ? last + 1 - px : W, intensity);
    }
  };
  tree.visit(0, 0, u.va, u.vb, leaf);
  return true;
}

template <class Arch, Variant V, bool Tight = true>
SPANSHADE_INLINE bool shade_adaptive(const Shading<Arch, V>& sh, const SpanArgs& args, const AdaptiveSpan& s) noexcept {
  if (s.tier() <= 1) {
    fitted_loop<Arch, V, Tight>(sh, args, s);
    return true;
  }
  // Spans of fewer pixels never take segments or bisection: no call for them.
  return s.count >= kBisectMinPixels && shade_adaptive_tier2<Arch, V>(sh, args, s);
}

// When every span of the batch is tier 0 (their constants already folded into the dot products),
// run the loop with r = 1 for all of them: one predictable branch per batch (smooth regions give whole
// batches of tier 0) instead of an unpredictable one per span. Bit-identical to the mixed-batch loop.
template <class Arch, Variant V, class Job>
SPANSHADE_INLINE bool shade_batch_if_flat(const Shading<Arch, V>& sh, const AdaptiveBatch& batch, int n,
                                          Job&& job) noexcept {
  for (int k = 0; k < n; ++k) {
    if (batch.tier[k] != 0) return false;
  }
  for (int k = 0; k < n; ++k) {
    const SpanArgs args = job(k);
    dot_form_loop<Arch, V, RFrom::unit>(sh, args, SpanSetup{batch, k, args.count, args.count - 1});
  }
  return true;
}
