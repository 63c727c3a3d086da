// shade_triangle(): the spans of one triangle from its plane equations (triangle_state.hpp), with every
// decision taken once per triangle. Per span only the planes' values at its first pixel are computed (two
// multiply-adds per dot product); the pixels then run the same loops as shade_span().
// Included inside namespace spanshade::SPANSHADE_ISA_NS by kernels.hpp, after the method headers.

using detail::TrianglePath;
using detail::TriangleState;

// What a method needs of a span beyond its dot products (computed eagerly, only if needed).
struct SpanNeeds {
  bool q;   // |N|^2 along the span (exact, lyon, adaptive tiers 1-2)
  bool qm;  // |N|^2 at the last pixel (lyon)
  bool n;   // N itself (exact-naive's vector form)
};
template <Method M>
inline constexpr SpanNeeds kNeeds{M != Method::floor, M == Method::lyon, M == Method::exact_naive};

// One span of a triangle with the accessors of SpanSetup, evaluated from the planes at its first pixel:
// the loops of method_direct.hpp run on it unchanged. Values, not references into the triangle state, so
// that the compiler can keep them in registers across the span's stores. Plain float multiplies and adds
// (no FMA), the same on every ISA.
struct TriangleSpanSetup {
  std::int32_t count = 0;
  std::int32_t m = 0;
  int lights = 0;
  float q0_ = 0.0f, q1_ = 0.0f, q2_ = 0.0f, qm_ = 0.0f, r0_ = 0.0f, r1_ = 0.0f, r2_ = 0.0f;
  float n0_[3] = {}, dn_[3] = {};
  float a_[kMaxLights] = {}, b_[kMaxLights] = {}, e_[kMaxLights] = {}, f_[kMaxLights] = {};

  // scaled: adaptive tier 0 (the a, e planes times the triangle's constant).
  SPANSHADE_INLINE TriangleSpanSetup(const Prepared& p, const TriangleState& t, SpanNeeds needs, bool scaled, std::int32_t cnt,
                    float dx, float dy) noexcept
      : count(cnt), m(cnt - 1), lights(p.light_count) {
    const float (*ap)[3] = scaled ? t.scaled_a : t.a;
    const float (*ep)[3] = scaled ? t.scaled_e : t.e;
    for (int l = 0; l < lights; ++l) {
      a_[l] = ap[l][0] + dx * ap[l][1] + dy * ap[l][2];
      b_[l] = ap[l][1];
      e_[l] = ep[l][0] + dx * ep[l][1] + dy * ep[l][2];
      f_[l] = ep[l][1];
    }
    if (needs.q || needs.n) {
      for (int c = 0; c < 3; ++c) {
        n0_[c] = t.n[c] + dx * t.gx[c] + dy * t.gy[c];
        dn_[c] = t.gx[c];
      }
    }
    if (needs.q) {
      q0_ = n0_[0] * n0_[0] + n0_[1] * n0_[1] + n0_[2] * n0_[2];
      q1_ = 2.0f * (n0_[0] * dn_[0] + n0_[1] * dn_[1] + n0_[2] * dn_[2]);
      q2_ = t.q2;
      r0_ = t.c0 + t.c1 * q0_;  // adaptive tier 1: r = c0 + c1 q(i) = r0 + i (r1 + i r2)
      r1_ = t.c1 * q1_;
      r2_ = t.c1 * q2_;
    }
    if (needs.qm) {
      const float mf = static_cast<float>(m);
      const float x = n0_[0] + mf * dn_[0], y = n0_[1] + mf * dn_[1], z = n0_[2] + mf * dn_[2];
      qm_ = x * x + y * y + z * z;
    }
  }
  float n0(int c) const noexcept { return n0_[c]; }
  float dn(int c) const noexcept { return dn_[c]; }
  float q0() const noexcept { return q0_; }
  float q1() const noexcept { return q1_; }
  float q2() const noexcept { return q2_; }
  float qm() const noexcept { return qm_; }
  float a(int l) const noexcept { return a_[l]; }
  float b(int l) const noexcept { return b_[l]; }
  float e(int l) const noexcept { return e_[l]; }
  float f(int l) const noexcept { return f_[l]; }
  float r0() const noexcept { return r0_; }
  float r1() const noexcept { return r1_; }
  float r2() const noexcept { return r2_; }
  bool near_zero() const noexcept { return false; }  // the triangle's |N| stays above 1/4 of its largest
};

