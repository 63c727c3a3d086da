// Gouraud: shade the two span ends exactly (pow included), interpolate the intensity. Worst-case diffuse error
// for unit ends kd max(sin(psi/2)/2, 1 - cos(psi/2)): the terminator, and beyond ~106 deg the interpolated
// normal's shortfall; highlights inside the span are lost (docs/MATH.md §5.5).
// Included inside namespace spanshade::SPANSHADE_ISA_NS by kernels.hpp.

// Exact shading of one unit direction u, in scalar IEEE float: the same on every ISA.
template <Variant V>
inline float shade_direction(const Prepared& p, const float* u) noexcept {
  return shade_unit<ScalarArch, V>(p, [&](int l, float& d, float& sp) {
    d = p.lights[l].kd * dot3(p.lights[l].l, u);
    sp = dot3(p.lights[l].h, u);
  });
}

// An end of a common span (both ends' |P|^2 in the normal range, setup_lanes): normalized in float. A zero normal
// shades ambient only (not ambient + ks, which 0^0 = 1 would give).
template <Variant V>
inline float shade_end(const Prepared& p, const float* n) noexcept {
  float u[3];
  return normalize3(n, u) > 0.0f ? shade_direction<V>(p, u) : p.ambient;
}

// Pixel i of a near-zero span, from the careful path's recentred, scaled form in double: the same zero rule as
// shade_exact_careful (scaled |P|^2 below kCarefulMinLength2 is ambient only), so that an end far shorter than
// the span's largest normal is judged the same with or without the caller's FTZ/DAZ, as exact judges it.
template <Variant V>
inline float shade_careful_end(const Prepared& p, const Recentred& r, double i) noexcept {
  double e[3], q = 0.0;
  for (int k = 0; k < 3; ++k) {
    e[k] = double(r.nc[k]) + (i - double(r.c)) * double(r.dn[k]);
    q += e[k] * e[k];
  }
  if (!(q >= double(kCarefulMinLength2))) return p.ambient;
  const double len = std::sqrt(q);
  const float u[3] = {static_cast<float>(e[0] / len), static_cast<float>(e[1] / len), static_cast<float>(e[2] / len)};
  return shade_direction<V>(p, u);
}

template <class Arch, Variant V>
inline void shade_gouraud(const Prepared& p, const SpanArgs& args, const SpanSetup& s) noexcept {
  using F = typename Lanes<Arch>::F;
  float ia, ib;
  std::int32_t zero_pixel = -1;  // a pixel whose normal is exactly zero (only near-zero spans have one)
  if (s.near_zero()) {
    const Recentred r = recentre(s);
    ia = shade_careful_end<V>(p, r, 0.0);
    ib = shade_careful_end<V>(p, r, double(s.m));
    if (r.zero_at_c) zero_pixel = static_cast<std::int32_t>(r.c);
  } else {
    float na[3], nb[3];
    s.first_normal(na);
    s.last_normal(nb);
    ia = shade_end<V>(p, na);
    ib = shade_end<V>(p, nb);
  }
  const float step = s.m > 0 ? (ib - ia) / static_cast<float>(s.m) : 0.0f;
  for_each_vector<Arch>(p, args, [&](F idx) SPANSHADE_LAMBDA_INLINE {
    // Convex combination of the ends' unclamped intensities (>= 0; the max only absorbs rounding): the output
    // stage clamps, the rgba channels after the colour.
    return vmax(vfma(broadcast<F>(step), idx, broadcast<F>(ia)), broadcast<F>(0.0f));
  });
  // The zero pixel is ambient only, as in every method: Gouraud would otherwise interpolate across it.
  if (zero_pixel >= 0) emit<Arch>(p, args, zero_pixel, 1, broadcast<F>(p.ambient));
}
