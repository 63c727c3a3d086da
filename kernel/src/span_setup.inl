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

// Structure of arrays: field[lane]. Filled by setup_batch(). What a method decides per span on top of this
// lives with the method (AdaptiveBatch in method_adaptive.inl).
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
};

// One span of a batch, as the methods see it.
struct SpanSetup {
  const SpanBatch& batch;
  int k;  // lane
  std::int32_t count;
  std::int32_t m;        // intervals between the first and last pixel (count - 1)
  bool careful = false;  // set up by careful_setup: its state may be other than kSpanOk (else never read)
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
  void first_normal(float* out) const noexcept {
    for (int c = 0; c < 3; ++c) out[c] = batch.n0[c][k];
  }
  void last_normal(float* out) const noexcept {
    for (int c = 0; c < 3; ++c) out[c] = batch.nm[c][k];
  }
  bool near_zero() const noexcept { return careful && batch.state[k] == kSpanNearZero; }
};

#include "span_records.inl"

inline float dot3(const float* x, const float* y) noexcept { return x[0] * y[0] + x[1] * y[1] + x[2] * y[2]; }

template <class F>
inline F vabs(F x) noexcept {
  return vmax(x, broadcast<F>(0.0f) - x);
}

// How `exact` gets 1/|P|: IEEE sqrt and one division where that is faster than the estimate + Newton step,
// else the estimate + Newton step, on x86 from |P|^2 stored times 4 (vrsqrt_nr_quad: kQuadQ).
template <class Arch>
inline constexpr bool kSqrtBeatsRsqrt = false;
// Scalar code (one lane): sqrtss and divss beat rsqrtss and its Newton step (docs/EXPERIMENTS.md 20).
template <>
inline constexpr bool kSqrtBeatsRsqrt<ScalarArch> = true;

// What a method's per-span setup computes and keeps. Arch is the kernel's (the lanes of a setup may be
// narrower: a single span is set up in one scalar lane).
template <class Arch, Method M>
inline constexpr bool kQuadQ = M == Method::exact&& kHasQuadRsqrt && !kSqrtBeatsRsqrt<Arch>;
template <class Arch, Method M, Variant V>
struct SetupNeeds {
  static constexpr bool q = M != Method::floor;  // |P|^2 and the near-zero test: the floor normalizes nothing
  static constexpr bool quad_q = kQuadQ<Arch, M>;
  static constexpr bool specular = kSpecular<V>;
  // The last normal and its |P|^2, kept for the methods that read them (unit ends, lyon's scale, adaptive).
  static constexpr bool nm =
      M != Method::floor && M != Method::exact && M != Method::exact_ieee && M != Method::exact_naive;
  // n0, dn and m kept in the batch for the methods that read them (the common paths of the dot-form methods
  // read only the coefficients; the careful path loads the records again).
  static constexpr bool records = M != Method::floor && M != Method::exact && M != Method::exact_ieee;
  static int lights(const Prepared& p) noexcept { return kOneLight<V> ? 1 : p.light_count; }
};

// The near-zero test: |P|^2 is convex in i; its minimum over [0, m] is at an end unless the vertex -q1 / (2 q2)
// lies inside, where it is q0 - q1^2 / (4 q2). Below 1/16 of the larger end (ends more than ~150 deg apart, or a
// normal passing near zero), q0 + i (q1 + i q2) cancels by more than 64x, so such spans take the careful path
// (|P|^2 from the components of P; see shade_exact). Tested without division: q2 > 0 scales both sides. The
// vertex test multiplies squares, so it runs on q scaled by an exact power of two (pow2_scale_for): unscaled,
// 4 q2 q0 underflowed or overflowed for spans this setup does not rescale (|n| ~ 2^-41 or 2^36), and the
// choice of path, hence the bits, depended on the span's magnitude (test_magnitude_sweep.cpp).
// Most spans skip the vertex test: where n0.nm = q0 + (m/2) q1 >= 0 and the shorter end is at least half the
// longer (4 min(q0, qm) >= max), |(1 - t) n0 + t nm|^2 >= (1 - t)^2 q0 + t^2 qm >= min(q0, qm) / 2 >= 2 floor on
// the whole span, twice the floor: far more than the float rounding of the q (a few 1e-7 of the larger end), so
// the vertex test could only pass there; skipping it changes no decision but a false alarm (4 q2 q0 underflowing
// where |dn| < 2^-63 |n0|: docs/MATH.md §5.1). Both tests are plain IEEE operations per lane, so every lane width
// and ISA still decides alike.
inline constexpr float kNearZeroFraction = 0.0625f;  // 1/16: a power of two, so the floor is exact
template <class F>
SPANSHADE_INLINE auto near_zero_of(F q0, F q1, F q2, F qm, F mf) noexcept {
  const F zero = broadcast<F>(0.0f);
  const F floor_q = broadcast<F>(kNearZeroFraction) * vmax(q0, qm);
  const auto vertex_inside = (q1 < zero) & ((zero - q1) < broadcast<F>(2.0f) * q2 * mf);
  const auto ends_small = !(vmin(q0, qm) > floor_q);
  const auto ends_agree = q0 + broadcast<F>(0.5f) * mf * q1 >= zero;          // n0.nm >= 0
  const auto ends_alike = broadcast<F>(4.0f) * vmin(q0, qm) >= vmax(q0, qm);  // lengths within 2x
  const auto clear = ends_agree & ends_alike;
  const auto unclear = vertex_inside & !clear;
  if (__builtin_expect(!any_lane(unclear), 1)) return ends_small | unclear;  // = ends_small (one type per lane width)
  const F shrink = pow2_scale_for(vmax(q0, qm)), shrink2 = shrink * shrink;
  const F q0n = q0 * shrink2, q1n = q1 * shrink2, four_q2n = broadcast<F>(4.0f) * q2 * shrink2;
  const auto dips = unclear & !(four_q2n * q0n - q1n * q1n > four_q2n * (floor_q * shrink2));
  return ends_small | dips;
}

