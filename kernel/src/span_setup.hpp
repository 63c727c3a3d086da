// Per-span setup shared by every method, done for kBatch spans at once in SIMD lanes (one span per lane):
// sanitize the normals, rescale them into a safe range, and turn each span into "dot form", where every
// quantity a pixel needs is a polynomial in its index i:
//   P(i)   = n0 + i dn                      (unnormalized normal, affine in screen x; docs/MATH.md §1.3)
//   |P|^2  = q0 + i (q1 + i q2)             (quadratic)
//   kd L.P = a + i b,   H.P = e + i f       (linear; docs/MATH.md §5.1, §5.3)
// Spans are short (4-9 px median on real meshes), so this setup costs as much as the pixels; across spans
// it vectorizes perfectly. Plain IEEE float operations without FMA (the library is built with
// -ffp-contract=off), the same per lane on every ISA, so the ISAs differ only where per-pixel code lets them.
// Included inside namespace spanshade::SPANSHADE_ISA_NS by kernels.hpp.

using detail::Prepared;
using detail::SpanArgs;

inline constexpr int kBatch = 16;  // spans per setup batch: a multiple of every ISA's width

enum SpanState : std::int32_t { kSpanOk = 0, kSpanAmbient = 1, kSpanNearZero = 2 };

// Structure of arrays: field[lane]. Filled by setup_batch().
struct SpanBatch {
  alignas(64) float n0[3][kBatch];
  alignas(64) float dn[3][kBatch];
  alignas(64) float nm[3][kBatch];  // normal at the last pixel, n0 + m dn
  alignas(64) float mf[kBatch];     // m = count - 1, as float
  alignas(64) float q0[kBatch], q1[kBatch], q2[kBatch], qm[kBatch];
  alignas(64) float a[kMaxLights][kBatch], b[kMaxLights][kBatch];
  alignas(64) float e[kMaxLights][kBatch], f[kMaxLights][kBatch];
  alignas(64) std::int32_t state[kBatch];
  alignas(64) std::int32_t rescale[kBatch];  // lanes whose normals setup_lanes found outside the safe range
  // adaptive only (classify_lanes in method_adaptive.hpp): which normalization each span needs.
  alignas(64) std::int32_t tier[kBatch];
  alignas(64) float fit_error[kBatch];  // tier 1's error bound for the whole span (it scales with length^3)
  alignas(64) float a2[kMaxLights][kBatch], e2[kMaxLights][kBatch];  // tiers 0-1: kd L.N ~ a + i (b + i a2), likewise H.N
};

// One span of a batch, as the methods see it.
struct SpanSetup {
  const SpanBatch& batch;
  int k;          // lane
  std::int32_t count;
  std::int32_t m;  // intervals between the first and last pixel (count - 1)
  float q0() const noexcept { return batch.q0[k]; }
  float q1() const noexcept { return batch.q1[k]; }
  float q2() const noexcept { return batch.q2[k]; }
  float qm() const noexcept { return batch.qm[k]; }
  float a(int l) const noexcept { return batch.a[l][k]; }
  float b(int l) const noexcept { return batch.b[l][k]; }
  float e(int l) const noexcept { return batch.e[l][k]; }
  float f(int l) const noexcept { return batch.f[l][k]; }
  float n0(int c) const noexcept { return batch.n0[c][k]; }
  float dn(int c) const noexcept { return batch.dn[c][k]; }
  void first_normal(float* out) const noexcept { for (int c = 0; c < 3; ++c) out[c] = batch.n0[c][k]; }
  void last_normal(float* out) const noexcept { for (int c = 0; c < 3; ++c) out[c] = batch.nm[c][k]; }
  bool near_zero() const noexcept { return batch.state[k] == kSpanNearZero; }
  int tier() const noexcept { return batch.tier[k]; }
  float fit_error() const noexcept { return batch.fit_error[k]; }
  float a2(int l) const noexcept { return batch.a2[l][k]; }
  float e2(int l) const noexcept { return batch.e2[l][k]; }
};