// Whether pixels [0, m] of the span at (dx, dy) lie inside the triangle (barycentrics at both ends).
inline bool span_inside(const TriangleState& t, float dx, float dy, float mf) noexcept {
  bool inside = true;
  for (int v = 0; v < 3; ++v) {
    const float* b = t.bary[v];
    const float first = b[0] + dx * b[1] + dy * b[2];
    const float last = first + mf * b[1];
    inside = inside & (first >= -detail::kInsideSlack) & (last >= -detail::kInsideSlack);
  }
  return inside;
}

// The span at (dx, dy) as the Span shade_span() takes: N at its first pixel centre and dN/dx.
inline SpanJob span_job_of(const TriangleState& t, const TriangleSpan& ts, float dx, float dy) noexcept {
  SpanJob j;
  j.span.count = ts.count;
  for (int c = 0; c < 3; ++c) {
    j.span.n0[c] = t.n[c] + dx * t.gx[c] + dy * t.gy[c];
    j.span.dn[c] = t.gx[c];
  }
  j.intensity = ts.intensity;
  j.rgba = ts.rgba;
  return j;
}

inline float offset(std::int32_t v, std::int32_t base) noexcept {
  return static_cast<float>(std::int64_t{v} - std::int64_t{base});  // exact for any pixel the planes serve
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
  const Prepared& p;
  SpanJob jobs[kBatch];
  int n = 0;
  void add(const SpanJob& j) noexcept {
    jobs[n++] = j;
    if (n == kBatch) flush();
  }
  void flush() noexcept {
    if (n > 0) span_kernel<Arch, M, V>(p, jobs, n);
    n = 0;
  }
};

template <class Arch, Method M, Variant V, RFrom Mode>
SPANSHADE_INLINE void triangle_spans(const Prepared& p, const TriangleState& t, const TriangleSpan* spans,
                                     std::int32_t n, bool scaled, SpanFallback<Arch, M, V>& fallback) noexcept {
  for (std::int32_t k = 0; k < n; ++k) {
    const TriangleSpan& ts = spans[k];
    if (ts.count <= 0) continue;
    const float dx = offset(ts.x, t.bx), dy = offset(ts.y, t.by);
    const std::int32_t m = ts.count - 1;
    // floor has no bound to keep; every other method relies on the triangle's |N| range.
    if (M != Method::floor && !span_inside(t, dx, dy, static_cast<float>(m))) {
      fallback.add(span_job_of(t, ts, dx, dy));
      continue;
    }
    const TriangleSpanSetup s(p, t, kNeeds<M>, scaled, ts.count, dx, dy);
    const SpanArgs args{ts.count, nullptr, nullptr, ts.intensity, ts.rgba};
    if constexpr (M == Method::floor) {
      shade_floor<Arch, V>(p, args, s);
    } else if constexpr (M == Method::exact_naive) {
      shade_exact_naive<Arch, V>(p, args, s);
    } else if constexpr (M == Method::lyon) {
      shade_lyon<Arch, V>(p, args, s);
    } else {
      dot_form_loop<Arch, V, Mode>(p, args, s);
    }
  }
}

template <class Arch, Method M, Variant V>
void triangle_kernel(const Prepared& p, const Triangle& tri, const TriangleSpan* spans, std::int32_t n) noexcept {
  TriangleState t;
  detail::triangle_state(p, tri, spans[0].x, spans[0].y, &t);
  SpanFallback<Arch, M, V> fallback{p, {}, 0};
  if (!kRunsOnPlanes<M> || t.path == TrianglePath::per_span) {
    for (std::int32_t k = 0; k < n; ++k) {
      if (spans[k].count > 0) fallback.add(span_job_of(t, spans[k], offset(spans[k].x, t.bx), offset(spans[k].y, t.by)));
    }
  } else if constexpr (M == Method::adaptive) {
    constexpr RFrom exact_mode = RFrom::rsqrt_nr;
    if (t.tier == 0) {
      triangle_spans<Arch, M, V, RFrom::unit>(p, t, spans, n, true, fallback);
    } else if (t.tier == 1) {
      triangle_spans<Arch, M, V, RFrom::quadratic>(p, t, spans, n, false, fallback);
    } else {
      triangle_spans<Arch, M, V, exact_mode>(p, t, spans, n, false, fallback);
    }
  } else if constexpr (kRunsOnPlanes<M>) {
    constexpr RFrom mode = M == Method::exact_ieee ? RFrom::ieee : RFrom::rsqrt_nr;
    triangle_spans<Arch, M, V, mode>(p, t, spans, n, false, fallback);
  }
  fallback.flush();
}
