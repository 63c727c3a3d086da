// Gouraud: shade the two span ends exactly (pow included), interpolate the intensity. Worst-case diffuse error
// for unit ends kd max(sin(psi/2)/2, 1 - cos(psi/2)): the terminator, and beyond ~106 deg the interpolated
// normal's shortfall; highlights inside the span are lost (docs/MATH.md §5.5).
// Included inside namespace spanshade::SPANSHADE_ISA_NS by kernels.hpp.

// Exact shading of one normal in scalar IEEE float: the same on every ISA. A zero normal shades ambient only
// (not ambient + ks, which 0^0 = 1 would give). Robust: in double, for the ends of spans that come near zero,
// whose float squares may leave the normal range.
template <Variant V>
inline float shade_point(const Prepared& p, const float* n, bool robust) noexcept {
  float u[3];
  if (robust) {
    const double len = std::sqrt(double(n[0]) * n[0] + double(n[1]) * n[1] + double(n[2]) * n[2]);
    if (!(len > 0.0)) return p.ambient;
    for (int k = 0; k < 3; ++k) u[k] = static_cast<float>(n[k] / len);
  } else if (!(normalize3(n, u) > 0.0f)) {
    return p.ambient;
  }
  return shade_unit<ScalarArch, V>(p, [&](int l, float& d, float& sp) {
    d = p.lights[l].kd * dot3(p.lights[l].l, u);
    sp = dot3(p.lights[l].h, u);
  });
}

template <class Arch, Variant V>
inline void shade_gouraud(const Prepared& p, const SpanArgs& args, const SpanSetup& s) noexcept {
  using F = typename Lanes<Arch>::F;
  float na[3], nb[3];
  s.first_normal(na);
  s.last_normal(nb);
  const float ia = shade_point<V>(p, na, s.near_zero());
  const float ib = shade_point<V>(p, nb, s.near_zero());
  const float step = s.m > 0 ? (ib - ia) / static_cast<float>(s.m) : 0.0f;
  for_each_vector<Arch>(p, args, [&](F idx) SPANSHADE_LAMBDA_INLINE {
    // Convex combination of the ends' unclamped intensities (>= 0; the max only absorbs rounding): the output
    // stage clamps, the rgba channels after the colour.
    return vmax(vfma(broadcast<F>(step), idx, broadcast<F>(ia)), broadcast<F>(0.0f));
  });
  // A pixel whose normal is exactly zero inside the span (only near-zero spans have one) is ambient only, as in
  // every method: Gouraud would otherwise interpolate across it.
  if (s.near_zero()) {
    const Recentred r = recentre(s);
    if (r.zero_at_c) emit<Arch>(p, args, static_cast<std::int32_t>(r.c), 1, broadcast<F>(p.ambient));
  }
}
