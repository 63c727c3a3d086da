// The setup of a single span (shade_span, a rasterizer's per-span hook) in SSE registers, for the dot-form
// methods: the common test on the record's bits, and four dot products per light at once
// (lanes a, b, e, f), each rounded as setup_lanes rounds it: (x0 y0 + x1 y1) + x2 y2, then kd times that. So
// a span gets the same bits here as in a batch (shade_spans() == shade_span()), for about a third of the
// instructions of the same setup in one scalar lane (measured: the whole call was three times the reference
// design's share of a batched span). Spans that fail the test take the careful path of the batches.
// SIMD ISAs only (SSE4.1 and up); included inside namespace spanshade::SPANSHADE_ISA_NS by kernels.hpp.

// One span's coefficients, read as SpanSetup's are (the accessors coef_of uses).
struct SingleSetup {
  std::int32_t count, m;
  float q[4];                 // q0, q1, q2, qm (q0-q2 times 4 where SetupNeeds::quad_q)
  float dots[kMaxLights][4];  // a, b, e, f per light
  float q0() const noexcept { return q[0]; }
  float q1() const noexcept { return q[1]; }
  float q2() const noexcept { return q[2]; }
  float qm() const noexcept { return q[3]; }
  float a(int l) const noexcept { return dots[l][0]; }
  float b(int l) const noexcept { return dots[l][1]; }
  float e(int l) const noexcept { return dots[l][2]; }
  float f(int l) const noexcept { return dots[l][3]; }
  static constexpr bool near_zero() noexcept { return false; }
};

// Lanes (0 + 1) + 2 of v, setup_lanes' order of a dot product's terms, in lane 0.
SPANSHADE_INLINE float sum012(__m128 v) noexcept {
  return _mm_cvtss_f32(_mm_add_ss(_mm_add_ss(v, _mm_movehdup_ps(v)), _mm_movehl_ps(v, v)));
}

// Fills out from the span and returns true, or returns false if the span needs the careful path: the common
// test of setup_lanes (the largest |component| of its ends in [2^-40, 2^40], dn finite, not near zero), on the
// same values. The record is read a field at a time (volatile, so that the compiler does not join the loads):
// shade_span has just copied it, as a caller has just written its Span, and a wider load that spans two of those
// stores waits for them to reach the cache (measured: the call 2.3 times slower with one such load).
template <class Needs>
SPANSHADE_INLINE bool setup_single(const Prepared& p, const SpanJob& job, SingleSetup& out) noexcept {
  const Span& sp = job.span;
  const volatile float* n0p = sp.n0;
  const volatile float* dnp = sp.dn;
  const float n0z = n0p[2], dnz = dnp[2];
  const __m128 n0 = _mm_setr_ps(n0p[0], n0p[1], n0z, n0z);
  const __m128 dn_in = _mm_setr_ps(dnp[0], dnp[1], dnz, dnz);
  out.count = sp.count;
  out.m = out.count - 1;
  const float mf = static_cast<float>(out.m);
  // A one-pixel span's step zeroed, as setup_lanes zeroes it.
  const __m128 dn = mf > 0.0f ? dn_in : _mm_setzero_ps();
  const __m128 nm = _mm_add_ps(n0, _mm_mul_ps(_mm_set1_ps(mf), dn));
  const __m128i abs = _mm_set1_epi32(0x7FFFFFFF);
  __m128i ends = _mm_max_epi32(_mm_and_si128(_mm_castps_si128(n0), abs), _mm_and_si128(_mm_castps_si128(nm), abs));
  ends = _mm_max_epi32(ends, _mm_shuffle_epi32(ends, _MM_SHUFFLE(1, 0, 3, 2)));
  ends = _mm_max_epi32(ends, _mm_shuffle_epi32(ends, _MM_SHUFFLE(2, 3, 0, 1)));
  const __m128i steps = _mm_and_si128(_mm_castps_si128(dn_in), abs);
  // Any step component NaN or Inf: its bits above 0x7F7FFFFF (a signed compare on the masked bits).
  const int bad_step = _mm_movemask_ps(_mm_castsi128_ps(_mm_cmpgt_epi32(steps, _mm_set1_epi32(0x7F7FFFFF))));
  const std::uint32_t top = static_cast<std::uint32_t>(_mm_cvtsi128_si32(ends));
  constexpr std::uint32_t lo = kSafeLowBits, hi = kSafeHighBits;
  if ((top - lo > hi - lo) | (bad_step != 0)) return false;
  // The components of n0 and dn side by side: X = (n0x, dnx, n0x, dnx), likewise Y and Z.
  const __m128 lo2 = _mm_unpacklo_ps(n0, dn), hi2 = _mm_unpackhi_ps(n0, dn);  // (n0x, dnx, n0y, dny), (n0z, dnz, ..)
  const __m128 X = _mm_movelh_ps(lo2, lo2), Y = _mm_movehl_ps(lo2, lo2), Z = _mm_movelh_ps(hi2, hi2);
  for (int l = 0; l < Needs::lights(p); ++l) {
    const detail::PreparedLight& L = p.lights[l];
    const __m128 lv = _mm_loadu_ps(L.l);  // l, h[0]
    const __m128 hv = _mm_loadu_ps(L.h);  // h, kd
    const __m128 lx = _mm_shuffle_ps(lv, hv, _MM_SHUFFLE(0, 0, 0, 0)),
                 ly = _mm_shuffle_ps(lv, hv, _MM_SHUFFLE(1, 1, 1, 1));
    const __m128 lz = _mm_shuffle_ps(lv, _mm_movehl_ps(hv, hv), _MM_SHUFFLE(0, 0, 2, 2));  // l z, l z, h z, h z
    const __m128 kd = _mm_shuffle_ps(hv, _mm_set1_ps(1.0f), _MM_SHUFFLE(0, 0, 3, 3));      // kd, kd, 1, 1
    const __m128 d = _mm_mul_ps(kd, _mm_add_ps(_mm_add_ps(_mm_mul_ps(lx, X), _mm_mul_ps(ly, Y)), _mm_mul_ps(lz, Z)));
    _mm_storeu_ps(out.dots[l], d);
  }
  if constexpr (Needs::q) {
    const float q0 = sum012(_mm_mul_ps(n0, n0)), qm = sum012(_mm_mul_ps(nm, nm));
    const float q1 = 2.0f * sum012(_mm_mul_ps(n0, dn)), q2 = sum012(_mm_mul_ps(dn, dn));
    // A one-pixel span (step zeroed: q1 = q2 = 0, qm = q0 >= 2^-80 after the range test) is never near zero.
    if (out.m > 0 && near_zero_of(q0, q1, q2, qm, mf)) return false;
    const float quad = Needs::quad_q ? 4.0f : 1.0f;
    out.q[0] = quad * q0;
    out.q[1] = quad * q1;
    out.q[2] = quad * q2;
    out.q[3] = qm;
  }
  return true;
}
