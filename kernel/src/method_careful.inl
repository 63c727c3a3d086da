// The careful exact path: spans whose |P(i)| comes near zero or whose ends are far apart (the setup's
// kSpanNearZero). Every exact method and the methods that fall back to exact (lyon, angular, bisection,
// adaptive) shade such spans here, so they agree on every ISA (IEEE operations only, no FMA: exact-ieee stays
// bit-identical) and are accurate at any conditioning:
//   - P(i) = n0 + i dn loses its direction to cancellation where |P(i)| << |n0| + i |dn| (condition number
//     kappa up to 1e7 in hostile inputs: LSBs off). Recentred on the pixel c nearest the vertex of |P|^2
//     (computed once per span in double), P(i) = P(c) + (i - c) dn has |P(c)| <= |P(i)| and |(i - c) dn| <=
//     2 |P(i)| (P(t*) is perpendicular to dn at the vertex t*), so each component is within ~4u |P(i)|: kappa
//     does not enter.
//   - The span is scaled by a power of two so that its longest end component is ~2^60: |P|^2 of any pixel at
//     least 2^-90 of that is a normal float, with or without the caller's FTZ/DAZ (unscaled, a pixel 2^-25
//     below its span's largest normal can have a denormal |P|^2). Shorter pixels, and zero ones, shade with
//     ambient only (0^0 = 1 of a zero normal must not light it).
// Out of line: it is rare on meshes (silhouette spans) and must not grow the fast loops.
// Included inside namespace spanshade::SPANSHADE_ISA_NS by kernels.hpp.

// The recentred, rescaled span: P(i) = nc + (i - c) dn, for the careful path and gouraud's zero pixels.
struct Recentred {
  float nc[3], dn[3];
  float c;         // pixel index of nc
  bool zero_at_c;  // P(c) == 0 exactly (in real arithmetic)
};
inline constexpr int kCarefulTopExponent = 60;         // the longest end component is scaled into [2^60, 2^61)
inline constexpr float kCarefulMinLength2 = 0x1p-60f;  // scaled |P|^2 below this shades as a zero normal

// Components below the normal range are flushed here, explicitly, so that FTZ/DAZ cannot change them.
inline float flushed(double x) noexcept { return std::fabs(x) < 0x1p-126 ? 0.0f : static_cast<float>(x); }

// x as a double, exactly, on its bits: the caller's DAZ would read a float denormal as zero in a conversion.
// (triangle_state.cpp has its own copy: an inline function shared with code outside the ISA units would be one
// COMDAT, compiled with whichever unit's flags the linker keeps.)
inline double exact_double(float x) noexcept {
  const std::uint32_t b = float_bits(x);
  if ((b & 0x7F800000u) != 0) return double(x);
  const double mag = double(b & 0x7FFFFFu) * 0x1p-149;  // an integer converts exactly; the product is normal
  return (b >> 31) != 0 ? -mag : mag;
}

// The power of two that brings a span's longest end component `big` into [2^60, 2^61) (1 for a zero span).
inline double careful_scale(double big) noexcept {
  return big > 0.0 ? std::ldexp(1.0, kCarefulTopExponent - std::ilogb(big)) : 1.0;
}

// The pixel in [0, m] nearest the vertex of |a0 + t da|^2: where an affine vector is shortest.
inline double shortest_pixel(const double* a0, const double* da, double m) noexcept {
  const double dd = da[0] * da[0] + da[1] * da[1] + da[2] * da[2];
  const double t = dd > 0.0 ? -(a0[0] * da[0] + a0[1] * da[1] + a0[2] * da[2]) / dd : 0.0;
  return std::floor(std::fmin(std::fmax(t, 0.0), m) + 0.5);
}

// n0, dn: the span's first normal and step; m: its intervals (count - 1).
inline Recentred recentre(const float* n0_in, const float* dn_in, std::int32_t m) noexcept {
  double n0[3], dn[3], nm[3];
  for (int k = 0; k < 3; ++k) {
    n0[k] = exact_double(n0_in[k]);
    dn[k] = m > 0 ? exact_double(dn_in[k]) : 0.0;
    nm[k] = n0[k] + double(m) * dn[k];
  }
  const double c = shortest_pixel(n0, dn, double(m));
  double big = 0.0, nc[3];
  for (int k = 0; k < 3; ++k) {
    nc[k] = n0[k] + c * dn[k];  // c dn is exact in double (c < 2^21, dn has 24 bits); one rounding
    big = std::fmax(big, std::fmax(std::fabs(n0[k]), std::fabs(nm[k])));
  }
  Recentred r;
  r.c = static_cast<float>(c);
  // x + y == 0 in IEEE arithmetic only if x == -y: the test is exact.
  r.zero_at_c = nc[0] == 0.0 && nc[1] == 0.0 && nc[2] == 0.0;
  const double scale = careful_scale(big);  // a power of two: the products are exact
  for (int k = 0; k < 3; ++k) {
    r.nc[k] = flushed(nc[k] * scale);
    r.dn[k] = flushed(dn[k] * scale);
  }
  return r;
}

inline Recentred recentre(const SpanSetup& s) noexcept {
  float n0[3], dn[3];
  for (int k = 0; k < 3; ++k) {
    n0[k] = s.n0(k);
    dn[k] = s.dn(k);
  }
  return recentre(n0, dn, s.m);
}

template <class Arch, Variant V>
__attribute__((noinline)) void shade_exact_careful(const Prepared& p, const SpanArgs& args,
                                                   const SpanSetup& s) noexcept {
  using F = typename Lanes<Arch>::F;
  const Recentred r = recentre(s);
  const F c = broadcast<F>(r.c);
  const F ambient = broadcast<F>(p.ambient);
  for_each_vector<Arch, kSpecular<V>>(p, args, [&](F idx) SPANSHADE_LAMBDA_INLINE {
    const F j = idx - c;  // exact: small integers
    const F px = broadcast<F>(r.nc[0]) + j * broadcast<F>(r.dn[0]);
    const F py = broadcast<F>(r.nc[1]) + j * broadcast<F>(r.dn[1]);
    const F pz = broadcast<F>(r.nc[2]) + j * broadcast<F>(r.dn[2]);
    const F q = px * px + py * py + pz * pz;
    const auto live = q >= broadcast<F>(kCarefulMinLength2);
    const F inv = vdiv(broadcast<F>(1.0f), vsqrt(vselect(live, q, broadcast<F>(1.0f))));
    const F nx = px * inv, ny = py * inv, nz = pz * inv;
    const F lit = shade_unit<Arch, V>(p, [&](int l, F& d, F& sp) SPANSHADE_LAMBDA_INLINE {
      const detail::PreparedLight& L = p.lights[l];
      d = broadcast<F>(L.kd) * (nx * broadcast<F>(L.l[0]) + ny * broadcast<F>(L.l[1]) + nz * broadcast<F>(L.l[2]));
      sp = nx * broadcast<F>(L.h[0]) + ny * broadcast<F>(L.h[1]) + nz * broadcast<F>(L.h[2]);
    });
    return vselect(live, lit, ambient);
  });
}
