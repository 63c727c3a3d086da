// Positional scenes: point and spot lights and a local viewer (spanshade.h, Span). Every vector varies along
// the span, and all three are affine in the pixel index i:
//   P(i) = n0 + i dn                                   the normal
//   Q(i) = pos (p0w + i dpw) - (p0xyz + i dpxyz)       towards a point or spot light (= pos for a directional one)
//   R(i) = eye (p0w + i dpw) - (p0xyz + i dpxyz)       towards a local viewer (R = V for an infinite one)
// with (xyz, w) the homogeneous position (X/w, Y/w, Z/w, 1/w): Q and R are (1/w) times the true vectors, so
// they have exactly the directions of L and V. Per pixel, with ^ for unit vectors:
//   N^.L^ = P.Q / (|P| |Q|),  N^.V^ = P.R / (|P| |R|),  L^.V^ = Q.R / (|Q| |R|),
//   N^.H^ = (N^.L^ + N^.V^) / |L^ + V^|,  |L^ + V^|^2 = 2 + 2 L^.V^,
//   the true distance d = |Q| / (1/w) for attenuation, and -L^.S = -S.Q / |Q| for a spot cone.
// exact evaluates each dot product as a quadratic in i (P.P, P.Q, P.R, Q.Q, Q.R, R.R) and takes one inverse
// square root per vector and one for H; exact-naive (and exact's careful path) normalizes N, L, V, H per
// pixel with sqrt and divisions; floor takes every length as 1.
// Included inside namespace spanshade::SPANSHADE_ISA_NS by kernels.hpp, after output_stage.inl.

// The batch of spans' coefficients, structure of arrays: field[lane]. Quadratics c0 + i (c1 + i c2).
struct PosBatch {
  alignas(64) float n0[3][kBatch], dn[3][kBatch];
  alignas(64) float p0[4][kBatch], dp[4][kBatch];
  alignas(64) float mf[kBatch];
  alignas(64) float pp[3][kBatch];  // |P|^2
  alignas(64) float rr[3][kBatch];  // |R|^2 (local viewer)
  alignas(64) float pr[3][kBatch];  // P.R (local viewer) or P.V (infinite: linear)
  alignas(64) float qq[kMaxLights][3][kBatch], pq[kMaxLights][3][kBatch], qr[kMaxLights][3][kBatch];
  alignas(64) float sq[kMaxLights][2][kBatch];                             // S.Q, linear (spot lights)
  alignas(64) float q0[kMaxLights][3][kBatch], dq[kMaxLights][3][kBatch];  // Q itself (vector form)
  alignas(64) float r0[3][kBatch], dr[3][kBatch];                          // R itself (vector form)
  alignas(64) std::int32_t state[kBatch];
  alignas(64) std::int32_t rescale[kBatch];
  // adaptive (method_positional_adaptive.inl): tier 1 fits kd N.L and N.H per light as quadratics, else tier 2.
  alignas(64) std::int32_t tier[kBatch];
  alignas(64) float fd[kMaxLights][3][kBatch], fh[kMaxLights][3][kBatch];
};

// kSpanOk: the dot form; kSpanNearZero: the vector form (a vector passes near zero length within the span, where
// the quadratics cancel, or 1/w is not > 0 somewhere on it); kSpanAmbient: non-finite input.

// |A|^2 = c0 + i (c1 + i c2) comes below 1/16 of its larger end over [0, m] (the dot form's guard, as in
// setup_lanes): at an end, or at the vertex of the convex quadratic when it lies inside.
template <class F>
SPANSHADE_INLINE auto dips_below(F c0, F c1, F c2, F cm, F mf) noexcept {
  const F zero = broadcast<F>(0.0f);
  const F floor_q = broadcast<F>(kNearZeroFraction) * vmax(c0, cm);
  const F four_c2 = broadcast<F>(4.0f) * c2;
  const auto vertex_inside = (c1 < zero) & ((zero - c1) < broadcast<F>(2.0f) * c2 * mf);
  const auto dips = vertex_inside & !(four_c2 * c0 - c1 * c1 > four_c2 * floor_q);
  return (!(vmin(c0, cm) > floor_q)) | dips;
}

