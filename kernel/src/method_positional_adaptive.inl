// `adaptive` in positional scenes (docs/MATH.md §11.3): per span, in SIMD lanes across the batch, fit kd N.L and
// N.H of every light with the quadratic through their exact values at i = 0, m/2, m, and bound the fit by the
// third derivative of each normalized dot product, with N, L and V all turning along the span. Spans within the
// budget shade from the quadratics (the floor's cost plus one FMA per dot product); the rest are shaded exact.
// Scenes with light factors (attenuation, spot cones) are shaded exact.
// Included inside namespace spanshade::SPANSHADE_ISA_NS by kernels.hpp, after method_positional.inl.

// Float32 rounding of the node values (three rsqrt + Newton steps and a few products) and of the per-pixel
// Horner steps of the fitted quadratic, in units of the dot product (measured below 1e-6; docs/MATH.md §11.3).
inline constexpr float kPosFitMargin = 3e-6f;
// max_t |t (t - 1/2)(t - 1)| / 6 on [0, 1] = sqrt(3) / 216: the quadratic's interpolation error per m^3 |f'''|.
inline constexpr float kQuadraticRemainder = 0.0080188f;
// |u''| <= (2/sqrt 3) K^2 for a unit u turning at rate K (docs/MATH.md §11.3), and the Leibniz rule's
// 3 (2/sqrt 3) = 2 sqrt 3 in P_3: 1.1547005 and 3.4641016, each rounded up in the last digit kept.
inline constexpr float kSecondRateFactor = 1.1548f;
inline constexpr float kThirdRateCross = 3.4642f;
// The rate K = sqrt(c2 / min |A|^2) from a Newton-refined reciprocal (~2e-7 relative), a square root and a few
// products, rounded up by 2e-6 relative: several times their rounding, so K never comes out below its true value.
inline constexpr float kRateRoundUp = 1.000002f;
// The float32 rounding of L.V at the midpoint node (three Newton-refined estimates and a few products, each
// ~1e-7) taken off its lower bound c_lo, in units of the cosine.
inline constexpr float kCosineMargin = 1e-6f;
// The fit is used only while L.V >= -0.875 over the span, i.e. b = 2 + 2 L.V >= 0.25 (§11.3): beyond that
// b^(-1/2) and its derivatives grow without bound as L nears -V.
inline constexpr float kLowestCosine = -0.875f;
inline constexpr float kLowestB = 2.0f + 2.0f * kLowestCosine;

// The fitted quadratics of one span, broadcast (the accessors fitted_pixel reads).
template <class Arch>
struct PosFitCoef {
  using F = typename Lanes<Arch>::F;
  const PosBatch& batch;
  int k;
  F a(int l) const noexcept { return broadcast<F>(batch.fd[l][0][k]); }
  F b(int l) const noexcept { return broadcast<F>(batch.fd[l][1][k]); }
  F a2(int l) const noexcept { return broadcast<F>(batch.fd[l][2][k]); }
  F e(int l) const noexcept { return broadcast<F>(batch.fh[l][0][k]); }
  F f(int l) const noexcept { return broadcast<F>(batch.fh[l][1][k]); }
  F e2(int l) const noexcept { return broadcast<F>(batch.fh[l][2][k]); }
};

// Bounds on the first three derivatives of u.v for unit u, v turning at most K_u, K_v per pixel (§11.3: P_j).
template <class F>
struct ProductRates {
  F p1, p2, p3;
};
template <class F>
SPANSHADE_INLINE ProductRates<F> product_rates(F ku, F kv) noexcept {
  const F s = ku + kv, uv = ku * kv;
  return {s, broadcast<F>(kSecondRateFactor) * (ku * ku + kv * kv) + broadcast<F>(2.0f) * uv,
          broadcast<F>(3.0f) * (ku * ku * ku + kv * kv * kv) + broadcast<F>(kThirdRateCross) * uv * s};
}