// The bits of 2^-40 and 2^40: spans whose largest end component lies outside take the careful path's rescale.
inline constexpr std::int32_t kSafeLowBits = 0x2B800000, kSafeHighBits = 0x53800000;

// The dot-form coefficients of lanes [v, v + W) of the batch from their n0, dn and m (as load_records gave
// them), and the one test every span pays: true lanes need the careful path (careful_setup), which sorts out
// what (ambient, a rescale, near zero). The test, on the bits (so a denormal the caller's DAZ would read as zero
// counts as tiny): the largest |component| of the ends in [2^-40, 2^40], dn finite, and (for the methods that
// keep |P|^2) not near zero. A one-pixel span never uses its step (a finite but huge dn made |dn|^2 = Inf and
// i * Inf = NaN at i = 0), so its step is zeroed, in these lanes only: the batch keeps the input, so that the
// careful path still sees a NaN or Inf step. Plain IEEE operations, no FMA: the same bits on every ISA.
template <class Arch, class Needs>
SPANSHADE_INLINE auto setup_lanes(const Prepared& p, SpanBatch& s, int v, const typename Lanes<Arch>::F n0[3],
                                  const typename Lanes<Arch>::F dn_in[3], typename Lanes<Arch>::F mf) noexcept {
  using F = typename Lanes<Arch>::F;
  using I = typename Lanes<Arch>::I;
  const F zero = broadcast<F>(0.0f);
  const auto stepping = mf > zero;
  F dn[3], nm[3];
  for (int c = 0; c < 3; ++c) {
    dn[c] = vselect(stepping, dn_in[c], zero);
    nm[c] = n0[c] + mf * dn[c];
    if constexpr (Needs::nm) vstore(&s.nm[c][v], nm[c]);
  }
  I ends = vimax(abs_bits(n0[0]), abs_bits(nm[0]));
  for (int c = 1; c < 3; ++c) ends = vimax(ends, vimax(abs_bits(n0[c]), abs_bits(nm[c])));
  const I steps = vimax(abs_bits(dn_in[0]), vimax(abs_bits(dn_in[1]), abs_bits(dn_in[2])));
  auto odd = (ends < I(kSafeLowBits)) | (ends > I(kSafeHighBits)) | (steps > I(0x7F7FFFFF));
  const auto dot = [](const F* x, const F* y)
                       SPANSHADE_LAMBDA_INLINE { return x[0] * y[0] + x[1] * y[1] + x[2] * y[2]; };
  for (int l = 0; l < Needs::lights(p); ++l) {
    const detail::PreparedLight& L = p.lights[l];
    const F ld[3] = {broadcast<F>(L.l[0]), broadcast<F>(L.l[1]), broadcast<F>(L.l[2])};
    vstore(&s.a[l][v], broadcast<F>(L.kd) * dot(ld, n0));
    vstore(&s.b[l][v], broadcast<F>(L.kd) * dot(ld, dn));
    if constexpr (Needs::specular) {
      const F hd[3] = {broadcast<F>(L.h[0]), broadcast<F>(L.h[1]), broadcast<F>(L.h[2])};
      vstore(&s.e[l][v], dot(hd, n0));
      vstore(&s.f[l][v], dot(hd, dn));
    }
  }
  if constexpr (Needs::q) {
    const F q0 = dot(n0, n0), q1 = broadcast<F>(2.0f) * dot(n0, dn), q2 = dot(dn, dn), qm = dot(nm, nm);
    const F quad = broadcast<F>(4.0f);  // exact: |P|^2 times 4 (a power of two: exact)
    vstore(&s.q0[v], Needs::quad_q ? quad * q0 : q0);
    vstore(&s.q1[v], Needs::quad_q ? quad * q1 : q1);
    vstore(&s.q2[v], Needs::quad_q ? quad * q2 : q2);
    if constexpr (Needs::nm) vstore(&s.qm[v], qm);
    if constexpr (Lanes<Arch>::kWidth == 1) {
      // One lane: a one-pixel span (step zeroed: q1 = q2 = 0, qm = q0 >= 2^-80 where the range test passes) is
      // never near zero, so it skips the test (a 1-px call's largest share on scalar code).
      if (__builtin_expect(stepping, 1)) odd = odd | int_mask(near_zero_of(q0, q1, q2, qm, mf));
    } else {
      odd = odd | int_mask(near_zero_of(q0, q1, q2, qm, mf));
    }
  }
  return odd;
}

