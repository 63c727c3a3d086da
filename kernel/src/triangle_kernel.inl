// shade_triangle(): the spans of one triangle from its plane equations (triangle_state.hpp), with every
// decision taken once per triangle. Per span only the planes' values at its first pixel are computed (two
// multiply-adds per dot product); the pixels then run the same loops as shade_span().
// Included inside namespace spanshade::SPANSHADE_ISA_NS by kernels.hpp, after the method headers.

using detail::TrianglePath;
using detail::TriangleState;

// A pixel coordinate relative to the planes' base pixel.
inline float offset(std::int32_t v, std::int32_t base) noexcept {
  return static_cast<float>(std::int64_t{v} - std::int64_t{base});  // exact for any pixel the planes serve
}

// Lanes [0, lanes) of a batch: each span's first pixel relative to the planes' base, and m = count - 1
// (unused lanes: the base pixel, m = 0).
inline void span_positions(const TriangleState& t, const TriangleSpan* spans, int n, int lanes, float* dxs, float* dys,
                           SpanBatch& s) noexcept {
  for (int k = 0; k < lanes; ++k) {
    const bool live = k < n;
    dxs[k] = live ? offset(spans[k].x, t.bx) : 0.0f;
    dys[k] = live ? offset(spans[k].y, t.by) : 0.0f;
    s.mf[k] = live ? static_cast<float>(spans[k].count - 1) : 0.0f;
  }
}

// A plane pl[0] + dx pl[1] + dy pl[2], in lanes (plain multiplies and adds: the same on every ISA).
template <class F>
SPANSHADE_INLINE F plane_at(const float* pl, F dx, F dy) noexcept {
  return broadcast<F>(pl[0]) + dx * broadcast<F>(pl[1]) + dy * broadcast<F>(pl[2]);
}

// What a method needs of a span beyond its dot products.
struct SpanNeeds {
  bool q;  // |N|^2 along the span (exact, lyon, adaptive)
  bool n;  // N itself and at the last pixel (exact-naive's vector form; lyon's and adaptive's qm)
};
template <Method M>
inline constexpr SpanNeeds kNeeds{M != Method::floor, M == Method::exact_naive || M == Method::lyon};