inline float dot3(const float* x, const float* y) noexcept { return x[0] * y[0] + x[1] * y[1] + x[2] * y[2]; }

template <class F>
inline F vabs(F x) noexcept { return vmax(x, broadcast<F>(0.0f) - x); }

// The dot-form coefficients of lanes [v, v + W) of the batch (inputs n0, dn and mf already in place).
// Returns the lanes that need a rescale (largest end component outside [2^-40, 2^40]).
template <class Arch>
inline auto setup_lanes(const Prepared& p, SpanBatch& s, int v) noexcept {
  using F = typename Lanes<Arch>::F;
  const F zero = broadcast<F>(0.0f);
  F n0[3], dn[3], nm[3];
  const F mf = vload_lanes<Arch>(&s.mf[v]);
  // x - x == 0 only for finite x: one test catches NaN and Inf in the inputs. A one-pixel span never uses its
  // step (a finite but huge dn made |dn|^2 = Inf and i * Inf = NaN at i = 0), so its step is zeroed here, in
  // these lanes only: the batch keeps the input, so that a second pass (the rescale) still sees a NaN/Inf step
  // (storing the zero made such a span lit in a batch that rescaled another span: shade_spans != shade_span,
  // found by fuzz_span).
  F probe = zero;
  const auto stepping = mf > zero;
  for (int c = 0; c < 3; ++c) {
    n0[c] = vload_lanes<Arch>(&s.n0[c][v]);
    dn[c] = vload_lanes<Arch>(&s.dn[c][v]);
    probe = probe + (n0[c] - n0[c]) + (dn[c] - dn[c]);
    dn[c] = vselect(stepping, dn[c], zero);
    nm[c] = n0[c] + mf * dn[c];
    vstore(&s.nm[c][v], nm[c]);
  }
  F big = zero;
  for (int c = 0; c < 3; ++c) big = vmax(big, vmax(vabs(n0[c]), vabs(nm[c])));
  const auto dot = [](const F* x, const F* y) { return x[0] * y[0] + x[1] * y[1] + x[2] * y[2]; };
  const F q0 = dot(n0, n0), q1 = broadcast<F>(2.0f) * dot(n0, dn), q2 = dot(dn, dn), qm = dot(nm, nm);
  vstore(&s.q0[v], q0);
  vstore(&s.q1[v], q1);
  vstore(&s.q2[v], q2);
  vstore(&s.qm[v], qm);
  for (int l = 0; l < p.light_count; ++l) {
    const detail::PreparedLight& L = p.lights[l];
    const F ld[3] = {broadcast<F>(L.l[0]), broadcast<F>(L.l[1]), broadcast<F>(L.l[2])};
    vstore(&s.a[l][v], broadcast<F>(L.kd) * dot(ld, n0));
    vstore(&s.b[l][v], broadcast<F>(L.kd) * dot(ld, dn));
    const F hd[3] = {broadcast<F>(L.h[0]), broadcast<F>(L.h[1]), broadcast<F>(L.h[2])};  // zero if no specular
    vstore(&s.e[l][v], dot(hd, n0));
    vstore(&s.f[l][v], dot(hd, dn));
  }
  // |P|^2 is convex in i; its minimum over [0, m] is at an end unless the vertex -q1 / (2 q2) lies inside,
  // where it is q0 - q1^2 / (4 q2). Below 1/16 of the larger end (ends more than ~150 deg apart, or a normal
  // passing near zero), q0 + i (q1 + i q2) cancels by more than 64x, so such spans take the careful path
  // (|P|^2 from the components of P; see shade_exact). Tested without division: q2 > 0 scales both sides. The
  // vertex test multiplies squares, so it runs on q scaled by an exact power of two (pow2_scale_for): unscaled,
  // 4 q2 q0 underflowed or overflowed for spans this setup does not rescale (|n| ~ 2^-41 or 2^36), and the
  // choice of path, hence the bits, depended on the span's magnitude (test_magnitude_sweep.cpp).
  const F floor_q = broadcast<F>(0.0625f) * vmax(q0, qm);
  const auto vertex_inside = (q1 < zero) & ((zero - q1) < broadcast<F>(2.0f) * q2 * mf);
  const F shrink = pow2_scale_for(vmax(q0, qm)), shrink2 = shrink * shrink;
  const F q0n = q0 * shrink2, q1n = q1 * shrink2, four_q2n = broadcast<F>(4.0f) * q2 * shrink2;
  const auto dips = vertex_inside & !(four_q2n * q0n - q1n * q1n > four_q2n * (floor_q * shrink2));
  const auto near_zero = (!(vmin(q0, qm) > floor_q)) | dips;
  const auto ambient = (!(probe == zero)) | (!(big > zero)) | (!(big <= broadcast<F>(0x1.fffffep127f)));
  const F state = vselect(ambient, broadcast<F>(float(kSpanAmbient)),
                          vselect(near_zero, broadcast<F>(float(kSpanNearZero)), broadcast<F>(float(kSpanOk))));
  store_codes<Arch>(&s.state[v], state);
  // Finite lanes outside the safe range, including those that read as all-zero: under the caller's DAZ a
  // denormal input reads as zero, so only a look at its bits (in setup_batch) can tell. An end n0 + m dn that
  // overflows (big = Inf) is huge too: every pixel's normal may still be representable (issue 14 item 3), and
  // the rescale brings the whole span into range.
  const auto tiny = big < broadcast<F>(0x1p-40f), huge = !(big <= broadcast<F>(0x1p40f));
  return (probe == zero) & (tiny | huge);
}