// The coefficients of lanes [v, v + W) (inputs n0, dn, p0, dp and mf in place). Plain IEEE operations, no FMA:
// the same per lane on every ISA and lane width (shade_spans() == shade_span(), exact-ieee across ISAs).
// Returns the lanes that need a rescale (normals or Q, R outside [2^-40, 2^40]).
template <class Arch, bool Local>
inline auto pos_setup_lanes(const Prepared& p, PosBatch& s, int v) noexcept {
  using F = typename Lanes<Arch>::F;
  const F zero = broadcast<F>(0.0f);
  const F mf = vload_lanes<Arch>(&s.mf[v]);
  F n0[3], dn[3], nm[3], w0[4], dw[4];
  // probe: NaN where an input is not finite (ambient only); probe_end: where an end overflowed float, which
  // the caller's rescale brings back into range (spanshade.h accepts such spans).
  F probe = zero, probe_end = zero, big_n = zero;
  for (int c = 0; c < 3; ++c) {
    n0[c] = vload_lanes<Arch>(&s.n0[c][v]);
    dn[c] = vload_lanes<Arch>(&s.dn[c][v]);
    nm[c] = n0[c] + mf * dn[c];
    probe = probe + (n0[c] - n0[c]) + (dn[c] - dn[c]);
    probe_end = probe_end + (nm[c] - nm[c]);
    big_n = vmax(big_n, vmax(vabs(n0[c]), vabs(nm[c])));
  }
  for (int c = 0; c < 4; ++c) {
    w0[c] = vload_lanes<Arch>(&s.p0[c][v]);
    dw[c] = vload_lanes<Arch>(&s.dp[c][v]);
    const F wm = w0[c] + mf * dw[c];
    probe = probe + (w0[c] - w0[c]) + (dw[c] - dw[c]);
    probe_end = probe_end + (wm - wm);
  }
  const auto dot = [](const F* x, const F* y)
                       SPANSHADE_LAMBDA_INLINE { return x[0] * y[0] + x[1] * y[1] + x[2] * y[2]; };
  const auto store3 = [&](float(*row)[kBatch], F c0, F c1, F c2) SPANSHADE_LAMBDA_INLINE {
    vstore(&row[0][v], c0);
    vstore(&row[1][v], c1);
    vstore(&row[2][v], c2);
  };
  // |A|^2 and A.B of affine vectors as quadratics.
  const auto square = [&](float(*row)[kBatch], const F* a, const F* da) SPANSHADE_LAMBDA_INLINE {
    store3(row, dot(a, a), broadcast<F>(2.0f) * dot(a, da), dot(da, da));
  };
  const auto product = [&](float(*row)[kBatch], const F* a, const F* da, const F* b, const F* db)
                           SPANSHADE_LAMBDA_INLINE { store3(row, dot(a, b), dot(a, db) + dot(da, b), dot(da, db)); };
  const auto end_of = [&](const F* a, const F* da, F* am) SPANSHADE_LAMBDA_INLINE {
    for (int c = 0; c < 3; ++c) am[c] = a[c] + mf * da[c];
  };
  F big_p = broadcast<F>(1.0f);  // the largest component of Q and R at the span's ends (1: none positional)
  bool any_positional = Local;
  // The normal. coef: the norms at the span's ends, which bound every coefficient (x - x == 0 iff finite).
  square(s.pp, n0, dn);
  F coef = zero;
  const auto guard = [&](const F* a, const F* da, const F* am) SPANSHADE_LAMBDA_INLINE {
    const F c0 = dot(a, a), cm = dot(am, am);
    coef = coef + (c0 - c0) + (cm - cm);
    return dips_below(c0, broadcast<F>(2.0f) * dot(a, da), dot(da, da), cm, mf);
  };
  auto near = guard(n0, dn, nm);
  // The viewer.
  F r0[3], dr[3];
  if constexpr (Local) {
    F rm[3];
    for (int c = 0; c < 3; ++c) {
      r0[c] = vload_lanes<Arch>(&s.r0[c][v]);
      dr[c] = vload_lanes<Arch>(&s.dr[c][v]);
    }
    end_of(r0, dr, rm);
    square(s.rr, r0, dr);
    near = near | guard(r0, dr, rm);
    product(s.pr, n0, dn, r0, dr);
    big_p = zero;
    for (int c = 0; c < 3; ++c) big_p = vmax(big_p, vmax(vabs(r0[c]), vabs(rm[c])));
  } else {
    for (int c = 0; c < 3; ++c) {
      r0[c] = broadcast<F>(p.view[c]);
      dr[c] = zero;
    }
    store3(s.pr, dot(n0, r0), dot(dn, r0), zero);
  }
  if constexpr (!Local) {
    for (int c = 0; c < 3; ++c) {
      vstore(&s.r0[c][v], r0[c]);
      vstore(&s.dr[c][v], dr[c]);
    }
  }
  // The lights.
  for (int l = 0; l < p.light_count; ++l) {
    const detail::PreparedLight& L = p.lights[l];
    F q0[3], dq[3];
    for (int c = 0; c < 3; ++c) {
      q0[c] = vload_lanes<Arch>(&s.q0[l][c][v]);
      dq[c] = vload_lanes<Arch>(&s.dq[l][c][v]);
    }
    if (L.positional) {
      F qm[3];
      end_of(q0, dq, qm);
      near = near | guard(q0, dq, qm);
      if (!any_positional) big_p = zero;
      any_positional = true;
      for (int c = 0; c < 3; ++c) big_p = vmax(big_p, vmax(vabs(q0[c]), vabs(qm[c])));
    }
    square(s.qq[l], q0, dq);
    product(s.pq[l], n0, dn, q0, dq);
    if constexpr (Local) {
      product(s.qr[l], q0, dq, r0, dr);
    } else {
      store3(s.qr[l], dot(q0, r0), dot(dq, r0), zero);
    }
    const F axis[3] = {broadcast<F>(L.spot_axis[0]), broadcast<F>(L.spot_axis[1]), broadcast<F>(L.spot_axis[2])};
    vstore(&s.sq[l][0][v], dot(axis, q0));
    vstore(&s.sq[l][1][v], dot(axis, dq));
  }
  // 1/w must be > 0 over the span (it is affine: at both ends) for the dot form, which has no per-pixel test.
  const F wm = w0[3] + mf * dw[3];
  const auto behind = !(vmin(w0[3], wm) > zero);
  // Coefficients that overflowed (inputs finite, products not) take the vector form, which scrubs them.
  const auto overflow = !(coef == zero);
  const auto finite_in = probe == zero;
  const auto finite_end = probe_end == zero;
  const auto ambient = (!finite_in) | (!finite_end) | (!(big_n > zero));
  const F state =
      vselect(ambient, broadcast<F>(float(kSpanAmbient)),
              vselect(near | behind | overflow, broadcast<F>(float(kSpanNearZero)), broadcast<F>(float(kSpanOk))));
  store_codes<Arch>(&s.state[v], state);
  const F lo = broadcast<F>(0x1p-40f), hi = broadcast<F>(0x1p40f);
  const auto out_n = (big_n < lo) | (big_n > hi);
  const auto out_p = !((big_p >= lo) & (big_p <= hi));
  return finite_in & (out_n | out_p | (!finite_end));
}

