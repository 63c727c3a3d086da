// Methods that follow the great arc between the unit span ends (slerp): the sphere-angle recurrence
// (`angular`, ref. [6]) and bisection to pixel level (`bisection`, ref. [5]), plus the bisection tree
// that `adaptive` stops early. Against standard Phong they carry the slerp/nlerp gap (docs/MATH.md §3.2) and
// the end-normalization term (docs/MATH.md §3.3) on top of their own error.
// Included inside namespace spanshade::SPANSHADE_ISA_NS by kernels.hpp.

#include "chebyshev.inl"

// Dot values carried per node or pixel: kd_l L_l.N in [0, L), H_l.N in [kMaxLights, kMaxLights + L).
inline constexpr int kValues = 2 * kMaxLights;

// The unit ends and their dot values. Returns false when an end has zero length or the ends are too close to
// antipodal for an arc to be defined (|Na + Nb| < 1e-3, psi > 179.9 deg): the caller falls back to exact shading.
struct UnitEnds {
  float na[3], nb[3];
  float va[kValues], vb[kValues];
  float z1;      // |Na + Nb| = 2 cos(psi/2)
  float chord2;  // |Nb - Na|^2 = 2 (1 - cos psi)
};
inline bool unit_ends(const Prepared& p, const SpanSetup& s, UnitEnds& u) noexcept {
  // A span that comes near zero length (or whose end lengths differ by more than 4x) has no arc worth following:
  // the slerp/Phong gap is large there, and an end far below the span's largest normal has float squares near
  // the denormals, so its arc would depend on the caller's FTZ/DAZ. The careful exact path takes it.
  if (s.near_zero()) return false;
  float n0[3], nm[3];
  s.first_normal(n0);
  s.last_normal(nm);
  // A zero-length end has no direction: no arc (docs/MATH.md §5.1), the caller falls back to exact.
  const float len_a = normalize3(n0, u.na), len_b = normalize3(nm, u.nb);
  float sum[3], diff[3];
  for (int k = 0; k < 3; ++k) {
    sum[k] = u.na[k] + u.nb[k];
    diff[k] = u.nb[k] - u.na[k];
  }
  u.z1 = std::sqrt(dot3(sum, sum));  // never sqrt(2(1 + Na.Nb)): NaN near 180 deg (docs/MATH.md §7.1)
  u.chord2 = dot3(diff, diff);
  for (int l = 0; l < p.light_count; ++l) {
    u.va[l] = p.lights[l].kd * dot3(p.lights[l].l, u.na);
    u.vb[l] = p.lights[l].kd * dot3(p.lights[l].l, u.nb);
    u.va[kMaxLights + l] = dot3(p.lights[l].h, u.na);
    u.vb[kMaxLights + l] = dot3(p.lights[l].h, u.nb);
  }
  return len_a > 0.0f && len_b > 0.0f && u.z1 >= 1e-3f;
}

// Collects per-pixel dot values in order and shades them a chunk at a time with full vectors.
template <class Arch, Variant V>
struct StagedPixels {
  static constexpr int kChunk = 64;  // a multiple of every ISA's width
  const Prepared& p;
  const SpanArgs& args;
  std::int32_t base = 0;  // pixel index of vals[.][0]
  int filled = 0;
  alignas(64) float vals[kValues][kChunk];

  StagedPixels(const Prepared& prep, const SpanArgs& a) noexcept : p(prep), args(a) {}
  void push(const float* v) noexcept {
    for (int l = 0; l < p.light_count; ++l) {
      vals[l][filled] = v[l];
      vals[kMaxLights + l][filled] = v[kMaxLights + l];
    }
    if (++filled == kChunk) flush();
  }
  void flush() noexcept {
    using F = typename Lanes<Arch>::F;
    constexpr int W = Lanes<Arch>::kWidth;
    for (int k = filled; k < (filled + W - 1) / W * W; ++k) {  // defined lanes past the end
      for (int l = 0; l < p.light_count; ++l) vals[l][k] = vals[kMaxLights + l][k] = 0.0f;
    }
    for (int k = 0; k < filled; k += W) {
      const F intensity = shade_unit<Arch, V>(p, [&](int l, F& d, F& sp) SPANSHADE_LAMBDA_INLINE {
        d = vload_lanes<Arch>(&vals[l][k]);
        sp = vload_lanes<Arch>(&vals[kMaxLights + l][k]);
      });
      emit<Arch>(p, args, base + k, filled - k < W ? filled - k : W, intensity);
    }
    base += filled;
    filled = 0;
  }
};

