// Per-span setup shared by every method: sanitize the normals, rescale them into a safe range, and
// turn the span into "dot form": every quantity a pixel needs is a polynomial in its index i.
//   P(i)   = n0 + i dn                      (unnormalized normal, affine in screen x; MATH.md 8.1)
//   |P|^2  = q0 + i (q1 + i q2)             (quadratic)
//   kd L.P = a + i b,   H.P = e + i f       (linear; MATH.md 5, "exact, scalar form")
// Scalar float code with no FMA (the library is built with -ffp-contract=off), so it rounds the same
// in every ISA translation unit: the ISAs differ only where the per-pixel code lets them.
// Included inside namespace spanshade::SPANSHADE_ISA_NS by kernels.hpp.

using detail::Prepared;
using detail::SpanArgs;

struct SpanSetup {
  std::int32_t count;
  std::int32_t m;           // intervals between the first and last pixel (count - 1)
  float n0[3], dn[3];       // rescaled by a power of two (direction and ratios unchanged)
  float nm[3];              // normal at the last pixel, n0 + m dn
  float q0, q1, q2;         // |P(i)|^2 = q0 + i (q1 + i q2)
  float qm;                 // |P(m)|^2
  float a[kMaxLights], b[kMaxLights];  // kd_l L_l.P(i) = a + i b
  float e[kMaxLights], f[kMaxLights];  // H_l.P(i) = e + i f
  bool near_zero;           // |P| may come close to 0 inside the span: per-pixel guard needed
};

inline float dot3(const float* x, const float* y) noexcept { return x[0] * y[0] + x[1] * y[1] + x[2] * y[2]; }

inline float max_abs3(const float* v) noexcept {
  float r = std::fabs(v[0]);
  r = std::fabs(v[1]) > r ? std::fabs(v[1]) : r;
  return std::fabs(v[2]) > r ? std::fabs(v[2]) : r;
}

// Fills s; returns false when the span must be shaded with ambient only (NaN/Inf input or all-zero normal).
inline bool setup_span(const Prepared& p, const SpanArgs& args, SpanSetup& s) noexcept {
  s.count = args.count;
  s.m = args.count - 1;
  const float mf = static_cast<float>(s.m);
  float n0[3], dn[3], nm[3];
  for (int k = 0; k < 3; ++k) {
    n0[k] = args.n0[k];
    dn[k] = args.dn[k];
    nm[k] = n0[k] + mf * dn[k];
  }
  // One test catches NaN and Inf anywhere (Inf - Inf and NaN compare false): x - x == 0 only for finite x.
  float probe = 0.0f;
  for (int k = 0; k < 3; ++k) probe += (n0[k] - n0[k]) + (dn[k] - dn[k]) + (nm[k] - nm[k]);
  if (!(probe == 0.0f)) return false;

  // Rescale so the largest end component lies in [2^-1, 2^1): squares can neither overflow nor go denormal,
  // whatever the caller's normal lengths (exact: a power of two changes no direction and no ratio).
  const float big = std::fmax(max_abs3(n0), max_abs3(nm));
  if (!(big > 0.0f)) return false;
  if (big < 0x1p-40f || big > 0x1p40f) {
    int exp2 = 0;
    std::frexp(big, &exp2);
    for (int k = 0; k < 3; ++k) {
      n0[k] = std::ldexp(n0[k], -exp2);
      dn[k] = std::ldexp(dn[k], -exp2);
      nm[k] = std::ldexp(nm[k], -exp2);
    }
  }
  for (int k = 0; k < 3; ++k) {
    s.n0[k] = n0[k];
    s.dn[k] = dn[k];
    s.nm[k] = nm[k];
  }
  s.q0 = dot3(n0, n0);
  s.q1 = 2.0f * dot3(n0, dn);
  s.q2 = dot3(dn, dn);
  s.qm = dot3(nm, nm);
  for (int l = 0; l < p.light_count; ++l) {
    const detail::PreparedLight& L = p.lights[l];
    s.a[l] = L.kd * dot3(L.l, n0);
    s.b[l] = L.kd * dot3(L.l, dn);
    s.e[l] = dot3(L.h, n0);
    s.f[l] = dot3(L.h, dn);
  }
  // |P|^2 is convex in i; its minimum over [0, m] is at an end unless the vertex lies inside.
  float qmin = std::fmin(s.q0, s.qm);
  if (s.q2 > 0.0f) {
    const float vertex = -s.q1 / (2.0f * s.q2);
    if (vertex > 0.0f && vertex < mf) qmin = s.q0 - s.q1 * s.q1 / (4.0f * s.q2);
  }
  // Below 1e-4 of the larger end, cancellation in q0 + i(q1 + i q2) could matter: take the guarded path.
  s.near_zero = !(qmin > 1e-4f * std::fmax(s.q0, s.qm));
  return true;
}

// Unit vector and length of v (IEEE sqrt and division; identical on every ISA).
inline float normalize3(const float* v, float* out) noexcept {
  const float len = std::sqrt(dot3(v, v));
  const float inv = len > 0.0f ? 1.0f / len : 0.0f;
  for (int k = 0; k < 3; ++k) out[k] = v[k] * inv;
  return len;
}