// Q and R (and their steps) of lanes [0, lanes) from their homogeneous positions: pos (1/w) - xyz in double,
// rounded once to float (the product of two floats is exact in double), so a light close to the surface keeps
// the digits the float difference would cancel; the same on every ISA. A directional light's Q is its unit
// direction. Written lane-contiguous so that the SIMD units' auto-vectorizer takes each row in double vectors
// (IEEE operations lane by lane: the same bits as one lane at a time); the scalar unit loops.
inline void pos_vectors(const Prepared& p, PosBatch& s, int lanes) noexcept {
  const float* __restrict w0 = s.p0[3];
  const float* __restrict dw = s.dp[3];
  const auto towards = [&](const float* pos, float(*a)[kBatch], float(*da)[kBatch]) SPANSHADE_LAMBDA_INLINE {
    for (int c = 0; c < 3; ++c) {
      const double pc = pos[c];
      const float* __restrict x0 = s.p0[c];
      const float* __restrict dx = s.dp[c];
      float* __restrict a_c = a[c];
      float* __restrict da_c = da[c];
      for (int k = 0; k < lanes; ++k) a_c[k] = static_cast<float>(pc * double(w0[k]) - double(x0[k]));
      for (int k = 0; k < lanes; ++k) da_c[k] = static_cast<float>(pc * double(dw[k]) - double(dx[k]));
    }
  };
  if (p.local_viewer) towards(p.eye, s.r0, s.dr);
  for (int l = 0; l < p.light_count; ++l) {
    const detail::PreparedLight& L = p.lights[l];
    if (L.positional) {
      towards(L.pos, s.q0[l], s.dq[l]);
    } else {
      for (int c = 0; c < 3; ++c) {
        for (int k = 0; k < lanes; ++k) s.q0[l][c][k] = L.pos[c];
        for (int k = 0; k < lanes; ++k) s.dq[l][c][k] = 0.0f;
      }
    }
  }
}

// The coefficients of the batch's spans [0, n) (n <= kBatch), whose n0, dn, p0, dp and mf are in place
// (setup_batch's structure: unused lanes get a harmless unit normal at w = 1 and m = 0).
template <class Arch, bool Local>
inline void pos_setup_loaded(const Prepared& p, PosBatch& s, int n) noexcept {
  using F = typename Lanes<Arch>::F;
  constexpr int W = Lanes<Arch>::kWidth;
  const int lanes = (n + W - 1) / W * W;
  for (int k = n; k < lanes; ++k) {
    for (int c = 0; c < 3; ++c) {
      s.n0[c][k] = c == 2 ? 1.0f : 0.0f;
      s.dn[c][k] = 0.0f;
    }
    for (int c = 0; c < 4; ++c) {
      s.p0[c][k] = c == 3 ? 1.0f : 0.0f;
      s.dp[c][k] = 0.0f;
    }
    s.mf[k] = 0.0f;
  }
  pos_vectors(p, s, lanes);
  bool rescale = false;
  for (int v = 0; v < lanes; v += W) {
    const auto needs = pos_setup_lanes<Arch, Local>(p, s, v);
    store_codes<Arch>(&s.rescale[v], vselect(needs, broadcast<F>(1.0f), broadcast<F>(0.0f)));
    rescale = any_lane(needs) || rescale;
  }
  if (__builtin_expect(!rescale, 1)) return;
  // Rare: normals, or vectors to the lights and viewer, out of the safe range. A power of two on the normals
  // changes no direction; one on the homogeneous position scales Q and R alike (pos s w - s xyz = s Q) and
  // leaves the true distance |Q| / w as it is. Chosen in double (float products may have overflowed).
  bool rescaled = false;
  for (int k = 0; k < n; ++k) {
    if (!s.rescale[k]) continue;
    // Lane k as loaded (the code below overwrites the batch's copy).
    Span sp;
    sp.count = static_cast<std::int32_t>(s.mf[k]) + 1;  // exact: count <= kMaxSpanPixels
    for (int c = 0; c < 3; ++c) {
      sp.n0[c] = s.n0[c][k];
      sp.dn[c] = s.dn[c][k];
    }
    for (int c = 0; c < 4; ++c) {
      sp.p0[c] = s.p0[c][k];
      sp.dp[c] = s.dp[c][k];
    }
    const int reach = ceil_log2(sp.count);
    int top = kNoExponent;
    for (int c = 0; c < 3; ++c) {
      top = exponent_bits(sp.n0[c]) > top ? exponent_bits(sp.n0[c]) : top;
      if (sp.count > 1) top = exponent_bits(sp.dn[c]) + reach > top ? exponent_bits(sp.dn[c]) + reach : top;
    }
    if (top != kNoExponent && (top < -40 || top > 40)) {
      for (int c = 0; c < 3; ++c) {
        s.n0[c][k] = scale_bits(sp.n0[c], -top);
        s.dn[c][k] = sp.count > 1 ? scale_bits(sp.dn[c], -top) : 0.0f;
      }
    }
    const double m = double(sp.count - 1);
    double big = 0.0;
    const auto reach_of = [&](const float* pos) {
      for (int c = 0; c < 3; ++c) {
        const double a0 = double(pos[c]) * sp.p0[3] - sp.p0[c];
        const double da = double(pos[c]) * sp.dp[3] - sp.dp[c];
        big = std::fmax(big, std::fmax(std::fabs(a0), std::fabs(a0 + m * da)));
      }
    };
    if (p.local_viewer) reach_of(p.eye);
    for (int l = 0; l < p.light_count; ++l) {
      if (p.lights[l].positional) reach_of(p.lights[l].pos);
    }
    if (big > 0.0 && std::isfinite(big)) {
      const int e = std::ilogb(big);
      if (e < -40 || e > 40) {
        for (int c = 0; c < 4; ++c) {
          s.p0[c][k] = scale_bits(sp.p0[c], -e);
          s.dp[c][k] = sp.count > 1 ? scale_bits(sp.dp[c], -e) : 0.0f;
        }
        rescaled = true;
      }
    }
  }
  if (rescaled) pos_vectors(p, s, lanes);  // the other lanes' inputs are unchanged: so are their vectors
  for (int v = 0; v < lanes; v += W) pos_setup_lanes<Arch, Local>(p, s, v);
}

