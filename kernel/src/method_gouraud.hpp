// Gouraud: shade the two span ends exactly (clamp and pow included), interpolate the intensity.
// Worst-case diffuse error sin(psi/2)/2 at the terminator; highlights inside the span are lost (docs/MATH.md §5.5).
// Included inside namespace spanshade::SPANSHADE_ISA_NS by kernels.hpp.

// Exact shading of one normal in scalar IEEE float: the same on every ISA.
template <Variant V>
inline float shade_point(const Prepared& p, const float* n) noexcept {
  float u[3];
  normalize3(n, u);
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
  const float ia = shade_point<V>(p, na);
  const float ib = shade_point<V>(p, nb);
  const float step = s.m > 0 ? (ib - ia) / static_cast<float>(s.m) : 0.0f;
  for_each_vector<Arch>(p, args, [&](F idx) SPANSHADE_LAMBDA_INLINE {
    // Convex combination of two values in [0, 1]; the clamp only absorbs rounding.
    return vmax(vmin(vfma(broadcast<F>(step), idx, broadcast<F>(ia)), broadcast<F>(1.0f)), broadcast<F>(0.0f));
  });
}
