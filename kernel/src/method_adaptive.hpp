// `adaptive`: the paper's method with MATH.md's corrections. Per span:
//   1. normalize the ends; fall back to exact where the arc is not worth following: psi > 45 deg, or the
//      slerp/Phong gap plus the end-length term exceeds its share of the tolerance (MATH.md 2.1-2.3);
//   2. pick the stop level j: the first with d_(j+1) = 1 - cos(psi/2^(j+1)) <= d_max, by comparing
//      1 - cos psi = |Nb - Na|^2 / 2 with precomputed thresholds (no sqrt chain, no cancellation),
//      bounded by j <= min(13, ceil(log2 m)); no such j: exact;
//   3. bisect to level j with z <- sqrt(2 + z), one 1/z per level (formula (1));
//   4. inside each segment the unnormalized normal is linear, so the unclamped dot products are too:
//      each pixel is B + p G per dot product (one FMA), clamped after interpolation (MATH.md 5, 8.7).
// The error against float64 standard Phong is then within tolerance_lsb (prepare() splits the budget).
// Included inside namespace spanshade::SPANSHADE_ISA_NS by kernels.hpp.

// Upper bound on the direction gap (rad) between the method's arc and standard Phong for this span.
//   slerp vs nlerp of unit ends: <= 1.05 psi^3 / (36 sqrt 3) for psi <= 45 deg (MATH.md Table A, with margin);
//   unit ends vs unnormalized ends: <= 2 tan(psi/2) |sqrt(rho) - 1| / (sqrt(rho) + 1), rho = |P(m)| / |P(0)|
//   (the largest parameter shift between the two nlerps times the largest angular speed of nlerp).
// psi is bounded above by 2 tan(psi/2), which needs no trigonometry.
inline float arc_gap_bound(const SpanSetup& s, float tan_half) noexcept {
  const float psi_up = 2.0f * tan_half;
  const float slerp_gap = 1.05f * psi_up * psi_up * psi_up * (1.0f / (36.0f * 1.7320508f));
  const float root_rho = std::sqrt(std::sqrt(s.qm() / s.q0()));
  const float shift = std::fabs(root_rho - 1.0f) / (root_rho + 1.0f);
  return slerp_gap + psi_up * shift;
}

template <class Arch, Variant V>
inline bool shade_adaptive(const Prepared& p, const SpanArgs& args, const SpanSetup& s) noexcept {
  using F = typename Lanes<Arch>::F;
  constexpr int W = Lanes<Arch>::kWidth;
  if (s.m == 0 || !(p.gap_max > 0.0f)) return false;
  UnitEnds u;
  if (!unit_ends(p, s, u)) return false;
  const float tan_half = std::sqrt(u.chord2) / u.z1;   // |Nb - Na| / |Nb + Na| = tan(psi/2)
  if (!(tan_half <= 0.41421356f)) return false;        // psi > 45 deg
  if (!(arc_gap_bound(s, tan_half) <= p.gap_max)) return false;

  const float one_minus_cos = 0.5f * u.chord2;
  const int full = ceil_log2(s.m);
  const int cap = full < detail::kMaxLevel ? full : detail::kMaxLevel;
  int level = 0;
  while (level <= cap && !(one_minus_cos <= p.stop_e0[level])) ++level;
  if (level > cap) return false;  // segments would be finer than pixels: exact is cheaper and exact

  const Bisection tree(p.light_count, u.z1, level);
  const float scale = static_cast<float>(std::int64_t{1} << level) / static_cast<float>(s.m);  // 2^j / m
  const F lanes = iota<Arch>();
  auto leaf = [&](std::int32_t i, const float* vp, const float* vg) {
    std::int32_t first, last;
    leaf_pixels(i, level, s.m, first, last);
    // v(p) = B + p G, with G = (v_(i+1) - v_i) 2^j / m and B = v_i - i (v_(i+1) - v_i) (MATH.md 3).
    float base_v[kValues], grad[kValues];
    for (int k = 0; k < kValues; ++k) {
      const float delta = vg[k] - vp[k];
      grad[k] = delta * scale;
      base_v[k] = vp[k] - static_cast<float>(i) * delta;
    }
    for (std::int32_t px = first; px <= last; px += W) {
      const F idx = lanes + broadcast<F>(static_cast<float>(px));
      const F intensity = shade_unit<Arch, V>(p, [&](int l, F& d, F& sp) {
        d = vfma(broadcast<F>(grad[l]), idx, broadcast<F>(base_v[l]));
        sp = vfma(broadcast<F>(grad[kMaxLights + l]), idx, broadcast<F>(base_v[kMaxLights + l]));
      });
      emit<Arch>(p, args, px, last + 1 - px < W ? last + 1 - px : W, intensity);
    }
  };
  tree.visit(0, 0, u.va, u.vb, leaf);
  return true;
}