// Loads spans [0, n) of jobs (n <= kBatch) into the batch and computes their coefficients.
template <class Arch, bool Local>
inline void pos_setup_batch(const Prepared& p, const SpanJob* jobs, int n, PosBatch& s) noexcept {
  for (int k = 0; k < n; ++k) {
    const Span& sp = jobs[k].span;
    for (int c = 0; c < 3; ++c) {
      s.n0[c][k] = sp.n0[c];
      s.dn[c][k] = sp.dn[c];
    }
    for (int c = 0; c < 4; ++c) {
      s.p0[c][k] = sp.p0[c];
      s.dp[c][k] = sp.dp[c];
    }
    s.mf[k] = static_cast<float>(sp.count - 1);
  }
  pos_setup_loaded<Arch, Local>(p, s, n);
}

// Loads spans [0, n) of a triangle into the batch straight from its planes (triangle_state.hpp): each value
// at the span's first pixel centre, a + dx gx + dy gy in double, rounded once to float, the same on every ISA;
// in lane-contiguous loops that the SIMD units' auto-vectorizer takes. Out of line: one copy per ISA unit, not
// one per triangle kernel.
__attribute__((noinline)) inline void pos_load_triangle(const detail::TrianglePlanes& t,
                                                        const TriangleSpan* const* spans, int n, PosBatch& s) noexcept {
  double dx[kBatch], dy[kBatch];
  for (int k = 0; k < n; ++k) {
    dx[k] = double(spans[k]->x) + 0.5 - t.x0;
    dy[k] = double(spans[k]->y) + 0.5 - t.y0;
    s.mf[k] = static_cast<float>(spans[k]->count - 1);
  }
  const auto plane = [&](const double* at, const double* gx, const double* gy, int c, float* v0, float* dv)
                         SPANSHADE_LAMBDA_INLINE {
                           for (int k = 0; k < n; ++k)
                             v0[k] = static_cast<float>(at[c] + dx[k] * gx[c] + dy[k] * gy[c]);
                           for (int k = 0; k < n; ++k) dv[k] = static_cast<float>(gx[c]);
                         };
  for (int c = 0; c < 3; ++c) plane(t.n, t.ngx, t.ngy, c, s.n0[c], s.dn[c]);
  for (int c = 0; c < 4; ++c) plane(t.w, t.wgx, t.wgy, c, s.p0[c], s.dp[c]);
}

// How a positional pixel loop takes 1/|A|.
enum class PosMode {
  floor,     // 1 (no normalization)
  rsqrt_nr,  // exact: hardware estimate + Newton step (IEEE sqrt and division where that is faster)
  ieee,      // exact-ieee: IEEE sqrt and division, no FMA
};