// Fills slots [0, n) of a setup batch with spans [0, n) of the triangle: the planes' values at each span's
// first pixel, in SIMD lanes across the spans (the same SpanBatch the span kernels read, so the per-pixel
// loops are shared with shade_spans()). Lanes whose span reaches outside the triangle get state kSpanOutside.
// scaled: adaptive tier 0, the a and e planes times the triangle's constant. Plain multiplies and adds.
inline constexpr std::int32_t kSpanOutside = 3;
template <class Arch, Method M, Variant V, bool CheckInside = M != Method::floor>
inline void triangle_batch(const Prepared& p, const TriangleState& t, const TriangleSpan* spans, int n, bool scaled,
                           SpanBatch& s) noexcept {
  using F = typename Lanes<Arch>::F;
  constexpr int W = Lanes<Arch>::kWidth;
  constexpr SpanNeeds needs = kNeeds<M>;
  const int lanes = (n + W - 1) / W * W;
  alignas(64) float dxs[kBatch], dys[kBatch];
  span_positions(t, spans, n, lanes, dxs, dys, s);
  const float(*ap)[3] = scaled ? t.scaled_a : t.a;
  const float(*ep)[3] = scaled ? t.scaled_e : t.e;
  const auto plane = [](const float* pl, F dx, F dy) SPANSHADE_LAMBDA_INLINE { return plane_at(pl, dx, dy); };
  for (int v = 0; v < lanes; v += W) {
    const F dx = vload_lanes<Arch>(dxs + v), dy = vload_lanes<Arch>(dys + v), mf = vload_lanes<Arch>(&s.mf[v]);
    if constexpr (CheckInside) {  // floor keeps no bound, so it needs no inside test
      auto inside = mf == mf;
      for (int b = 0; b < 3; ++b) {
        const F first = plane(t.bary[b], dx, dy);
        const F last = first + mf * broadcast<F>(t.bary[b][1]);
        inside = inside & (vmin(first, last) >= broadcast<F>(-detail::kInsideSlack));
      }
      store_codes<Arch>(&s.state[v], vselect(inside, broadcast<F>(float(kSpanOk)), broadcast<F>(float(kSpanOutside))));
    } else {
      store_codes<Arch>(&s.state[v], broadcast<F>(float(kSpanOk)));
    }
    for (int l = 0; l < light_count<V>(p); ++l) {
      vstore(&s.a[l][v], plane(ap[l], dx, dy));
      vstore(&s.b[l][v], broadcast<F>(ap[l][1]));
      if constexpr (kSpecular<V>) {
        vstore(&s.e[l][v], plane(ep[l], dx, dy));
        vstore(&s.f[l][v], broadcast<F>(ep[l][1]));
      }
    }
    if constexpr (needs.q || needs.n) {
      F n0[3], gx[3];
      for (int c = 0; c < 3; ++c) {
        n0[c] = broadcast<F>(t.n[c]) + dx * broadcast<F>(t.gx[c]) + dy * broadcast<F>(t.gy[c]);
        gx[c] = broadcast<F>(t.gx[c]);
      }
      const auto dot = [](const F* x, const F* y)
                           SPANSHADE_LAMBDA_INLINE { return x[0] * y[0] + x[1] * y[1] + x[2] * y[2]; };
      if constexpr (needs.q) {
        // exact: times 4, as setup_lanes stores it (vrsqrt_nr_quad; a power of two: exact)
        const F quad = broadcast<F>(kQuadQ<Arch, M> ? 4.0f : 1.0f);
        const F q0 = dot(n0, n0), q1 = broadcast<F>(2.0f) * dot(n0, gx), q2 = broadcast<F>(t.q2);
        vstore(&s.q0[v], kQuadQ<Arch, M> ? quad * q0 : q0);
        vstore(&s.q1[v], kQuadQ<Arch, M> ? quad * q1 : q1);
        vstore(&s.q2[v], kQuadQ<Arch, M> ? quad * q2 : q2);
      }
      if constexpr (needs.n) {
        F nm[3];
        for (int c = 0; c < 3; ++c) {
          nm[c] = n0[c] + mf * gx[c];
          vstore(&s.n0[c][v], n0[c]);
          vstore(&s.dn[c][v], gx[c]);
          vstore(&s.nm[c][v], nm[c]);
        }
        vstore(&s.qm[v], dot(nm, nm));
      }
    }
  }
}

// A span as the Span shade_span() takes: N at its first pixel centre and dN/dx, from the planes in double
// (a span may lie anywhere, far from the triangle).
inline SpanJob span_job_of(const TriangleState& t, const TriangleSpan& ts) noexcept {
  const double dx = double(ts.x) - double(t.bx), dy = double(ts.y) - double(t.by);
  SpanJob j;
  j.span.count = ts.count;
  for (int c = 0; c < 3; ++c) {
    j.span.n0[c] = static_cast<float>(t.nd[c] + dx * t.gxd[c] + dy * t.gyd[c]);
    j.span.dn[c] = static_cast<float>(t.gxd[c]);
  }
  j.intensity = ts.intensity;
  j.rgba = ts.rgba;
  return j;
}

template <Method M>
inline constexpr bool kRunsOnPlanes = detail::runs_on_triangle_planes(M);  // method_traits.hpp