// The same from the n0, dn and m the batch holds (the careful path, after the rescale changed some).
template <class Arch, class Needs>
SPANSHADE_INLINE auto setup_lanes(const Prepared& p, SpanBatch& s, int v) noexcept {
  using F = typename Lanes<Arch>::F;
  F n0[3], dn[3];
  for (int c = 0; c < 3; ++c) {
    n0[c] = vload_lanes<Arch>(&s.n0[c][v]);
    dn[c] = vload_lanes<Arch>(&s.dn[c][v]);
  }
  return setup_lanes<Arch, Needs>(p, s, v, n0, dn, vload_lanes<Arch>(&s.mf[v]));
}

// The careful path's classification of lanes [v, v + W) from the n0, dn and m the batch holds: each lane's
// state (s.state) and whether it needs a rescale (s.rescale); returns the lanes not in state kSpanOk. Every span
// setup_lanes passes is ok here, with no rescale, so a span's result does not depend on its batch.
template <class Arch>
SPANSHADE_INLINE auto lane_states(const SpanBatch& s, int v, std::int32_t* state, std::int32_t* rescale) noexcept {
  using F = typename Lanes<Arch>::F;
  const F zero = broadcast<F>(0.0f);
  F n0[3], dn[3], nm[3];
  const F mf = vload_lanes<Arch>(&s.mf[v]);
  // x - x == 0 only for finite x: one test catches NaN and Inf in the inputs (the step's too, zeroed below for
  // a one-pixel span as setup_lanes zeroes it).
  F probe = zero;
  const auto stepping = mf > zero;
  for (int c = 0; c < 3; ++c) {
    n0[c] = vload_lanes<Arch>(&s.n0[c][v]);
    dn[c] = vload_lanes<Arch>(&s.dn[c][v]);
    probe = probe + (n0[c] - n0[c]) + (dn[c] - dn[c]);
    dn[c] = vselect(stepping, dn[c], zero);
    nm[c] = n0[c] + mf * dn[c];
  }
  F big = zero;
  for (int c = 0; c < 3; ++c) big = vmax(big, vmax(vabs(n0[c]), vabs(nm[c])));
  const auto dot = [](const F* x, const F* y)
                       SPANSHADE_LAMBDA_INLINE { return x[0] * y[0] + x[1] * y[1] + x[2] * y[2]; };
  const auto near_zero = near_zero_of(dot(n0, n0), broadcast<F>(2.0f) * dot(n0, dn), dot(dn, dn), dot(nm, nm), mf);
  const auto ambient = (!(probe == zero)) | (!(big > zero)) | (!(big <= broadcast<F>(0x1.fffffep127f)));
  store_codes<Arch>(state,
                    vselect(ambient, broadcast<F>(float(kSpanAmbient)),
                            vselect(near_zero, broadcast<F>(float(kSpanNearZero)), broadcast<F>(float(kSpanOk)))));
  // Finite lanes outside the safe range, including those that read as all-zero: under the caller's DAZ a
  // denormal input reads as zero, so only a look at its bits (rescale_batch) can tell. An end n0 + m dn that
  // overflows (big = Inf) is huge too: every pixel's normal may still be representable, and the rescale brings
  // the whole span into range.
  const auto tiny = big < broadcast<F>(0x1p-40f), huge = !(big <= broadcast<F>(0x1p40f));
  store_codes<Arch>(rescale, vselect((probe == zero) & (tiny | huge), broadcast<F>(1.0f), zero));
  return ambient | near_zero;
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

// Rare: spans whose normals are huge or tiny (lane_states flagged them in s.rescale). Scale their inputs by a
// power of two so squares can neither overflow nor go denormal (exact: no direction and no ratio changes),
// then redo their setup. Done on the bits, so that denormal inputs are scaled up the same whether or not the
// caller runs with DAZ/FTZ. Only the lanes that asked change, so a span's result never depends on whether
// another span of its batch needed this path (shade_spans == shade_span, bit for bit).
template <class Arch, class Needs>
void rescale_batch(const Prepared& p, const SpanJob* jobs, int n, SpanBatch& s) noexcept {
  constexpr int W = Lanes<Arch>::kWidth;
  const int lanes = (n + W - 1) / W * W;
  for (int k = 0; k < n; ++k) {
    if (!s.rescale[k]) continue;
    const Span& sp = jobs[k].span;
    const int reach = ceil_log2(sp.count);  // |m dn| < 2^reach |dn|
    int top = kNoExponent;
    for (int c = 0; c < 3; ++c) {
      top = exponent_bits(sp.n0[c]) > top ? exponent_bits(sp.n0[c]) : top;
      // A one-pixel span never uses dn (m = 0): a large dn must not keep a tiny n0 from being scaled up
      // (n0 ~ 2^-77 with dn ~ 2^-5 would shade ambient only, its |n0|^2 underflowing).
      if (sp.count > 1) top = exponent_bits(sp.dn[c]) + reach > top ? exponent_bits(sp.dn[c]) + reach : top;
    }
    if (top == kNoExponent || (top >= -40 && top <= 40)) continue;
    for (int c = 0; c < 3; ++c) {
      s.n0[c][k] = scale_bits(sp.n0[c], -top);
      // ... and scaled with n0 it may overflow: |dn|^2 = inf times i = 0 is NaN (exact-ieee would shade 1).
      s.dn[c][k] = sp.count > 1 ? scale_bits(sp.dn[c], -top) : 0.0f;
    }
  }
  alignas(64) std::int32_t again[kBatch];  // a rescaled span asks no more: these codes are not read
  for (int v = 0; v < lanes; v += W) {
    setup_lanes<Arch, Needs>(p, s, v);
    lane_states<Arch>(s, v, &s.state[v], &again[v]);
  }
}

// The careful path of a batch whose common test failed (setup_batch): the records loaded again and kept, each
// lane's state, the rescale of the lanes that need one, and a method's own per-lane decisions (classify).
template <class Arch, class Needs, class Batch, class Classify>
void careful_setup(const Prepared& p, const SpanJob* jobs, int n, Batch& s, Classify&& classify) noexcept {
  using F = typename Lanes<Arch>::F;
  constexpr int W = Lanes<Arch>::kWidth;
  const int lanes = (n + W - 1) / W * W;
  bool rescale = false;
  for (int v = 0; v < lanes; v += W) {
    F n0[3], dn[3], mf;
    load_records<Arch>(jobs, n, v, s, n0, dn, mf);
    setup_lanes<Arch, Needs>(p, s, v, n0, dn, mf);
    lane_states<Arch>(s, v, &s.state[v], &s.rescale[v]);
    for (int k = v; k < v + W; ++k) rescale = rescale || s.rescale[k] != 0;
  }
  if (rescale) rescale_batch<Arch, Needs>(p, jobs, n, s);
  for (int v = 0; v < lanes; v += W) classify(s, v);
}

// Loads spans [0, n) of jobs (n <= kBatch) into the batch and computes their setup; classify(s, v) then adds
// a method's own per-lane decisions. Lanes past n repeat span n - 1 (never shaded). Returns false if any span
// needs the careful path (bad input, a rescale, a near-zero |P|): the one test of the batch, so that a common
// batch shades every span with no test of its state; the caller then runs careful_setup.
template <class Arch, class Needs, class Batch, class Classify>
SPANSHADE_INLINE bool setup_batch(const Prepared& p, const SpanJob* jobs, int n, Batch& s,
                                  Classify&& classify) noexcept {
  using F = typename Lanes<Arch>::F;
  constexpr int W = Lanes<Arch>::kWidth;
  const int lanes = (n + W - 1) / W * W;
  bool odd = false;
  for (int v = 0; v < lanes; v += W) {
    F n0[3], dn[3], mf;
    load_records<Arch, Needs::records>(jobs, n, v, s, n0, dn, mf);
    odd = any_lane(setup_lanes<Arch, Needs>(p, s, v, n0, dn, mf)) || odd;
  }
  if (__builtin_expect(odd, 0)) return false;
  for (int v = 0; v < lanes; v += W) classify(s, v);
  return true;
}

// Unit vector and length of v (IEEE sqrt and division; identical on every ISA).
inline float normalize3(const float* v, float* out) noexcept {
  const float len = std::sqrt(dot3(v, v));
  const float inv = len > 0.0f ? 1.0f / len : 0.0f;
  for (int k = 0; k < 3; ++k) out[k] = v[k] * inv;
  return len;
}