// Light factor g of one light (attenuation, spot cone) from |Q|, 1/w and -L.S; 1 for a light with neither.
template <class F, bool Ieee>
SPANSHADE_INLINE F light_factor(const detail::PreparedLight& L, F q_len, F inv_w, F minus_ls) noexcept {
  const F one = broadcast<F>(1.0f);
  F g = one;
  if (L.attenuated) {
    // The true distance d = |Q| / (1/w), capped so that k_q d^2 stays finite (1e36: g is 0 to float anyway).
    const F d = vmin(vdiv(q_len, inv_w), broadcast<F>(1e18f));
    const F den = broadcast<F>(L.att[0]) + d * (broadcast<F>(L.att[1]) + d * broadcast<F>(L.att[2]));
    g = Ieee ? vdiv(one, den) : vrcp_nr(den);
  }
  if (L.spot) {
    const F c = vmax(minus_ls, broadcast<F>(0.0f));
    const float e = L.spot_exponent;
    const F fall = std::floor(e) == e ? pow_int(c, static_cast<std::int32_t>(e)) : pow_general(c, e);
    g = vselect(minus_ls >= broadcast<F>(L.spot_cos), g * fall, broadcast<F>(0.0f));
  }
  return g;
}

// One vector of pixels in dot form (exact, exact-ieee, floor): lane k of the batch, every coefficient broadcast.
template <class Arch, Variant V, bool Local, bool Factors, PosMode Mode>
SPANSHADE_INLINE void pos_dot_loop(const Prepared& p, const SpanArgs& args, const PosBatch& b, int k) noexcept {
  using F = typename Lanes<Arch>::F;
  constexpr bool Ieee = Mode == PosMode::ieee || (Mode == PosMode::rsqrt_nr && kSqrtBeatsRsqrt<Arch>);
  constexpr bool Fused = Mode != PosMode::ieee;
  const auto madd = [](F x, F y, F z) SPANSHADE_LAMBDA_INLINE { return Fused ? vfma(x, y, z) : x * y + z; };
  const auto inv_len = [](F q) SPANSHADE_LAMBDA_INLINE {
    if constexpr (Mode == PosMode::floor) {
      (void)q;
      return broadcast<F>(1.0f);
    } else {
      const F safe = vmax(q, broadcast<F>(kSquareFloor));
      if constexpr (Ieee) {
        return vdiv(broadcast<F>(1.0f), vsqrt(safe));
      } else {
        return vrsqrt_nr(safe);
      }
    }
  };
  struct Quad {
    F c0, c1, c2;
  };
  const auto quad_of = [&](const float(*row)[kBatch]) SPANSHADE_LAMBDA_INLINE {
    return Quad{broadcast<F>(row[0][k]), broadcast<F>(row[1][k]), broadcast<F>(row[2][k])};
  };
  const auto at = [&](const Quad& c, F i) SPANSHADE_LAMBDA_INLINE { return madd(madd(c.c2, i, c.c1), i, c.c0); };
  const auto line = [&](const Quad& c, F i) SPANSHADE_LAMBDA_INLINE { return madd(c.c1, i, c.c0); };
  const int lights = p.light_count;
  const Quad pp = quad_of(b.pp), pr = quad_of(b.pr);
  const Quad rr = Local ? quad_of(b.rr) : Quad{};
  Quad qq[kMaxLights], pq[kMaxLights], qr[kMaxLights];
  F sq0[kMaxLights], sq1[kMaxLights];
  for (int l = 0; l < lights; ++l) {
    qq[l] = quad_of(b.qq[l]);
    pq[l] = quad_of(b.pq[l]);
    qr[l] = quad_of(b.qr[l]);
    sq0[l] = broadcast<F>(b.sq[l][0][k]);
    sq1[l] = broadcast<F>(b.sq[l][1][k]);
  }
  const F w0 = broadcast<F>(b.p0[3][k]), dw = broadcast<F>(b.dp[3][k]);
  const F zero = broadcast<F>(0.0f), two = broadcast<F>(2.0f);
  // |Q^ + R^|^2 from Q and R at pixel i (the rare lanes where L is nearly -V).
  const auto half_sum_from_components = [&](int l, F i, F rq, F rv) SPANSHADE_LAMBDA_INLINE {
    F hh = zero;
    for (int c = 0; c < 3; ++c) {
      const F qc = madd(broadcast<F>(b.dq[l][c][k]), i, broadcast<F>(b.q0[l][c][k]));
      const F rc = Local ? madd(broadcast<F>(b.dr[c][k]), i, broadcast<F>(b.r0[c][k])) : broadcast<F>(b.r0[c][k]);
      const F hc = madd(qc, rq, rc * rv);
      hh = madd(hc, hc, hh);
    }
    return hh;
  };
  for_each_vector<Arch, kSpecular<V>>(p, args, [&](F i) SPANSHADE_LAMBDA_INLINE {
    const F rp = inv_len(at(pp, i));
    F rv = broadcast<F>(1.0f), nv;
    if constexpr (Local) {
      rv = inv_len(at(rr, i));
      nv = at(pr, i) * (rp * rv);
    } else {
      nv = line(pr, i) * rp;
    }
    F sum = broadcast<F>(p.ambient);
    for (int l = 0; l < lights; ++l) {
      const detail::PreparedLight& L = p.lights[l];
      const F q2 = at(qq[l], i);
      const F rq = inv_len(q2);
      const F nl = at(pq[l], i) * (rp * rq);
      F term = broadcast<F>(L.kd) * vmax(nl, zero);
      if constexpr (kSpecular<V>) {
        const F lv = (Local ? at(qr[l], i) * rv : line(qr[l], i)) * rq;
        // |L + V|^2 = 2 + 2 L.V; where it vanishes (L = -V) the half vector is undefined and N.H is 0 (floor: 1).
        const F hh = madd(two, lv, two);
        F rh = inv_len(hh);
        if constexpr (Mode != PosMode::floor) {
          // As L turns against V, 2 + 2 L.V cancels: its error stays ~1e-7 while it shrinks as |L + V|^2, so
          // N.H's grows as 1 / |L + V|^2 (1 LSB at |L + V| = 0.013, n = 32). Where it is below 1 (L.V < -1/2)
          // those lanes take |L + V|^2 from the vectors' components instead (exact-naive's: 1 / |L + V|; the
          // numerator N.L + N.V is no worse than N.(L + V) from components).
          const auto opposed = hh < broadcast<F>(1.0f);
          if (__builtin_expect(any_lane(opposed), 0)) {
            rh = vselect(opposed, inv_len(half_sum_from_components(l, i, rq, rv)), rh);
          }
        }
        term = term + specular_term<V>(p, (nl + nv) * rh, L.ks);
      }
      if constexpr (Factors) {
        if (L.attenuated | L.spot) {
          const F inv_w = madd(dw, i, w0);
          const F q_len = Mode == PosMode::floor ? q2 : q2 * rq;
          term = term * light_factor<F, Ieee>(L, q_len, inv_w, zero - madd(sq1[l], i, sq0[l]) * rq);
        }
      }
      sum = sum + term;
    }
    return sum;  // unclamped: the output stage clamps, rgba after the colour
  });
}