// Spans that leave the plane path (outside the triangle, or a triangle the fast path cannot take), a batch
// of the span kernel at a time.
template <class Arch, Method M, Variant V>
struct SpanFallback {
  explicit SpanFallback(const Prepared& prepared) noexcept : p(prepared) {}
  const Prepared& p;
  int n = 0;
  union Storage {  // [0, n) in use; not initialized, as this is set up once per triangle and rarely used
    Storage() noexcept {}
    SpanJob jobs[kBatch];
  } store;
  void add(const SpanJob& j) noexcept {
    store.jobs[n++] = j;
    if (n == kBatch) flush();
  }
  void flush() noexcept {
    if (n > 0) span_kernel<Arch, M, V>(p, store.jobs, n);
    n = 0;
  }
};

// adaptive on a triangle that is not tier 0 as a whole: classify_lanes' tier 1 for each span, straight from
// the planes (the quadratic through the normalized dot products at the span's ends and midpoint, and its
// bound 0.0397 R (m k)^3 with k = |dn|^2 / |n0 x dn|, which needs no inside test: it is the span's own line).
// Lanes that miss the budget keep their plain dot products and |P|^2 for exact per-pixel shading (state
// kSpanExact) if they are short and well away from zero length, else state kSpanOutside: the span kernels
// take them (with the long-span segments of shade_spans()). Writes a, b, a2 (and e, f, e2) of tier 1.
inline constexpr std::int32_t kSpanExact = 4;
inline constexpr float kFitExactMaxPixels = float(kSegmentMinPixels - 1);  // longer: the span kernels' segments
// |P|^2 at the nodes below this (|P| < 1e15), far inside float range: the fit's products stay finite.
inline constexpr float kFitLargestSquare = 1e30f;
template <class Arch, Variant V>
inline void triangle_fit_batch(const Prepared& p, const TriangleState& t, const TriangleSpan* spans, int n,
                               AdaptiveBatch& s) noexcept {
  using F = typename Lanes<Arch>::F;
  constexpr int W = Lanes<Arch>::kWidth;
  const int lanes = (n + W - 1) / W * W;
  alignas(64) float dxs[kBatch], dys[kBatch];
  span_positions(t, spans, n, lanes, dxs, dys, s);
  const F zero = broadcast<F>(0.0f), one = broadcast<F>(1.0f), half = broadcast<F>(0.5f);
  const auto plane = [](const float* pl, F dx, F dy) SPANSHADE_LAMBDA_INLINE { return plane_at(pl, dx, dy); };
  for (int v = 0; v < lanes; v += W) {
    const F dx = vload_lanes<Arch>(dxs + v), dy = vload_lanes<Arch>(dys + v), mf = vload_lanes<Arch>(&s.mf[v]);
    F n0[3], cr[3];
    for (int c = 0; c < 3; ++c) {
      n0[c] = broadcast<F>(t.n[c]) + dx * broadcast<F>(t.gx[c]) + dy * broadcast<F>(t.gy[c]);
      cr[c] = broadcast<F>(t.cross0[c]) + dy * broadcast<F>(t.crossy[c]);
    }
    const F q2 = broadcast<F>(t.q2);
    const F q0 = n0[0] * n0[0] + n0[1] * n0[1] + n0[2] * n0[2];
    const F q1 = broadcast<F>(2.0f) *
                 (n0[0] * broadcast<F>(t.gx[0]) + n0[1] * broadcast<F>(t.gx[1]) + n0[2] * broadcast<F>(t.gx[2]));
    const F hm = half * mf;
    const F qh = q0 + hm * (q1 + hm * q2), qm = q0 + mf * (q1 + mf * q2);
    const F cross2 = vmax(cr[0] * cr[0] + cr[1] * cr[1] + cr[2] * cr[2], broadcast<F>(kSquareFloor));
    const F inv_cross2 = vrcp_nr(cross2);
    const F mk2 = mf * mf * q2 * q2 * inv_cross2 * broadcast<F>(kEstimateRoundUp);
    const F delta = broadcast<F>(kFitCubic) * mk2 * vsqrt(mk2) + broadcast<F>(kBoundMargin);
    const auto amplitude = [&](const float* dc) SPANSHADE_LAMBDA_INLINE {
      const F dw = broadcast<F>(dc[0]) + dy * broadcast<F>(dc[1]);
      return vsqrt(vmax(one - dw * dw * inv_cross2, zero) + broadcast<F>(kAmplitudeRounding)) *
                 broadcast<F>(kEstimateRoundUp) +
             broadcast<F>(kBoundMargin);
    };
    const F r0 = vrsqrt_nr(q0), rh = vrsqrt_nr(qh), rm = vrsqrt_nr(qm);
    const F inv_m = vselect(mf > zero, vrcp_nr(vmax(mf, one)), zero);
    F fit_error = zero;
    for (int l = 0; l < light_count<V>(p); ++l) {
      fit_error = fit_error + broadcast<F>(p.lights[l].kd) * amplitude(t.l_cross[l]) * delta;
      if constexpr (kSpecular<V>) {
        // N.H over the span is at most its larger normalized end + theta^2 / 8 (see top_of in classify_lanes).
        const F e = plane(t.e[l], dx, dy), f = broadcast<F>(t.e[l][1]);
        const F arc_top = vmax(e * r0, (e + mf * f) * rm) + broadcast<F>(0.125f) * mk2 + broadcast<F>(kBoundMargin);
        const F top = vmin(one, vmax(zero, arc_top) + delta);
        const float nexp = p.exponent;
        const F slope = nexp >= 1.0f ? broadcast<F>(nexp) * (kIntExponent<V> ? pow_int(top, p.int_exponent - 1)
                                                                             : pow_general(top, nexp - 1.0f))
                                     : zero;
        fit_error = fit_error + broadcast<F>(p.lights[l].ks) * slope * amplitude(t.h_cross[l]) * delta;
      }
    }
    // Spans far outside the triangle may have extrapolated normals out of float range: the span kernels
    // rescale those.
    const F big = broadcast<F>(kFitLargestSquare);
    const auto in_range = (q0 > zero) & (qh > zero) & (qm > zero) & (q0 < big) & (qh < big) & (qm < big);
    const auto fits = (fit_error <= broadcast<F>(p.budget)) & in_range;
    // Exact from the planes: short, and |P|^2 over the span above 1/16 of its largest (the dot form's guard,
    // as in setup_lanes; the vertex of the convex quadratic counts when it lies inside).
    const auto vertex_inside = (q1 < zero) & ((zero - q1) < broadcast<F>(2.0f) * q2 * mf);
    const F four_q2 = broadcast<F>(4.0f) * q2;
    const F floor_q = broadcast<F>(kNearZeroFraction) * vmax(q0, qm);
    const auto dips = vertex_inside & !(four_q2 * q0 - q1 * q1 > four_q2 * floor_q);
    const auto exact =
        (!fits) & in_range & (mf < broadcast<F>(kFitExactMaxPixels)) & (vmin(q0, qm) > floor_q) & (!dips);
    const auto fit = [&](const float* pl, float* row0, float* row1, float* row2) SPANSHADE_LAMBDA_INLINE {
      const F a = plane(pl, dx, dy), b = broadcast<F>(pl[1]);
      const F v0 = a * r0, vh = (a + hm * b) * rh, vm = (a + mf * b) * rm;
      const F c2 = broadcast<F>(2.0f) * (v0 + vm - broadcast<F>(2.0f) * vh) * inv_m * inv_m;
      vstore(row0 + v, vselect(fits, v0, a));
      vstore(row1 + v, vselect(fits, (vm - v0) * inv_m - c2 * mf, b));
      vstore(row2 + v, c2);
    };
    for (int l = 0; l < light_count<V>(p); ++l) {
      fit(t.a[l], s.a[l], s.b[l], s.a2[l]);
      if constexpr (kSpecular<V>) fit(t.e[l], s.e[l], s.f[l], s.e2[l]);
    }
    vstore(&s.q0[v], q0);
    vstore(&s.q1[v], q1);
    vstore(&s.q2[v], q2);
    store_codes<Arch>(&s.state[v],
                      vselect(fits, broadcast<F>(float(kSpanOk)),
                              vselect(exact, broadcast<F>(float(kSpanExact)), broadcast<F>(float(kSpanOutside)))));
  }
}