// Power-of-two scaling on the bits of a float, independent of DAZ/FTZ (rare path only).
inline constexpr int kNoExponent = -100000;
inline std::uint32_t float_bits(float x) noexcept {
  std::uint32_t b;
  std::memcpy(&b, &x, sizeof b);
  return b;
}
// floor(log2 |x|) for finite non-zero x, denormals included; kNoExponent for zero, NaN and Inf.
inline int exponent_bits(float x) noexcept {
  const std::uint32_t b = float_bits(x) & 0x7FFFFFFFu;
  const int e = static_cast<int>(b >> 23);
  if (e == 255 || b == 0) return kNoExponent;
  if (e > 0) return e - 127;
  return 31 - __builtin_clz(b) - 149;  // denormal: value = mantissa * 2^-149
}
// x * 2^shift, exactly where the result is a normal float; 0 where it would fall below the normal range
// (such a component is at most 2^-126 of the span's largest, far below float resolution).
inline float scale_bits(float x, int shift) noexcept {
  const std::uint32_t b = float_bits(x);
  const std::uint32_t sign = b & 0x80000000u, mag = b & 0x7FFFFFFFu;
  const int e = exponent_bits(x);
  if (e == kNoExponent) return x;  // zero stays zero (NaN/Inf never get here)
  const int target = e + shift;
  if (target < -126) return sign ? -0.0f : 0.0f;
  // Normalize the significand to 1.f with 23 fraction bits (denormals have no implicit bit).
  const std::uint32_t frac = (mag >> 23) ? (mag & 0x7FFFFFu) : ((mag << (23 - (e + 149))) & 0x7FFFFFu);
  const std::uint32_t out = sign | (static_cast<std::uint32_t>(target + 127) << 23) | frac;
  float r;
  std::memcpy(&r, &out, sizeof r);
  return r;
}
inline int ceil_log2(std::int32_t count) noexcept {
  int j = 0;
  while ((std::int64_t{1} << j) < count) ++j;
  return j;
}

inline bool any_lane(bool m) noexcept { return m; }
#if SPANSHADE_ISA_SIMD
template <class A>
inline bool any_lane(xsimd::batch_bool<float, A> m) noexcept { return xsimd::any(m); }
#endif