// A vector towards pos (a point light or the eye) along lane k, recentred on its shortest pixel c as the
// careful path recentres the normal: A(i) = A(c) + (i - c) dA with A(c) and dA rounded once from double, so a
// light or eye close to the surface keeps its direction where pos (1/w) - xyz cancels.
struct RecentredTowards {
  float a[3], da[3];
  float c;
};
__attribute__((noinline)) inline RecentredTowards recentre_towards(const float* pos, const PosBatch& b,
                                                                   int k) noexcept {
  double a0[3], da[3];
  for (int c = 0; c < 3; ++c) {
    a0[c] = exact_double(pos[c]) * exact_double(b.p0[3][k]) - exact_double(b.p0[c][k]);
    da[c] = exact_double(pos[c]) * exact_double(b.dp[3][k]) - exact_double(b.dp[c][k]);
  }
  const double c = shortest_pixel(a0, da, double(b.mf[k]));
  RecentredTowards r;
  r.c = static_cast<float>(c);
  for (int k3 = 0; k3 < 3; ++k3) {
    r.a[k3] = static_cast<float>(a0[k3] + c * da[k3]);
    r.da[k3] = static_cast<float>(da[k3]);
  }
  return r;
}

// exact-naive, and every method's careful path: per pixel P, Q, R from their components, each normalized with
// one sqrt and three divisions, H = L^ + V^ likewise; pixels whose 1/w is not > 0 get ambient only. IEEE
// operations only (no FMA), so exact-ieee's careful spans stay bit-identical across ISAs. Careful (spans not in
// dot-form state) recentres every vector on its shortest pixel; exact-naive's other spans (no vector below 1/4
// of its longer end) cannot cancel and skip it: its per-span search and per-pixel shift would cost exact-naive,
// the paper's baseline, about 10 % on the bench's short point-light spans (avx2, Zen 5).
template <class Arch, Variant V, bool Local, bool Factors, bool Careful>
SPANSHADE_INLINE void pos_vector_loop(const Prepared& p, const SpanArgs& args, const PosBatch& b, int k) noexcept {
  using F = typename Lanes<Arch>::F;
  const F zero = broadcast<F>(0.0f), one = broadcast<F>(1.0f);
  // Q per light and R at pixel i: on a careful span recentred where they come from positions; otherwise as
  // the setup rounded them (a directional light's Q and an infinite viewer's R are constant).
  RecentredTowards r_form{}, q_form[kMaxLights];
  if constexpr (Careful) {
    for (int c = 0; c < 3; ++c) r_form.a[c] = b.r0[c][k];  // R = V (infinite viewer)
    if (Local) r_form = recentre_towards(p.eye, b, k);
    for (int l = 0; l < p.light_count; ++l) {
      RecentredTowards& q = q_form[l];
      if (p.lights[l].positional) {
        q = recentre_towards(p.lights[l].pos, b, k);
      } else {
        q = RecentredTowards{};
        for (int c = 0; c < 3; ++c) q.a[c] = b.q0[l][c][k];
      }
    }
  }
  const auto affine = [&](const RecentredTowards& form, const float(*a)[kBatch], const float(*da)[kBatch], F i, F* out)
                          SPANSHADE_LAMBDA_INLINE {
                            if constexpr (Careful) {
                              const F j = i - broadcast<F>(form.c);  // exact: small integers
                              for (int c = 0; c < 3; ++c)
                                out[c] = broadcast<F>(form.a[c]) + j * broadcast<F>(form.da[c]);
                            } else {
                              (void)form;
                              for (int c = 0; c < 3; ++c) out[c] = broadcast<F>(a[c][k]) + i * broadcast<F>(da[c][k]);
                            }
                          };
  // Unit vector of a (zero where a has zero length) and |a|.
  const auto unit = [&](const F* a, F* out) SPANSHADE_LAMBDA_INLINE {
    const F len = vsqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]);
    const auto live = len > zero;
    const F safe = vselect(live, len, one);
    for (int c = 0; c < 3; ++c) out[c] = vselect(live, vdiv(a[c], safe), zero);
    return len;
  };
  const auto dot = [](const F* x, const F* y)
                       SPANSHADE_LAMBDA_INLINE { return x[0] * y[0] + x[1] * y[1] + x[2] * y[2]; };
  // The normal: on a careful span as the careful path takes it (method_careful.inl), recentred on its shortest
  // pixel c, P(i) = nc + (i - c) dn, so that cancellation in n0 + i dn cannot turn an ill-conditioned pixel's
  // direction. Every span is scaled so that each |P|^2 that counts is a normal float; a pixel shorter than 2^-90
  // of the span's longest end component shades as a zero normal (spanshade.h, Span).
  Recentred rc;
  {
    float n0[3], dn[3];
    for (int c = 0; c < 3; ++c) {
      n0[c] = b.n0[c][k];
      dn[c] = b.dn[c][k];
    }
    if constexpr (Careful) {
      rc = recentre(n0, dn, static_cast<std::int32_t>(b.mf[k]));
    } else {
      double big = 0.0;
      for (int c = 0; c < 3; ++c) {
        const double end = double(n0[c]) + double(b.mf[k]) * double(dn[c]);
        big = std::fmax(big, std::fmax(std::fabs(double(n0[c])), std::fabs(end)));
      }
      const double scale = careful_scale(big);
      rc.c = 0.0f;
      for (int c = 0; c < 3; ++c) {
        rc.nc[c] = flushed(double(n0[c]) * scale);
        rc.dn[c] = flushed(double(dn[c]) * scale);
      }
    }
  }
  const F min_length = broadcast<F>(std::sqrt(kCarefulMinLength2));
  const int lights = p.light_count;
  for_each_vector<Arch, kSpecular<V>>(p, args, [&](F i) SPANSHADE_LAMBDA_INLINE {
    F P[3], N[3], R[3], Vu[3];
    const F j = Careful ? i - broadcast<F>(rc.c) : i;
    for (int c = 0; c < 3; ++c) P[c] = broadcast<F>(rc.nc[c]) + j * broadcast<F>(rc.dn[c]);
    const auto long_enough = unit(P, N) >= min_length;
    affine(r_form, b.r0, b.dr, i, R);
    if constexpr (Local) {
      unit(R, Vu);
    } else {
      for (int c = 0; c < 3; ++c) Vu[c] = R[c];  // the unit view direction
    }
    const F inv_w = broadcast<F>(b.p0[3][k]) + i * broadcast<F>(b.dp[3][k]);
    F sum = zero;
    for (int l = 0; l < lights; ++l) {
      const detail::PreparedLight& L = p.lights[l];
      F Q[3], Lu[3];
      affine(q_form[l], b.q0[l], b.dq[l], i, Q);
      const F q_len = unit(Q, Lu);
      F term = broadcast<F>(L.kd) * vmax(dot(N, Lu), zero);
      if constexpr (kSpecular<V>) {
        F Hs[3], Hu[3];
        for (int c = 0; c < 3; ++c) Hs[c] = Lu[c] + Vu[c];
        unit(Hs, Hu);
        term = term + specular_term<V>(p, dot(N, Hu), L.ks);
      }
      if constexpr (Factors) {
        if (L.attenuated | L.spot) {
          const F axis[3] = {broadcast<F>(L.spot_axis[0]), broadcast<F>(L.spot_axis[1]), broadcast<F>(L.spot_axis[2])};
          term = term * light_factor<F, true>(L, q_len, inv_w, zero - dot(axis, Lu));
        }
      }
      sum = sum + term;
    }
    // Behind the eye, or a zero normal: ambient only (whatever the exponent: 0^0 = 1 lights nothing). max(x, 0)
    // first: it scrubs a NaN of overflowed inputs (maxps semantics).
    const auto in_front = inv_w > zero;
    const auto lit = in_front & long_enough;
    sum = vselect(lit, vmax(sum, zero), zero);
    return broadcast<F>(p.ambient) + sum;  // unclamped: the output stage clamps, rgba after the colour
  });
}

