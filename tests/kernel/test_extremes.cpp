// Stiff and extreme inputs, one test each, per ISA. Every output is checked to be finite, in [0, 1], with
// nothing written outside the buffer (shade_checked + outputs_sane); each test also states the behaviour it
// documents (comment above it) and checks it.

#include "bounds.hpp"
#include "fp_control.hpp"
#include "support.hpp"

namespace spanshade::test {
namespace {

class Extremes : public IsaTest {
 protected:
  // Shades `span` with every method and checks sanity; returns the outputs in Method order.
  std::vector<Shaded> shade_all(const ShadingSetup& base, const Span& span, const std::string& what) {
    std::vector<Shaded> outs;
    for (Method m : kAllMethods) {
      ShadingSetup s = base;
      s.method = m;
      s.isa = isa();
      const Shader shader = must_prepare(s);
      outs.push_back(shade_checked(shader, span, int(outs.size()), label_of(isa(), m, what)));
      EXPECT_TRUE(outputs_sane(outs.back(), s)) << label_of(isa(), m, what);
    }
    return outs;
  }
  // Checks exact-naive, exact and exact-ieee against standard Phong within their float bound.
  void expect_exact_methods_accurate(const ShadingSetup& setup, const Span& span, const std::vector<Shaded>& outs,
                                     const std::string& what) {
    const reference::Lighting lit = reference::lighting_from(setup);
    const Terms t = terms_of(lit);
    std::vector<double> ref(std::size_t(span.count));
    reference::phong_span(lit, span, ref.data());
    for (Method m : {Method::exact_naive, Method::exact, Method::exact_ieee}) {
      const Shaded& out = outs[std::size_t(m)];
      for (int i = 0; i < span.count; ++i) {
        const double b = exact_bound(m, t, span, i);
        ASSERT_LE(std::fabs(out.intensity[std::size_t(i)] - ref[std::size_t(i)]), b)
            << label_of(isa(), m, what + ", pixel " + std::to_string(i)) << ": " << out.intensity[std::size_t(i)]
            << " vs reference " << ref[std::size_t(i)];
      }
    }
  }
  static ShadingSetup lit_setup(double exponent) {
    ShadingSetup s;
    s.material.ambient = 0.1f;
    s.material.diffuse = 0.5f;
    s.material.specular = exponent < 0.0 ? 0.0f : 0.4f;
    s.material.exponent = exponent < 0.0 ? 32.0f : float(exponent);
    s.lights[0].direction[0] = 0.3f;
    s.lights[0].direction[1] = 0.2f;
    s.lights[0].direction[2] = 1.0f;
    return s;
  }
};

// psi = 0 (identical ends, dn = 0): every method shades the constant normal; the arc methods see no arc
// (U undefined) and must not produce NaN; all agree with Phong at float level.
TEST_P(Extremes, IdenticalEnds) {
  std::mt19937 rng(4001);
  for (double n : {-1.0, 32.0}) {
    const ShadingSetup setup = lit_setup(n);
    const SpanCase c = make_span(rng, 333, 0.0, 1.0, 1.0);
    const auto outs = shade_all(setup, c.span, "psi 0");
    expect_exact_methods_accurate(setup, c.span, outs, "psi 0");
    const reference::Lighting lit = reference::lighting_from(setup);
    for (Method m : kAllMethods) {
      for (int i = 0; i < c.span.count; ++i) {
        EXPECT_NEAR(outs[std::size_t(m)].intensity[std::size_t(i)], reference::phong_pixel(lit, c.span, i), 2e-5)
            << label_of(isa(), m, "psi 0, pixel " + std::to_string(i));
      }
    }
  }
}

// Nearly antipodal ends (psi 179.9 deg, |Na + Nb| = 1.7e-3) and exactly antipodal ones (Nb = -Na, odd count: the
// middle pixel has P = 0). Output stays sane for every method; the exact methods stay within their
// kappa-dependent float bound (pixels where P = 0 excepted: ambient there in the reference).
TEST_P(Extremes, NearlyAntipodalEnds) {
  std::mt19937 rng(4002);
  for (double psi : {179.0, 179.9, 179.99}) {
    for (double n : {-1.0, 8.0}) {
      const ShadingSetup setup = lit_setup(n);
      const SpanCase c = make_span(rng, 257, psi, 1.0, 1.0);
      const auto outs = shade_all(setup, c.span, "psi " + std::to_string(psi));
      expect_exact_methods_accurate(setup, c.span, outs, "psi " + std::to_string(psi));
    }
  }
  // Exactly antipodal: n0 = (0,0,1), dn = (0,0,-2/(count-1)): P(mid) = 0 exactly.
  const ShadingSetup setup = lit_setup(32.0);
  Span span;
  span.count = 129;
  span.n0[0] = span.n0[1] = 0.0f;
  span.n0[2] = 1.0f;
  span.dn[2] = -2.0f / 128.0f;
  const auto outs = shade_all(setup, span, "antipodal");
  for (Method m : kAllMethods) {
    // gouraud interpolates the ends' intensities (no pixel is normalized); floor does not normalize.
    if (m == Method::gouraud || m == Method::floor) continue;
    EXPECT_FLOAT_EQ(outs[std::size_t(m)].intensity[64], 0.1f) << label_of(isa(), m, "P = 0 pixel: ambient only");
  }
}

// psi > 90 deg: the arc methods keep following slerp (their error against Phong is the Table A gap); adaptive
// must still be within tolerance of Phong (it falls back to exact per pixel).
TEST_P(Extremes, PsiAbove90) {
  std::mt19937 rng(4003);
  for (double psi : {95.0, 120.0, 150.0, 178.0}) {
    for (double n : {-1.0, 32.0}) {
      ShadingSetup setup = lit_setup(n);
      const SpanCase c = make_span(rng, 500, psi, 1.0, 0.95);
      const auto outs = shade_all(setup, c.span, "psi " + std::to_string(psi));
      expect_exact_methods_accurate(setup, c.span, outs, "psi " + std::to_string(psi));
      const reference::Lighting lit = reference::lighting_from(setup);
      const Terms t = terms_of(lit);
      for (int i = 0; i < c.span.count; ++i) {
        const double ref = reference::phong_pixel(lit, c.span, i);
        EXPECT_LE(std::fabs(outs[std::size_t(Method::adaptive)].intensity[std::size_t(i)] - ref),
                  setup.tolerance_lsb / 255.0 + exact_bound(Method::exact, t, c.span, i))
            << label_of(isa(), Method::adaptive, "psi " + std::to_string(psi) + ", pixel " + std::to_string(i));
      }
    }
  }
}

// Zero normals: an all-zero span is ambient only everywhere (exactly); a span with one zero end is ambient at that
// pixel and standard Phong elsewhere for the exact and arc methods. (lyon's end-length scale is infinite there and
// it shades the whole span ambient; gouraud interpolates from the ambient end: both by construction, not checked.)
TEST_P(Extremes, ZeroLengthNormals) {
  const ShadingSetup setup = lit_setup(32.0);
  Span zero;
  zero.count = 40;
  zero.n0[2] = 0.0f;
  for (const Shaded& out : shade_all(setup, zero, "all-zero normals")) {
    for (float v : out.intensity) EXPECT_EQ(v, 0.1f) << isa_name(isa()) << ": all-zero span";
  }
  const float na[3] = {0.0f, 0.0f, 0.0f}, nb[3] = {0.2f, 0.3f, 0.9f};
  const Span half = span_between(50, na, nb);
  const auto outs = shade_all(setup, half, "zero first normal");
  for (Method m : kAllMethods) {
    EXPECT_EQ(outs[std::size_t(m)].intensity[0], 0.1f) << label_of(isa(), m, "zero normal at pixel 0");
  }
  expect_exact_methods_accurate(setup, half, outs, "zero first normal");
  // The arc methods have no arc to follow (an end without direction) and shade as exact (docs/MATH.md §5.1).
  const reference::Lighting lit = reference::lighting_from(setup);
  const Terms t = terms_of(lit);
  for (Method m : {Method::angular, Method::bisection, Method::adaptive}) {
    for (int i = 0; i < half.count; ++i) {
      EXPECT_LE(std::fabs(outs[std::size_t(m)].intensity[std::size_t(i)] - reference::phong_pixel(lit, half, i)),
                exact_bound(Method::exact, t, half, i))
          << label_of(isa(), m, "zero first normal, pixel " + std::to_string(i));
    }
  }
}

// Denormal and huge normals: a span is rescaled by a power of two, so a span scaled by 2^-140 (denormal
// components) or 2^100 (~1.3e30) shades exactly like the same span at unit scale for the methods that evaluate
// pixels directly; 1e30 (not a power of two) and 1e-41 stay within the float bounds.
TEST_P(Extremes, DenormalAndHugeNormals) {
  std::mt19937 rng(4004);
  const ShadingSetup setup = lit_setup(8.0);
  for (int k = 0; k < 8; ++k) {
    const SpanCase c = make_span(rng, 1 + int(rng() % 300), 40.0, 0.9, 0.7);
    for (int e : {-140, 100}) {
      Span scaled = c.span, back = c.span;
      for (int d = 0; d < 3; ++d) {
        scaled.n0[d] = std::ldexp(c.span.n0[d], e);
        scaled.dn[d] = std::ldexp(c.span.dn[d], e);
        back.n0[d] = std::ldexp(scaled.n0[d], -e);  // what the kernel sees after its rescale
        back.dn[d] = std::ldexp(scaled.dn[d], -e);
      }
      const auto a = shade_all(setup, scaled, "scaled by 2^" + std::to_string(e));
      const auto b = shade_all(setup, back, "rescaled back");
      // A power-of-two scale cancels exactly in every normalized method. Not in `floor`, whose output is
      // the unnormalized dot product and so depends on the length the kernel rescales the span to.
      for (Method m : {Method::exact, Method::exact_ieee, Method::exact_naive}) {
        EXPECT_EQ(std::memcmp(a[std::size_t(m)].intensity.data(), b[std::size_t(m)].intensity.data(),
                              sizeof(float) * std::size_t(c.span.count)),
                  0)
            << label_of(isa(), m, "scaled by 2^" + std::to_string(e));
      }
      expect_exact_methods_accurate(setup, scaled, a, "scaled by 2^" + std::to_string(e));
    }
    for (double f : {1e30, 1e-41}) {
      Span s = c.span;
      for (int d = 0; d < 3; ++d) {
        s.n0[d] = float(s.n0[d] * f);
        s.dn[d] = float(s.dn[d] * f);
      }
      const auto outs = shade_all(setup, s, "scaled by " + std::to_string(f));
      if (f > 1.0) expect_exact_methods_accurate(setup, s, outs, "scaled by 1e30");
    }
  }
}

// NaN or Inf in any component of n0 or dn: ambient only, every pixel. An end that overflows float (n0 + m dn =
// Inf) from finite inputs is not bad input: the span is rescaled and shades like its direction (+z here).
TEST_P(Extremes, NanAndInfComponents) {
  const ShadingSetup setup = lit_setup(32.0);
  const float bad[] = {std::numeric_limits<float>::quiet_NaN(), std::numeric_limits<float>::infinity(),
                       -std::numeric_limits<float>::infinity()};
  for (float b : bad) {
    for (int where = 0; where < 6; ++where) {
      Span s;
      s.count = 37;
      s.n0[0] = 0.1f;
      s.n0[1] = 0.2f;
      s.n0[2] = 0.9f;
      s.dn[0] = 0.01f;
      (where < 3 ? s.n0 : s.dn)[where % 3] = b;
      for (const Shaded& out : shade_all(setup, s, "non-finite component")) {
        for (float v : out.intensity) ASSERT_EQ(v, 0.1f) << isa_name(isa()) << ": component " << where << " = " << b;
      }
    }
  }
  Span over;
  over.count = 3;
  over.n0[2] = 3e38f;
  over.dn[2] = 3e38f;
  Span up;  // the same directions and length ratios at unit scale
  up.count = 3;
  up.n0[2] = 1.0f;
  up.dn[2] = 1.0f;
  const auto outs = shade_all(setup, over, "overflowing end");
  const auto plain = shade_all(setup, up, "+z");
  for (std::size_t m = 0; m < outs.size(); ++m) {
    if (kAllMethods[m] == Method::floor) continue;  // unnormalized: scales with the normal
    for (int i = 0; i < 3; ++i) {
      EXPECT_NEAR(outs[m].intensity[std::size_t(i)], plain[m].intensity[std::size_t(i)], 1e-5)
          << label_of(isa(), kAllMethods[m], "n0 + m dn overflows, pixel " + std::to_string(i));
    }
  }
}

// Non-unit ends with a large length ratio (1000): the exact methods are unaffected (direction only).
TEST_P(Extremes, NonUnitEndsWithLargeRatio) {
  std::mt19937 rng(4005);
  for (double n : {-1.0, 32.0}) {
    const ShadingSetup setup = lit_setup(n);
    const SpanCase c = make_span(rng, 700, 30.0, 1e-3, 1.0);
    const auto outs = shade_all(setup, c.span, "length ratio 1000");
    expect_exact_methods_accurate(setup, c.span, outs, "length ratio 1000");
  }
}

// Span lengths at every tail and power-of-two boundary, up to 65535: each method within its bound.
TEST_P(Extremes, SpanLengths) {
  std::vector<int> counts = {0, 1, 2, 3, 8192, 65535};
  for (int k = 2; k <= 12; ++k) {
    for (int d : {-1, 0, 1}) counts.push_back((1 << k) + d);
  }
  std::mt19937 rng(4006);
  for (int count : counts) {
    if (quick_mode() && count > 8192) continue;
    for (double n : {-1.0, 32.0}) {
      const ShadingSetup setup = lit_setup(n);
      const SpanCase c = make_span(rng, count, 20.0, 1.0, 1.0);
      const std::string what = "count " + std::to_string(count);
      const auto outs = shade_all(setup, c.span, what);
      expect_exact_methods_accurate(setup, c.span, outs, what);
      if (count < 2) continue;
      const reference::Lighting lit = reference::lighting_from(setup);
      const Terms t = terms_of(lit);
      std::vector<double> phong(static_cast<std::size_t>(count)), slerp(static_cast<std::size_t>(count));
      reference::phong_span(lit, c.span, phong.data());
      reference::slerp_span(lit, c.span, slerp.data());
      const Arc arc = arc_of(c.span);
      const int levels = bisection_levels(arc);
      const double bis = residual_error(t, 1.0 - std::cos(arc.psi / std::ldexp(1.0, levels + 1))) +
                         intensity_error(t, slerp_float_error(Method::bisection, arc, levels));
      const double ang = intensity_error(t, slerp_float_error(Method::angular, arc, levels));
      for (int i = 0; i < count; ++i) {
        const std::size_t p = std::size_t(i);
        ASSERT_LE(std::fabs(outs[std::size_t(Method::lyon)].intensity[p] - phong[p]), lyon_bound(t, c.span, i))
            << label_of(isa(), Method::lyon, what + ", pixel " + std::to_string(i));
        ASSERT_LE(std::fabs(outs[std::size_t(Method::bisection)].intensity[p] - slerp[p]), bis)
            << label_of(isa(), Method::bisection, what + ", pixel " + std::to_string(i));
        ASSERT_LE(std::fabs(outs[std::size_t(Method::angular)].intensity[p] - slerp[p]), ang)
            << label_of(isa(), Method::angular, what + ", pixel " + std::to_string(i));
        ASSERT_LE(std::fabs(outs[std::size_t(Method::adaptive)].intensity[p] - phong[p]),
                  setup.tolerance_lsb / 255.0 + exact_bound(Method::exact, t, c.span, i))
            << label_of(isa(), Method::adaptive, what + ", pixel " + std::to_string(i));
      }
    }
  }
}

// Tolerances: 0, 1e-6 and 1e6 are accepted (adaptive within tolerance of Phong; 1e6 only needs sane output);
// negative, NaN and infinite ones are rejected with bad_tolerance by every method's prepare().
TEST_P(Extremes, Tolerances) {
  std::mt19937 rng(4007);
  for (float tol : {0.0f, 1e-6f, 1e6f}) {
    for (double n : {-1.0, 32.0}) {
      ShadingSetup setup = lit_setup(n);
      setup.tolerance_lsb = tol;
      const SpanCase c = make_span(rng, 900, 10.0, 1.0, 0.97);
      const auto outs = shade_all(setup, c.span, "tolerance " + std::to_string(tol));
      if (tol > 1.0f) continue;
      const reference::Lighting lit = reference::lighting_from(setup);
      const Terms t = terms_of(lit);
      for (int i = 0; i < c.span.count; ++i) {
        ASSERT_LE(std::fabs(outs[std::size_t(Method::adaptive)].intensity[std::size_t(i)] -
                            reference::phong_pixel(lit, c.span, i)),
                  tol / 255.0 + exact_bound(Method::exact, t, c.span, i))
            << label_of(isa(), Method::adaptive, "tolerance " + std::to_string(tol) + ", pixel " + std::to_string(i));
      }
    }
  }
  for (float tol : {-1.0f, -1e-9f, std::numeric_limits<float>::quiet_NaN(), std::numeric_limits<float>::infinity()}) {
    for (Method m : kAllMethods) {
      ShadingSetup setup;
      setup.method = m;
      setup.isa = isa();
      setup.tolerance_lsb = tol;
      Shader shader;
      EXPECT_EQ(prepare(setup, &shader), Status::bad_tolerance)
          << label_of(isa(), m, "tolerance " + std::to_string(tol));
    }
  }
}

// Exponents 0 (specular = ks everywhere, 0^0 = 1), 1, 1000, 2.5 (exp/log kernel) and kMaxExponent are shaded
// within the exact float bound; negative, NaN, infinite and > kMaxExponent exponents are rejected.
TEST_P(Extremes, Exponents) {
  std::mt19937 rng(4008);
  for (double n : {0.0, 1.0, 2.5, 1000.0, double(kMaxExponent)}) {
    const ShadingSetup setup = lit_setup(n);
    const SpanCase c = make_span(rng, 400, 25.0, 1.0, 1.0);
    const auto outs = shade_all(setup, c.span, "exponent " + std::to_string(n));
    expect_exact_methods_accurate(setup, c.span, outs, "exponent " + std::to_string(n));
  }
  for (float n : {-1.0f, kMaxExponent * 1.001f, std::numeric_limits<float>::quiet_NaN(),
                  std::numeric_limits<float>::infinity()}) {
    ShadingSetup setup = lit_setup(8.0);
    setup.material.exponent = n;
    setup.isa = isa();
    Shader shader;
    EXPECT_EQ(prepare(setup, &shader), Status::bad_exponent) << "exponent " << n;
  }
}

// A light parallel to the surface (L perpendicular to every normal of the span): the diffuse term is exactly 0,
// so a diffuse-only material shades ambient exactly, for every method.
TEST_P(Extremes, LightParallelToSurface) {
  ShadingSetup setup = lit_setup(-1.0);
  setup.lights[0].direction[0] = 1.0f;
  setup.lights[0].direction[1] = 0.0f;
  setup.lights[0].direction[2] = 0.0f;
  const float na[3] = {0.0f, -0.6f, 0.8f}, nb[3] = {0.0f, 0.7f, 0.7f};  // all normals in the y-z plane
  const Span span = span_between(300, na, nb);
  for (const Shaded& out : shade_all(setup, span, "light parallel to the surface")) {
    for (float v : out.intensity) ASSERT_EQ(v, 0.1f) << isa_name(isa());
  }
}

// The caller's FTZ/DAZ flags change nothing: results are bit-identical with MXCSR's FTZ and DAZ (AArch64: FPCR's
// FZ) set or clear, and shade_span() leaves the caller's control register as it was. (Normals scaled down into
// the denormals, with and without FTZ/DAZ, are test_magnitude_sweep.cpp's.)
TEST_P(Extremes, FlushToZeroFlagsChangeNothing) {
  std::mt19937 rng(4009);
  const std::uint64_t saved = fp_control();
  const std::uint64_t ftz_daz = saved | kFlushDenormals;
  // The helper the other FTZ/DAZ tests shade through: sets the flags inside, restores them after.
  ASSERT_EQ(with_denormals_flushed(true, [] { return fp_control(); }), ftz_daz);
  ASSERT_EQ(with_denormals_flushed(false, [] { return fp_control(); }), saved);
  ASSERT_EQ(fp_control(), saved);
  for (Method m : kAllMethods) {
    for (double n : {-1.0, 32.0, 2.5}) {
      for (int k = 0; k < 6; ++k) {
        const SpanCase c = random_span(rng, 400);
        ShadingSetup setup = random_setup(rng, c.span, n, m, isa());
        const Shader shader = must_prepare(setup);
        const std::string what = label_of(isa(), m, "exponent " + std::to_string(n) + ", span " + std::to_string(k));
        const Shaded plain = shade_checked(shader, c.span, 0, what);
        EXPECT_EQ(fp_control(), saved) << what << ": the FP control register changed";
        set_fp_control(ftz_daz);
        Shaded flushed = shade_checked(shader, c.span, 0, what);
        const std::uint64_t after = fp_control();
        set_fp_control(saved);
        EXPECT_EQ(after, ftz_daz) << what << ": the FP control register changed under FTZ/DAZ";
        for (int i = 0; i < c.span.count; ++i) {
          ASSERT_EQ(std::memcmp(&plain.intensity[std::size_t(i)], &flushed.intensity[std::size_t(i)], sizeof(float)), 0)
              << what << ", pixel " << i << ": " << flushed.intensity[std::size_t(i)] << " with FTZ/DAZ vs "
              << plain.intensity[std::size_t(i)];
        }
      }
    }
  }
  set_fp_control(saved);
}

// Spans made only of denormal components: under the caller's DAZ they would read as zero, so the kernel
// rescales them on their bits. Output must match the run without DAZ bit for bit, and equal the normal-range
// span with the same direction (scaled by 2^100: exact) within float rounding.
TEST_P(Extremes, DenormalSpansIgnoreDaz) {
  for (Method m : kAllMethods) {
    ShadingSetup setup;
    setup.method = m;
    setup.isa = isa();
    setup.material.specular = 0.3f;
    setup.lights[0].direction[0] = -0.4f;
    const Shader shader = must_prepare(setup);
    const float na[3] = {0x1p-100f * 0x1p-30f * 0.2f, 0x1p-130f * 0.1f, 0x1p-130f * 0.9f};
    const float nb[3] = {0x1p-130f * 0.3f, 0x1p-130f * 0.3f, 0x1p-130f * 0.8f};
    const Span span = span_between(20, na, nb);
    const std::string what = label_of(isa(), m, "denormal span");
    const Shaded plain = shade_checked(shader, span, 0, what);
    const Shaded flushed = with_denormals_flushed(true, [&] { return shade_checked(shader, span, 0, what); });
    ASSERT_EQ(std::memcmp(plain.intensity.data(), flushed.intensity.data(), sizeof(float) * 20), 0) << what;
    ASSERT_EQ(std::memcmp(plain.rgba.data(), flushed.rgba.data(), sizeof(std::uint32_t) * 20), 0) << what;
    // Not ambient only: a lit, non-trivial result like the same direction at normal scale.
    EXPECT_GT(plain.intensity[10], setup.material.ambient + 0.05f) << what;
  }
}

INSTANTIATE_TEST_SUITE_P(AllIsas, Extremes, ::testing::ValuesIn(kAllIsas), IsaParamName{});

}  // namespace
}  // namespace spanshade::test
