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

// What a method needs of a span beyond its dot products.
struct SpanNeeds {
  bool q;   // |N|^2 along the span (exact, lyon, adaptive)
  bool n;   // N itself and at the last pixel (exact-naive's vector form; lyon's and adaptive's qm)
};
template <Method M>
inline constexpr SpanNeeds kNeeds{M != Method::floor, M == Method::exact_naive || M == Method::lyon || M == Method::adaptive};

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
  for (int k = 0; k < lanes; ++k) {
    const bool live = k < n;
    dxs[k] = live ? offset(spans[k].x, t.bx) : 0.0f;
    dys[k] = live ? offset(spans[k].y, t.by) : 0.0f;
    s.mf[k] = live ? static_cast<float>(spans[k].count - 1) : 0.0f;
  }
  const float (*ap)[3] = scaled ? t.scaled_a : t.a;
  const float (*ep)[3] = scaled ? t.scaled_e : t.e;
  const auto plane = [](const float* pl, F dx, F dy) SPANSHADE_LAMBDA_INLINE {
    return broadcast<F>(pl[0]) + dx * broadcast<F>(pl[1]) + dy * broadcast<F>(pl[2]);
  };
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
    for (int l = 0; l < p.light_count; ++l) {
      vstore(&s.a[l][v], plane(ap[l], dx, dy));
      vstore(&s.b[l][v], broadcast<F>(ap[l][1]));
      if constexpr (V != Variant::diffuse) {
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
      const auto dot = [](const F* x, const F* y) SPANSHADE_LAMBDA_INLINE { return x[0] * y[0] + x[1] * y[1] + x[2] * y[2]; };
      if constexpr (needs.q) {
        vstore(&s.q0[v], dot(n0, n0));
        vstore(&s.q1[v], broadcast<F>(2.0f) * dot(n0, gx));
        vstore(&s.q2[v], broadcast<F>(t.q2));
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


// Methods whose per-span work is all in the dot products or in P itself; the slerp methods and gouraud
// need the span's unit ends and run through the span kernels.
template <Method M>
inline constexpr bool kRunsOnPlanes = M == Method::exact || M == Method::exact_ieee || M == Method::exact_naive ||
                                      M == Method::floor || M == Method::lyon || M == Method::adaptive;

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
  TriangleState t;
  detail::triangle_state(p, tri, &t);
  SpanFallback<Arch, M, V> fallback{p};
  if (!kRunsOnPlanes<M> || t.path == TrianglePath::per_span) {
    for (std::int32_t k = 0; k < n; ++k) {
      if (spans[k].count > 0) fallback.add(span_job_of(t, spans[k]));
    }
    fallback.flush();
    return;
  }
  SpanBatch batch;
  const bool flat = M == Method::adaptive && t.tier == 0;
  for (std::int32_t first = 0; first < n; first += kBatch) {
    const int in_batch = n - first < kBatch ? static_cast<int>(n - first) : kBatch;
    const TriangleSpan* part = spans + first;
    if constexpr (M == Method::adaptive) {
      if (flat) {
        // The whole triangle in tier 0: the constant is in the scaled planes; the pixels are the floor's.
        triangle_batch<Arch, Method::floor, V, true>(p, t, part, in_batch, true, batch);
        shade_triangle_batch(batch, t, part, in_batch, fallback, [&](const SpanArgs& args, const SpanSetup& s) SPANSHADE_LAMBDA_INLINE {
          dot_form_loop<Arch, V, RFrom::unit>(p, args, s);
        });
        continue;
      }
      triangle_batch<Arch, M, V>(p, t, part, in_batch, false, batch);
      // Per span, as in shade_spans(): classify_lanes decides each span's tier from its own |P| range.
      const int lanes = (in_batch + Lanes<Arch>::kWidth - 1) / Lanes<Arch>::kWidth * Lanes<Arch>::kWidth;
      for (int v = 0; v < lanes; v += Lanes<Arch>::kWidth) classify_lanes<Arch, V>(p, batch, v);
      // In span order with a branch on the tier (tiers 0-1 share the fitted loop, so it is taken only for the
      // few tier-2 spans); grouping the spans by tier into separate passes measured 18 % slower.
      shade_triangle_batch(batch, t, part, in_batch, fallback, [&](const SpanArgs& args, const SpanSetup& s) SPANSHADE_LAMBDA_INLINE {
        shade_one<Arch, M, V>(p, args, s);
      });
      continue;
    }
    triangle_batch<Arch, M, V>(p, t, part, in_batch, false, batch);
    shade_triangle_batch(batch, t, part, in_batch, fallback, [&](const SpanArgs& args, const SpanSetup& s) SPANSHADE_LAMBDA_INLINE {
      shade_one<Arch, M, V>(p, args, s);
    });
  }
  fallback.flush();
}