// The careful path out of line: rare on meshes, and one copy serves every method.
template <class Arch, Variant V, bool Local, bool Factors>
__attribute__((noinline)) void pos_careful_loop(const Prepared& p, const SpanArgs& args, const PosBatch& b,
                                                int k) noexcept {
  pos_vector_loop<Arch, V, Local, Factors, true>(p, args, b, k);
}

// 1 for lanes whose setup state is not kSpanOk, else 0.
template <class Arch>
SPANSHADE_INLINE typename Lanes<Arch>::F state_of_pos(const PosBatch& s, int v) noexcept {
#if SPANSHADE_ISA_SIMD
  using F = typename Lanes<Arch>::F;
  const auto codes = xsimd::to_float(Lanes<Arch>::I::load_unaligned(&s.state[v]));
  return xsimd::select(codes == F(0.0f), F(0.0f), F(1.0f));
#else
  return s.state[v] == kSpanOk ? 0.0f : 1.0f;
#endif
}

#include "method_positional_adaptive.inl"

// adaptive fits only scenes without light factors; with them it is exact (docs/MATH.md §11.3).
template <Method M, bool Factors>
inline constexpr bool kPosFits = M == Method::adaptive && !Factors;

// The pixels of the batch's spans [0, n), set up: lane_args[k] gives lane k's count and outputs (the positional
// loops read the batch's coefficients, never SpanArgs::n0 or dn). One copy serves the span and the triangle
// kernels: inlined into both, it doubled the positional kernels' code and made each ISA unit compile 28 %
// longer.
template <class Arch, Method M, Variant V, bool Local, bool Factors>
__attribute__((noinline)) void pos_shade_batch(const Prepared& p, PosBatch& batch, int n,
                                               const SpanArgs* lane_args) noexcept {
  constexpr bool kFits = kPosFits<M, Factors>;
  if constexpr (kFits) {
    constexpr int W = Lanes<Arch>::kWidth;
    for (int v = 0; v < (n + W - 1) / W * W; v += W) pos_classify_lanes<Arch, V, Local>(p, batch, v);
  }
  for (int k = 0; k < n; ++k) {
    const SpanArgs& args = lane_args[k];
    if (args.count <= 0) continue;
    if (batch.state[k] == kSpanAmbient) {
      shade_ambient<Arch>(p, args);
    } else if (kFits && batch.tier[k] == 1) {
      using F = typename Lanes<Arch>::F;
      const PosFitCoef<Arch> c{batch, k};
      for_each_vector<Arch, kSpecular<V>>(
          p, args, [&](F idx) SPANSHADE_LAMBDA_INLINE { return fitted_pixel<Arch, V>(p, c, idx); });
    } else if constexpr (M == Method::floor) {
      pos_dot_loop<Arch, V, Local, Factors, PosMode::floor>(p, args, batch, k);
    } else if (batch.state[k] != kSpanOk) {
      pos_careful_loop<Arch, V, Local, Factors>(p, args, batch, k);
    } else if constexpr (M == Method::exact_naive) {
      pos_vector_loop<Arch, V, Local, Factors, false>(p, args, batch, k);
    } else if constexpr (M == Method::exact_ieee) {
      pos_dot_loop<Arch, V, Local, Factors, PosMode::ieee>(p, args, batch, k);
    } else {
      pos_dot_loop<Arch, V, Local, Factors, PosMode::rsqrt_nr>(p, args, batch, k);
    }
  }
}