// Loads spans [0, n) of jobs (n <= kBatch) into the batch and computes their setup. Unused lanes get a
// harmless unit normal and count 0.
template <class Arch, class Classify>
inline void setup_batch(const Prepared& p, const SpanJob* jobs, int n, SpanBatch& s, Classify&& classify) noexcept {
  constexpr int W = Lanes<Arch>::kWidth;
  const int lanes = (n + W - 1) / W * W;
  // Unused lanes get a harmless unit normal and m = 0: whole-vector stores (a loop over them becomes
  // memset calls, which for a single span cost more than its setup).
  using F = typename Lanes<Arch>::F;
  for (int v = 0; v < lanes; v += W) {
    for (int c = 0; c < 3; ++c) {
      vstore(&s.n0[c][v], broadcast<F>(c == 2 ? 1.0f : 0.0f));
      vstore(&s.dn[c][v], broadcast<F>(0.0f));
    }
    vstore(&s.mf[v], broadcast<F>(0.0f));
  }
  // Array of structures to structure of arrays: straight copies, no per-field branch (this loop is a large
  // part of the per-span cost on short spans).
  for (int k = 0; k < n; ++k) {
    const Span& sp = jobs[k].span;
    s.n0[0][k] = sp.n0[0];
    s.n0[1][k] = sp.n0[1];
    s.n0[2][k] = sp.n0[2];
    s.dn[0][k] = sp.dn[0];
    s.dn[1][k] = sp.dn[1];
    s.dn[2][k] = sp.dn[2];
    s.mf[k] = static_cast<float>(sp.count - 1);
  }
  bool rescale = false;
  for (int v = 0; v < lanes; v += W) {
    const auto needs = setup_lanes<Arch>(p, s, v);
    // Remember which lanes asked: only those are rescaled below, so a span's result never depends on
    // whether another span of its batch needed the rare path (shade_spans == shade_span, bit for bit).
    store_codes<Arch>(&s.rescale[v], vselect(needs, broadcast<F>(1.0f), broadcast<F>(0.0f)));
    rescale = any_lane(needs) || rescale;
  }
  if (__builtin_expect(!rescale, 1)) {
    for (int v = 0; v < lanes; v += W) classify(s, v);
    return;
  }
  // Rare: a span whose normals are huge or tiny. Scale its inputs by a power of two so squares can neither
  // overflow nor go denormal (exact: no direction and no ratio changes), then redo the batch. Done on the
  // bits, so that denormal inputs are scaled up the same whether or not the caller runs with DAZ/FTZ.
  for (int k = 0; k < n; ++k) {
    if (!s.rescale[k]) continue;
    const Span& sp = jobs[k].span;
    const int reach = ceil_log2(sp.count);  // |m dn| < 2^reach |dn|
    int top = kNoExponent;
    for (int c = 0; c < 3; ++c) {
      top = exponent_bits(sp.n0[c]) > top ? exponent_bits(sp.n0[c]) : top;
      // A one-pixel span never uses dn (m = 0): a large dn must not keep a tiny n0 from being scaled up
      // (fuzz_span: n0 ~ 2^-77 with dn ~ 2^-5 shaded ambient only, its |n0|^2 underflowing).
      if (sp.count > 1) top = exponent_bits(sp.dn[c]) + reach > top ? exponent_bits(sp.dn[c]) + reach : top;
    }
    if (top == kNoExponent || (top >= -40 && top <= 40)) continue;
    for (int c = 0; c < 3; ++c) {
      s.n0[c][k] = scale_bits(sp.n0[c], -top);
      // ... and scaled with n0 it may overflow: |dn|^2 = inf times i = 0 is NaN (fuzz_span: exact-ieee gave 1).
      s.dn[c][k] = sp.count > 1 ? scale_bits(sp.dn[c], -top) : 0.0f;
    }
  }
  for (int v = 0; v < lanes; v += W) setup_lanes<Arch>(p, s, v);
  for (int v = 0; v < lanes; v += W) classify(s, v);
}

// Unit vector and length of v (IEEE sqrt and division; identical on every ISA).
inline float normalize3(const float* v, float* out) noexcept {
  const float len = std::sqrt(dot3(v, v));
  const float inv = len > 0.0f ? 1.0f / len : 0.0f;
  for (int k = 0; k < 3; ++k) out[k] = v[k] * inv;
  return len;
}