// The tier (1: fitted, 2: exact) of lanes [v, v + W) and, for tier 1, the fitted quadratics.
template <class Arch, Variant V, bool Local>
inline void pos_classify_lanes(const Prepared& p, PosBatch& s, int v) noexcept {
  using F = typename Lanes<Arch>::F;
  const F zero = broadcast<F>(0.0f), one = broadcast<F>(1.0f), half = broadcast<F>(0.5f), two = broadcast<F>(2.0f);
  const F mf = vload_lanes<Arch>(&s.mf[v]), hm = half * mf;
  struct Quad {
    F c0, c1, c2;
  };
  const auto quad = [&](const float(*row)[kBatch]) SPANSHADE_LAMBDA_INLINE {
    return Quad{vload_lanes<Arch>(&row[0][v]), vload_lanes<Arch>(&row[1][v]), vload_lanes<Arch>(&row[2][v])};
  };
  const auto at = [](const Quad& c, F t) SPANSHADE_LAMBDA_INLINE { return c.c0 + t * (c.c1 + t * c.c2); };
  const F ts[3] = {zero, hm, mf};
  // K_A = |dA| / min |A| over the span, from |A|^2 = c0 + i (c1 + i c2): c2 = |dA|^2, the minimum at an end
  // or at the vertex of the convex quadratic when it lies inside. Estimates with a Newton step, kRateRoundUp.
  const auto rate = [&](const Quad& c) SPANSHADE_LAMBDA_INLINE {
    const auto inside = (c.c1 < zero) & ((zero - c.c1) < two * c.c2 * mf);
    const F vertex = c.c0 - c.c1 * c.c1 * vrcp_nr(vmax(broadcast<F>(4.0f) * c.c2, broadcast<F>(kSquareFloor)));
    const F lowest = vmax(vselect(inside, vertex, vmin(c.c0, at(c, mf))), broadcast<F>(kSquareFloor));
    return vsqrt(vmax(c.c2, zero) * vrcp_nr(lowest)) * broadcast<F>(kRateRoundUp);
  };
  const Quad pp = quad(s.pp), pr = quad(s.pr);
  const F kn = rate(pp);
  const F m3 = mf * mf * mf * broadcast<F>(kQuadraticRemainder);
  const F margin = broadcast<F>(kPosFitMargin);
  // The fit's error bound, diffuse terms first: they need only the turning rates, not the nodes, so a span whose
  // normal or light turns too far is tier 2 before the nodes are computed (at 0.5 LSB, kd 0.6-0.9 and a still
  // light: psi over about 26-30 deg across the span, at any length). The specular terms (>= 0) are added below.
  // NaN lanes go on, and fail the full test.
  F kl_of[kMaxLights];
  F diffuse_error = zero;
  for (int l = 0; l < p.light_count; ++l) {
    kl_of[l] = p.lights[l].positional ? rate(quad(s.qq[l])) : zero;
    diffuse_error = diffuse_error + broadcast<F>(p.lights[l].kd) * (m3 * product_rates(kn, kl_of[l]).p3 + margin);
  }
  if (__builtin_expect(!any_lane(vselect(diffuse_error > broadcast<F>(p.budget), zero, one) > zero), 0)) {
    store_codes<Arch>(&s.tier[v], two);
    return;
  }
  F rp[3], rv[3], nv[3];
  F kv = zero;
  const Quad rr = Local ? quad(s.rr) : Quad{one, zero, zero};
  if constexpr (Local) kv = rate(rr);
  for (int j = 0; j < 3; ++j) {
    rp[j] = vrsqrt_nr(vmax(at(pp, ts[j]), broadcast<F>(kSquareFloor)));
    rv[j] = Local ? vrsqrt_nr(vmax(at(rr, ts[j]), broadcast<F>(kSquareFloor))) : one;
    nv[j] = at(pr, ts[j]) * rp[j] * rv[j];
  }
  const F inv_m = vselect(mf > zero, vrcp_nr(vmax(mf, one)), zero);
  F error = diffuse_error;
  auto fits = mf == mf;  // all true
  // The quadratic v0 + i (c1 + i c2) through the nodes' v0, vh, vm: c2 = 2 (v0 + vm - 2 vh) / m^2, c1 = (vm - v0) / m -
  // c2 m.
  const auto store_fit = [&](float(*row)[kBatch], const F* val) SPANSHADE_LAMBDA_INLINE {
    const F c2 = two * (val[0] + val[2] - two * val[1]) * inv_m * inv_m;
    vstore(&row[0][v], val[0]);
    vstore(&row[1][v], (val[2] - val[0]) * inv_m - c2 * mf);
    vstore(&row[2][v], c2);
  };
  for (int l = 0; l < p.light_count; ++l) {
    const detail::PreparedLight& L = p.lights[l];
    const Quad qq = quad(s.qq[l]), pq = quad(s.pq[l]), qr = quad(s.qr[l]);
    F rq[3], nl[3], d[3];
    for (int j = 0; j < 3; ++j) {
      rq[j] = vrsqrt_nr(vmax(at(qq, ts[j]), broadcast<F>(kSquareFloor)));
      nl[j] = at(pq, ts[j]) * rp[j] * rq[j];
      d[j] = broadcast<F>(L.kd) * nl[j];
    }
    store_fit(s.fd[l], d);
    if constexpr (kSpecular<V>) {
      const F kl = kl_of[l];
      const ProductRates<F> nlr = product_rates(kn, kl);
      F nh[3], lv[3];
      for (int j = 0; j < 3; ++j) {
        lv[j] = at(qr, ts[j]) * rq[j] * rv[j];
        nh[j] = (nl[j] + nv[j]) * vrsqrt_nr(vmax(two + two * lv[j], broadcast<F>(kSquareFloor)));
      }
      // b = 2 + 2 L.V >= b_min over the span: L.V at the midpoint, the angle moving at most delta from it.
      const F delta = hm * (kl + kv);
      const F c = lv[1], sn = vsqrt(vmax(one - c * c, zero));
      const F c_lo = vselect(c >= zero, c * (one - half * delta * delta), c) - sn * delta - broadcast<F>(kCosineMargin);
      fits = fits & (delta <= half) & (c_lo >= broadcast<F>(kLowestCosine));
      const F b_min = vmax(two + two * c_lo, broadcast<F>(kLowestB));
      const F ib = vrcp_nr(b_min) * broadcast<F>(kEstimateRoundUp),
              b0 = vrsqrt_nr(b_min) * broadcast<F>(kEstimateRoundUp);
      const ProductRates<F> nvr = product_rates(kn, kv), lvr = product_rates(kl, kv);
      const F a1 = nlr.p1 + nvr.p1, a2 = nlr.p2 + nvr.p2, a3 = nlr.p3 + nvr.p3;
      const F b1 = two * lvr.p1, b2 = two * lvr.p2, b3 = two * lvr.p3;
      const F beta1 = half * b1 * b0 * ib;
      const F beta2 = (broadcast<F>(0.75f) * b1 * b1 * ib + half * b2) * b0 * ib;
      const F beta3 =
          (broadcast<F>(1.875f) * b1 * b1 * b1 * ib * ib + broadcast<F>(2.25f) * b1 * b2 * ib + half * b3) * b0 * ib;
      const F f3 = a3 * b0 + broadcast<F>(3.0f) * (a2 * beta1 + a1 * beta2) + two * beta3;
      const F e_h = m3 * f3 + margin;
      const F f1 = a1 * b0 + two * beta1;
      const F top = vmin(one, vmax(vmax(nh[0], nh[1]), nh[2]) + broadcast<F>(0.25f) * mf * f1 + e_h);
      const float n = p.exponent;
      F slope = zero;
      if (n >= 1.0f) {
        const F c_top = vmax(top, zero);
        slope = broadcast<F>(n) * (kIntExponent<V> ? pow_int(c_top, p.int_exponent - 1) : pow_general(c_top, n - 1.0f));
      }
      error = error + broadcast<F>(L.ks) * slope * e_h;
      store_fit(s.fh[l], nh);
    }
  }
  const auto within_budget = error <= broadcast<F>(p.budget);
  const auto span_ok = state_of_pos<Arch>(s, v) == zero;
  const auto ok = fits & within_budget & span_ok;
  store_codes<Arch>(&s.tier[v], vselect(ok, one, two));
}