// A span kernel for positional scenes: spans [0, n), kBatch at a time (span_kernel's structure).
template <class Arch, Method M, Variant V, bool Local, bool Factors>
void positional_span_kernel(const Prepared& p, const SpanJob* jobs, std::int32_t n) noexcept {
  PosBatch batch;
  for (std::int32_t first = 0; first < n; first += kBatch) {
    const int in_batch = n - first < kBatch ? static_cast<int>(n - first) : kBatch;
    if (in_batch == 1 && !kPosFits<M, Factors>) {
      // One span: the setup in one scalar lane (the same IEEE operations as a vector lane). adaptive keeps the
      // vector lanes: its estimates (rsqrt, rcp) differ between them, and shade_spans() == shade_span().
      pos_setup_batch<ScalarArch, Local>(p, jobs + first, 1, batch);
    } else {
      pos_setup_batch<Arch, Local>(p, jobs + first, in_batch, batch);
    }
    SpanArgs args[kBatch];
    for (int k = 0; k < in_batch; ++k) {
      const SpanJob& j = jobs[first + k];
      args[k] = SpanArgs{j.span.count, j.span.n0, j.span.dn, j.intensity, j.rgba};
    }
    pos_shade_batch<Arch, M, V, Local, Factors>(p, batch, in_batch, args);
  }
}

// shade_triangle() for positional scenes: each span's n0, dn, p0, dp from the triangle's planes straight into
// the batch (no Span in between), then the span kernel's setup and pixels.
template <class Arch, Method M, Variant V, bool Local, bool Factors>
void positional_triangle_kernel(const Prepared& p, const Triangle& tri, const TriangleSpan* spans,
                                std::int32_t n) noexcept {
  detail::TrianglePlanes planes;
  detail::triangle_planes(tri, &planes);
  PosBatch batch;
  const TriangleSpan* lane_span[kBatch];
  int pending = 0;
  const auto shade_pending = [&]() SPANSHADE_LAMBDA_INLINE {
    pos_load_triangle(planes, lane_span, pending, batch);
    if (pending == 1 && !kPosFits<M, Factors>) {
      pos_setup_loaded<ScalarArch, Local>(p, batch, 1);  // as positional_span_kernel sets up one span
    } else {
      pos_setup_loaded<Arch, Local>(p, batch, pending);
    }
    SpanArgs args[kBatch];
    for (int k = 0; k < pending; ++k) {
      const TriangleSpan& t = *lane_span[k];
      args[k] = SpanArgs{t.count, nullptr, nullptr, t.intensity, t.rgba};
    }
    pos_shade_batch<Arch, M, V, Local, Factors>(p, batch, pending, args);
    pending = 0;
  };
  for (std::int32_t k = 0; k < n; ++k) {
    if (spans[k].count <= 0) continue;
    lane_span[pending++] = &spans[k];
    if (pending == kBatch) shade_pending();
  }
  if (pending > 0) shade_pending();
}
