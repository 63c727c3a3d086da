// Loading span records into lanes: the SpanJobs of a batch (array of structures) become one vector per field
// (n0, dn, m = count - 1), one span per lane, by loading each record whole and transposing in registers: 8
// records in 24 shuffles with AVX (a 16-lane batch takes two), 4 in 8 with SSE, instead of a scalar load and
// store per field (measured 22 instructions per span, a third of a short span's work outside its pixels).
// Records a caller has just written may still sit in the store queue, where a load that spans several of their
// stores waits for them: a batch's loads wait once, for the stores of its last records.
// Included inside namespace spanshade::SPANSHADE_ISA_NS by span_setup.inl.

// A record's first 32 bytes: count, n0[3], dn[3] and four bytes of padding (never used).
static_assert(offsetof(Span, count) == 0 && offsetof(Span, n0) == 4 && offsetof(Span, dn) == 16 &&
                  offsetof(SpanJob, span) == 0 && sizeof(SpanJob) >= 32,
              "the transposes read SpanJob's layout");

inline const float* record_of(const SpanJob* jobs, int k, int n) noexcept {
  return reinterpret_cast<const float*>(&jobs[k < n ? k : n - 1].span);  // lanes past n repeat span n - 1
}

#if defined(__AVX__)
// out[f] lane j = field f of record j (field 0: the count's bits).
SPANSHADE_INLINE void transpose8(const float* const rows[8], __m256 out[8]) noexcept {
  __m256 r[8], t[8];
  for (int k = 0; k < 8; ++k) r[k] = _mm256_loadu_ps(rows[k]);
  for (int k = 0; k < 8; k += 2) {
    t[k] = _mm256_unpacklo_ps(r[k], r[k + 1]);
    t[k + 1] = _mm256_unpackhi_ps(r[k], r[k + 1]);
  }
  for (int k = 0; k < 8; k += 4) {
    r[k] = _mm256_shuffle_ps(t[k], t[k + 2], 0x44);
    r[k + 1] = _mm256_shuffle_ps(t[k], t[k + 2], 0xEE);
    r[k + 2] = _mm256_shuffle_ps(t[k + 1], t[k + 3], 0x44);
    r[k + 3] = _mm256_shuffle_ps(t[k + 1], t[k + 3], 0xEE);
  }
  for (int k = 0; k < 4; ++k) {
    out[k] = _mm256_permute2f128_ps(r[k], r[k + 4], 0x20);
    out[k + 4] = _mm256_permute2f128_ps(r[k], r[k + 4], 0x31);
  }
}
#endif

// Lanes [v, v + W) of the batch from jobs [v, v + W) (lanes past n repeat span n - 1), returned in registers
// and, where the method reads them later (Store), written to the batch's n0, dn and mf.
template <class Arch, bool Store = true>
SPANSHADE_INLINE void load_records(const SpanJob* jobs, int n, int v, SpanBatch& s, typename Lanes<Arch>::F n0[3],
                                   typename Lanes<Arch>::F dn[3], typename Lanes<Arch>::F& mf) noexcept {
  using F [[maybe_unused]] = typename Lanes<Arch>::F;
  constexpr int W = Lanes<Arch>::kWidth;
  if constexpr (W == 1) {
    const Span& sp = jobs[v < n ? v : n - 1].span;
    for (int c = 0; c < 3; ++c) {
      n0[c] = sp.n0[c];
      dn[c] = sp.dn[c];
      if constexpr (Store) {
        s.n0[c][v] = n0[c];
        s.dn[c][v] = dn[c];
      }
    }
    mf = static_cast<float>(sp.count - 1);
    if constexpr (Store) s.mf[v] = mf;
  }
#if SPANSHADE_ISA_SIMD
  else {
    float* const fields[7] = {s.mf, s.n0[0], s.n0[1], s.n0[2], s.dn[0], s.dn[1], s.dn[2]};
#if defined(__AVX__)
    __m256 t[2][8];
    for (int h = 0; h < W / 8; ++h) {
      const float* rows[8];
      for (int k = 0; k < 8; ++k) rows[k] = record_of(jobs, v + 8 * h + k, n);
      transpose8(rows, t[h]);
      // m = count - 1, exact in float for any count shade_span accepts (<= 2^20).
      t[h][0] = _mm256_sub_ps(_mm256_cvtepi32_ps(_mm256_castps_si256(t[h][0])), _mm256_set1_ps(1.0f));
      if constexpr (Store) {
        for (int f = 0; f < 7; ++f) _mm256_storeu_ps(fields[f] + v + 8 * h, t[h][f]);
      }
    }
    const auto lanes = [&](int f) SPANSHADE_LAMBDA_INLINE {
      if constexpr (W == 16) {
        return F(_mm512_insertf32x8(_mm512_castps256_ps512(t[0][f]), t[1][f], 1));
      } else {
        return F(t[0][f]);
      }
    };
#elif defined(__SSE__)
    __m128 a[4], b[4];
    for (int k = 0; k < 4; ++k) {
      const float* row = record_of(jobs, v + k, n);
      a[k] = _mm_loadu_ps(row);      // count, n0
      b[k] = _mm_loadu_ps(row + 4);  // dn, padding
    }
    _MM_TRANSPOSE4_PS(a[0], a[1], a[2], a[3]);
    _MM_TRANSPOSE4_PS(b[0], b[1], b[2], b[3]);
    a[0] = _mm_sub_ps(_mm_cvtepi32_ps(_mm_castps_si128(a[0])), _mm_set1_ps(1.0f));
    const __m128 t[7] = {a[0], a[1], a[2], a[3], b[0], b[1], b[2]};
    if constexpr (Store) {
      for (int f = 0; f < 7; ++f) _mm_storeu_ps(fields[f] + v, t[f]);
    }
    const auto lanes = [&](int f) SPANSHADE_LAMBDA_INLINE { return F(t[f]); };
#else
    // No transpose here (NEON): a field at a time through the batch.
    for (int k = 0; k < W; ++k) {
      const Span& sp = jobs[v + k < n ? v + k : n - 1].span;
      s.mf[v + k] = static_cast<float>(sp.count - 1);
      for (int c = 0; c < 3; ++c) {
        s.n0[c][v + k] = sp.n0[c];
        s.dn[c][v + k] = sp.dn[c];
      }
    }
    const auto lanes = [&](int f) SPANSHADE_LAMBDA_INLINE { return F::load_unaligned(fields[f] + v); };
#endif
    mf = lanes(0);
    for (int c = 0; c < 3; ++c) {
      n0[c] = lanes(1 + c);
      dn[c] = lanes(4 + c);
    }
  }
#endif
}