// Sphere-angle recurrence, stable form, on the coefficients of N(p) = c Na + s U (docs/MATH.md §5.7).
template <class Arch, Variant V>
inline bool shade_angular(const Prepared& p, const SpanArgs& args, const SpanSetup& s) noexcept {
  UnitEnds u;
  if (!unit_ends(p, s, u) || s.m == 0) return false;
  // psi = 2 atan2(|Nb - Na|, |Nb + Na|); U = unit((Nb - Na) + (|Nb - Na|^2 / 2) Na), both cancellation-free.
  const double psi = 2.0 * std::atan2(std::sqrt(static_cast<double>(u.chord2)), static_cast<double>(u.z1));
  float w[3];
  for (int k = 0; k < 3; ++k) w[k] = (u.nb[k] - u.na[k]) + 0.5f * u.chord2 * u.na[k];
  float unit_u[3];
  normalize3(w, unit_u);
  float vu[kValues];
  for (int l = 0; l < p.light_count; ++l) {
    vu[l] = p.lights[l].kd * dot3(p.lights[l].l, unit_u);
    vu[kMaxLights + l] = dot3(p.lights[l].h, unit_u);
  }
  ChebyshevStable rec;
  rec.start(psi / s.m);
  StagedPixels<Arch, V> stage(p, args);
  float v[kValues];
  for (std::int32_t px = 0; px <= s.m; ++px) {
    for (int l = 0; l < p.light_count; ++l) {
      v[l] = rec.c * u.va[l] + rec.s * vu[l];
      v[kMaxLights + l] = rec.c * u.va[kMaxLights + l] + rec.s * vu[kMaxLights + l];
    }
    stage.push(v);
    rec.next();
  }
  stage.flush();
  return true;
}

// Bisection tree over t in [0, 1] with nodes at t = i / 2^J (no padding, docs/MATH.md §4.4): each level's
// midpoints are (N_p + N_g) / z_j with one shared 1/z_j per level, z_(j+1) = sqrt(2 + z_j) (formula (1)).
// Visits the 2^J leaf segments left to right with their end values.
struct Bisection {
  int levels;  // J
  int nv;      // values per node in use
  float inv_z[detail::kMaxLevel + 2];

  Bisection(int light_count, float z1, int depth) noexcept : levels(depth), nv(light_count) {
    float z = z1;
    for (int j = 1; j <= depth; ++j) {
      inv_z[j] = 1.0f / z;
      z = std::sqrt(2.0f + z);
    }
  }
  template <class Leaf>
  void visit(int level, std::int32_t index, const float* vp, const float* vg, Leaf& leaf) const noexcept {
    if (level == levels) {
      leaf(index, vp, vg);
      return;
    }
    float mid[kValues];
    const float iz = inv_z[level + 1];
    for (int k = 0; k < nv; ++k) {
      mid[k] = (vp[k] + vg[k]) * iz;
      mid[kMaxLights + k] = (vp[kMaxLights + k] + vg[kMaxLights + k]) * iz;
    }
    visit(level + 1, 2 * index, vp, mid, leaf);
    visit(level + 1, 2 * index + 1, mid, vg, leaf);
  }
};

// First and last pixel of leaf segment i of 2^J over m intervals: pixels p with i <= p 2^J / m < i + 1
// (the last segment also takes p = m).
inline void leaf_pixels(std::int32_t i, int levels, std::int32_t m, std::int32_t& first, std::int32_t& last) noexcept {
  const std::int64_t segments = std::int64_t{1} << levels;
  first = static_cast<std::int32_t>((i * std::int64_t{m} + segments - 1) >> levels);
  last = i + 1 == segments ? m : static_cast<std::int32_t>(((i + 1) * std::int64_t{m} + segments - 1) >> levels) - 1;
}

// Bisection down to pixel level (J = ceil(log2 m), capped at kMaxLevel), one-FMA interpolation between nodes.
template <class Arch, Variant V>
inline bool shade_bisection(const Prepared& p, const SpanArgs& args, const SpanSetup& s) noexcept {
  UnitEnds u;
  if (!unit_ends(p, s, u) || s.m == 0) return false;
  const int full = ceil_log2(s.m);
  const int depth = full < detail::kMaxLevel ? full : detail::kMaxLevel;
  const Bisection tree(p.light_count, u.z1, depth);
  StagedPixels<Arch, V> stage(p, args);
  const float scale = static_cast<float>(std::int64_t{1} << depth) / static_cast<float>(s.m);  // 2^J / m
  auto leaf = [&](std::int32_t i, const float* vp, const float* vg) {
    std::int32_t first, last;
    leaf_pixels(i, depth, s.m, first, last);
    float v[kValues];
    for (std::int32_t px = first; px <= last; ++px) {
      const float t = static_cast<float>(px) * scale - static_cast<float>(i);  // position inside the segment
      for (int k = 0; k < tree.nv; ++k) {
        v[k] = vp[k] + t * (vg[k] - vp[k]);
        v[kMaxLights + k] = vp[kMaxLights + k] + t * (vg[kMaxLights + k] - vp[kMaxLights + k]);
      }
      stage.push(v);
    }
  };
  tree.visit(0, 0, u.va, u.vb, leaf);
  stage.flush();
  return true;
}