// Shades the batch's spans [0, n) (the triangle's spans [first, first + n)); spans outside go to the fallback.
template <class Arch, Method M, Variant V, class Shade>
SPANSHADE_INLINE void shade_triangle_batch(const SpanBatch& b, const TriangleState& t, const TriangleSpan* spans, int n,
                                           SpanFallback<Arch, M, V>& fallback, Shade&& shade) noexcept {
  for (int k = 0; k < n; ++k) {
    const TriangleSpan& ts = spans[k];
    if (ts.count <= 0) continue;
    if (b.state[k] != kSpanOk) {
      fallback.add(span_job_of(t, ts));
      continue;
    }
    shade(SpanArgs{ts.count, nullptr, nullptr, ts.intensity, ts.rgba}, SpanSetup{b, k, ts.count, ts.count - 1});
  }
}

template <class Arch, Method M, Variant V>
void triangle_kernel(const Prepared& p, const Triangle& tri, const TriangleSpan* spans, std::int32_t n) noexcept {
  const Shading<Arch, V> sh(p);
  TriangleState t;
  detail::triangle_state(p, tri, &t, M == Method::adaptive);
  SpanFallback<Arch, M, V> fallback{p};
  if (!kRunsOnPlanes<M> || t.path == TrianglePath::per_span || p.generic_output) {
    for (std::int32_t k = 0; k < n; ++k) {
      if (spans[k].count > 0) fallback.add(span_job_of(t, spans[k]));
    }
    fallback.flush();
    return;
  }
  BatchOf<M> batch;
  const bool flat = M == Method::adaptive && t.tier == 0;
  for (std::int32_t first = 0; first < n; first += kBatch) {
    const int in_batch = n - first < kBatch ? static_cast<int>(n - first) : kBatch;
    const TriangleSpan* part = spans + first;
    if constexpr (M == Method::adaptive) {
      if (flat) {
        // The whole triangle in tier 0: the constant is in the scaled planes; the pixels are the floor's.
        triangle_batch<Arch, Method::floor, V, true>(p, t, part, in_batch, true, batch);
        shade_triangle_batch(batch, t, part, in_batch, fallback,
                             [&](const SpanArgs& args, const SpanSetup& s)
                                 SPANSHADE_LAMBDA_INLINE { dot_form_loop<Arch, V, RFrom::unit>(sh, args, s); });
        continue;
      }
      // Per span: tier 1 from the planes; the spans it does not fit take the span kernels (in span order:
      // grouping the spans by tier into separate passes measured 18 % slower).
      triangle_fit_batch<Arch, V>(p, t, part, in_batch, batch);
      for (int k = 0; k < in_batch; ++k) {
        const TriangleSpan& ts = part[k];
        if (ts.count <= 0) continue;
        const SpanArgs args{ts.count, nullptr, nullptr, ts.intensity, ts.rgba};
        const AdaptiveSpan s{{batch, k, ts.count, ts.count - 1}};
        if (batch.state[k] == kSpanOk) {
          fitted_loop<Arch, V>(sh, args, s);
        } else if (batch.state[k] == kSpanExact) {
          dot_form_loop<Arch, V, RFrom::rsqrt_nr>(sh, args, s);
        } else {
          fallback.add(span_job_of(t, ts));
        }
      }
    } else {
      triangle_batch<Arch, M, V>(p, t, part, in_batch, false, batch);
      shade_triangle_batch(batch, t, part, in_batch, fallback,
                           [&](const SpanArgs& args, const SpanSetup& s)
                               SPANSHADE_LAMBDA_INLINE { shade_ok<Arch, M, V>(sh, args, s); });
    }
  }
  fallback.flush();
}
