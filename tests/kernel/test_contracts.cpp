// The kernel's contract on hostile single spans, one test per way of breaking it: tiny and huge magnitudes,
// large exponents, overflowing ends, FTZ/DAZ, zero-length pixels, huge coefficients, ill-conditioned pixels,
// gouraud's bound, lyon across ISAs. The spans are exact reproductions (values as %a; the failures they
// reproduced are in docs/EXPERIMENTS.md). Every supported ISA is forced in turn.

#include <limits>

#include "bounds.hpp"
#include "fp_control.hpp"
#include "support.hpp"
#include <shader_state.hpp>

namespace spanshade::test {
namespace {

std::vector<Isa> supported_isas() {
  std::vector<Isa> out;
  for (Isa isa : kAllIsas) {
    if (isa_supported(isa)) out.push_back(isa);
  }
  return out;
}

constexpr Method kShadingMethods[] = {Method::exact_naive, Method::exact,   Method::exact_ieee, Method::gouraud,
                                      Method::lyon,        Method::angular, Method::bisection,  Method::adaptive};

Span span_of(int count, const float (&n0)[3], const float (&dn)[3]) {
  Span s;
  s.count = count;
  for (int c = 0; c < 3; ++c) {
    s.n0[c] = n0[c];
    s.dn[c] = dn[c];
  }
  return s;
}

// float64 Phong with prepare()'s own unit vectors (judges the kernels, not the rounding of L + V).
reference::Lighting lighting_of(const ShadingSetup& setup) {
  Shader shader = must_prepare(setup);
  reference::Lighting lit = reference::lighting_from(setup);
  for (int l = 0; l < lit.light_count; ++l) {
    const auto& pl = spanshade::detail::state_of(shader).prepared.lights[l];
    lit.l[l] = glm::dvec3(pl.l[0], pl.l[1], pl.l[2]);
    lit.h[l] = glm::dvec3(pl.h[0], pl.h[1], pl.h[2]);
  }
  return lit;
}

// With ftz, prepare() and shade_span() both run under FTZ+DAZ (the caller's MXCSR is restored after).
Shaded shade_with(ShadingSetup setup, Method m, Isa isa, const Span& span, bool ftz = false) {
  setup.method = m;
  setup.isa = isa;
  Guarded g(span.count, 0);
  const Status st = test::with_denormals_flushed(ftz, [&] {
    Shader shader;
    const Status prepared = prepare(setup, &shader);
    EXPECT_EQ(prepared, Status::ok) << status_message(prepared);
    return shade_span(shader, span, g.intensity(), g.rgba());
  });
  EXPECT_EQ(st, Status::ok);
  Shaded out;
  out.intensity.assign(g.intensity(), g.intensity() + span.count);
  out.rgba.assign(g.rgba(), g.rgba() + span.count);
  return out;
}

// Every pixel within `bound` of float64 Phong.
void expect_phong(const ShadingSetup& setup, Method m, Isa isa, const Span& span, double bound, const std::string& what,
                  bool ftz = false) {
  const reference::Lighting lit = lighting_of(setup);
  const Shaded out = shade_with(setup, m, isa, span, ftz);
  for (int i = 0; i < span.count; ++i) {
    const double want = reference::phong_pixel(lit, span, i);
    EXPECT_NEAR(out.intensity[std::size_t(i)], want, bound)
        << what << ": " << label_of(isa, m, std::string("pixel ") + std::to_string(i) + (ftz ? ", FTZ/DAZ" : ""));
  }
}

// adaptive at small normal magnitudes (area-weighted normals of small triangles): its budget must not depend
// on |P|, only on direction.
TEST(Contracts, AdaptiveWithinToleranceAtSmallMagnitudes) {
  const Span span = span_of(21, {0x1p-30f, 0.0f, 0.0f}, {-0x1.99999ap-35f, 0.0f, 0x1.99999ap-35f});
  for (Isa isa : supported_isas()) {
    for (float tol : {0.25f, 0.5f, 1.0f, 2.0f}) {
      ShadingSetup setup;
      setup.tolerance_lsb = tol;
      expect_phong(setup, Method::adaptive, isa, span, tol / 255.0 + 1e-5, "tolerance " + std::to_string(tol));
      // The same shape at small and large magnitudes (2^-40..2^-21, 2^35..2^37) and between.
      for (int k = -45; k <= 40; ++k) {
        Span s = span;
        for (int c = 0; c < 3; ++c) {
          s.n0[c] = std::ldexp(span.n0[c], k + 30);
          s.dn[c] = std::ldexp(span.dn[c], k + 30);
        }
        expect_phong(setup, Method::adaptive, isa, s, tol / 255.0 + 1e-5, "scaled to 2^" + std::to_string(k));
      }
    }
  }
}

ShadingSetup ghost_setup() {
  ShadingSetup setup;
  setup.material.ambient = 0.1f;
  setup.material.diffuse = 0x1.fbabecp-6f;
  setup.material.specular = 0x1.0fcaep-1f;
  setup.material.exponent = 4096.0f;
  const float light[3] = {-0x1.ffe41ap-1f, 0x1.8fd576p-7f, 0x1.10928ep-6f};
  const float viewer[3] = {0x1.5ae384p-4f, -0x1.faebdcp-3f, -0x1.ee2b54p-1f};
  for (int c = 0; c < 3; ++c) {
    setup.lights[0].direction[c] = light[c];
    setup.viewer.direction[c] = viewer[c];
  }
  setup.lights[0].intensity = 0x1.6849bcp-1f;
  setup.tolerance_lsb = 1.0f;
  return setup;
}

// adaptive at exponent 4096: a fit between the nodes must not raise a highlight no pixel has.
TEST(Contracts, AdaptiveNoGhostHighlightAtLargeExponents) {
  const Span span = span_of(52, {-0x1.ebfb6cp-2f, 0x1.70b414p-3f, -0x1.902532p-2f},
                            {-0x1.6cb8bap-9f, -0x1.83aae4p-10f, -0x1.98d8cap-11f});
  for (Isa isa : supported_isas()) {
    for (float n : {2048.0f, 3000.5f, 4096.0f}) {
      ShadingSetup setup = ghost_setup();
      setup.material.exponent = n;
      expect_phong(setup, Method::adaptive, isa, span, 1.0 / 255.0 + 1e-5, "exponent " + std::to_string(n));
    }
  }
}

// adaptive with a light almost normal to the plane of a curved span's arc: N.L = R cos(phi - phi0) with R ~ 1e-4..
// 5e-3, the float32 rounding of 1 - (L.w)^2 (a few 1e-7) as large as R^2. A large kd makes R's error count
// (tier 0's bound fails, tier 1's is kd R times the fit's): every pixel within the tolerance plus exact's bound.
TEST(Contracts, AdaptiveLightNearlyNormalToTheArcsPlane) {
  constexpr float kd = 100.0f, tol = 0.5f;
  for (Isa isa : supported_isas()) {
    std::mt19937 rng(18006);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    double worst = 0.0;
    int worst_span = -1;
    for (int k = 0; k < 1500; ++k) {
      // An orthonormal frame: the arc's plane spanned by e1, e2, its normal w.
      const glm::dvec3 w = random_unit(rng);
      const glm::dvec3 e1 = glm::normalize(glm::cross(w, random_unit(rng))), e2 = glm::cross(w, e1);
      const double sweep = (100.0 + 50.0 * u(rng)) * M_PI / 180.0, shift = 0.3 * (u(rng) - 0.5);
      const double x0 = std::tan(shift - 0.5 * sweep), x1 = std::tan(shift + 0.5 * sweep);
      const int count = 16 + static_cast<int>(300.0 * u(rng));
      float na[3], nb[3];
      for (int c = 0; c < 3; ++c) {
        na[c] = static_cast<float>(e1[c] + x0 * e2[c]);
        nb[c] = static_cast<float>(e1[c] + x1 * e2[c]);
      }
      const double r = std::pow(10.0, -4.0 + 1.7 * u(rng)), phi = 2.0 * M_PI * u(rng);
      const glm::dvec3 light = std::sqrt(1.0 - r * r) * w + r * (std::cos(phi) * e1 + std::sin(phi) * e2);
      ShadingSetup setup;
      setup.tolerance_lsb = tol;
      setup.material.ambient = 0.3f;
      setup.material.diffuse = kd;
      setup.material.specular = 0.0f;
      for (int c = 0; c < 3; ++c) setup.lights[0].direction[c] = static_cast<float>(light[c]);
      const Span span = span_between(count, na, nb);
      const reference::Lighting lit = lighting_of(setup);
      const Shaded out = shade_with(setup, Method::adaptive, isa, span);
      for (int i = 0; i < count; ++i) {
        const double err = std::fabs(out.intensity[std::size_t(i)] - reference::phong_pixel(lit, span, i));
        if (err > worst) {
          worst = err;
          worst_span = k;
        }
      }
    }
    // exact's float bound (spanshade.h): (Sum kd) 4e-5 + 1e-6.
    EXPECT_LE(worst, tol / 255.0 + kd * 4e-5 + 1e-6)
        << label_of(isa, Method::adaptive, "span " + std::to_string(worst_span)) << ": " << worst * 255.0 << " LSB";
  }
}

// Tolerance 0 leaves adaptive no budget: it must shade like exact, bit for bit, at any exponent, any lights
// and viewer.
TEST(Contracts, AdaptiveAtToleranceZeroIsExact) {
  std::mt19937 rng(14002);
  for (Isa isa : supported_isas()) {
    for (int k = 0; k < scaled(200); ++k) {
      const SpanCase c = random_span(rng, 64);
      ShadingSetup setup = random_setup(rng, c.span, k % 2 ? 4096.0 : 2048.0, Method::exact, isa);
      setup.light_count = 2;  // the second light: the first's, turned a little (half-vector viewer)
      for (int d = 0; d < 3; ++d) {
        setup.lights[1].direction[d] = setup.lights[0].direction[d] + (d == 0 ? 0.2f : 0.0f);
        setup.half_vectors[1][d] = setup.half_vectors[0][d] + (d == 1 ? 0.05f : 0.0f);
      }
      setup.tolerance_lsb = 0.0f;
      const Shaded exact = shade_with(setup, Method::exact, isa, c.span);
      const Shaded adaptive = shade_with(setup, Method::adaptive, isa, c.span);
      ASSERT_TRUE(same_bits(exact.intensity, adaptive.intensity))
          << label_of(isa, Method::adaptive, "tolerance 0, span " + std::to_string(k));
    }
  }
}

// A span whose end n0 + m dn (and m dn) overflows float, though every pixel's normal is representable, shades
// as Phong (the setup rescales it first), and span_between gives a finite step for such ends.
TEST(Contracts, OverflowingEndsShadeRight) {
  const Span span = span_of(3, {3e38f, 0.0f, 1e38f}, {-3e38f, 0.0f, 0.0f});
  const float na[3] = {3e38f, 0.0f, 1.0f}, nb[3] = {-3e38f, 0.0f, 1.0f};
  const Span between = span_between(3, na, nb);
  for (int c = 0; c < 3; ++c) ASSERT_TRUE(std::isfinite(between.dn[c])) << "span_between dn[" << c << "]";
  EXPECT_EQ(between.dn[0], -3e38f);
  const float wide_a[3] = {-3e38f, 0.0f, 1e38f}, wide_b[3] = {3e38f, 0.0f, 1e38f};
  const Span halved = span_between(2, wide_a, wide_b);  // the step 6e38 is beyond float: both halved
  for (int c = 0; c < 3; ++c) ASSERT_TRUE(std::isfinite(halved.dn[c])) << "span_between(2) dn[" << c << "]";
  const ShadingSetup setup;
  const reference::Lighting lit = lighting_of(setup);
  EXPECT_NEAR(reference::phong_pixel(lit, span, 0), 0.38460, 1e-4);
  EXPECT_NEAR(reference::phong_pixel(lit, span, 1), 1.0, 1e-6);
  for (Isa isa : supported_isas()) {
    for (Method m : kShadingMethods) {
      for (const Span& s : {span, between, halved}) {
        const Shaded out = shade_with(setup, m, isa, s);
        for (int i = 0; i < s.count; ++i) {
          // gouraud interpolates the ends' intensities, lyon's series errs inside the span (|P| 1/3 of the ends'):
          // their own models; both are exact at the ends.
          if ((m == Method::gouraud || m == Method::lyon) && i != 0 && i != s.count - 1) continue;
          EXPECT_NEAR(out.intensity[std::size_t(i)], reference::phong_pixel(lit, s, i), 1e-5)
              << label_of(isa, m, "pixel " + std::to_string(i));
        }
      }
    }
  }
}

// FTZ+DAZ change nothing when a pixel's |P|^2 would be denormal (pixel 0: 2^-25 below the span's largest
// normal): the setup's rescale keeps every square normal.
TEST(Contracts, FtzDazChangeNothingOnTinyNormals) {
  const Span span = span_of(44, {-0x1.308bf6p-67f, -0x1.a45c1p-70f, 0x1.8cd866p-64f},
                            {0x1.72142p-44f, 0x1.18f566p-73f, 0x1.937e62p-82f});
  const ShadingSetup setup;
  for (Isa isa : supported_isas()) {
    for (Method m : kShadingMethods) {
      const Shaded plain = shade_with(setup, m, isa, span, false);
      const Shaded flushed = shade_with(setup, m, isa, span, true);
      EXPECT_EQ(plain.rgba, flushed.rgba) << label_of(isa, m, "FTZ/DAZ changed the 8-bit output");
      for (int i = 0; i < span.count; ++i) {
        EXPECT_NEAR(plain.intensity[std::size_t(i)], flushed.intensity[std::size_t(i)], 1e-30)
            << label_of(isa, m, "pixel " + std::to_string(i));
      }
      if (m == Method::gouraud || m == Method::lyon) continue;  // their own model errors
      expect_phong(setup, m, isa, span, 2e-5, "tiny normals", false);
      expect_phong(setup, m, isa, span, 2e-5, "tiny normals", true);
    }
  }
  // Denormal coefficients and direction components are flushed by prepare(), not by the caller's MXCSR.
  ShadingSetup tiny = setup;
  tiny.material.ambient = 0x1p-140f;
  tiny.material.diffuse = 0x1p-130f;
  tiny.material.specular = 0x1p-127f;
  tiny.lights[0].direction[0] = 0x1p-149f;
  for (Isa isa : supported_isas()) {
    for (Method m : kShadingMethods) {
      const Shaded plain = shade_with(tiny, m, isa, span, false);
      const Shaded flushed = shade_with(tiny, m, isa, span, true);
      EXPECT_TRUE(same_bits(plain.intensity, flushed.intensity)) << label_of(isa, m, "denormal coefficients");
      EXPECT_EQ(plain.rgba, flushed.rgba) << label_of(isa, m, "denormal coefficients");
    }
  }
}

// A zero-length pixel is ambient only, also at exponent 0 (where 0^0 = 1 would add ks), and gouraud does not
// interpolate across it.
TEST(Contracts, ZeroLengthPixelIsAmbientEvenAtExponentZero) {
  ShadingSetup setup;
  setup.material.specular = 0.5f;
  setup.material.exponent = 0.0f;
  const Span span = span_of(3, {1.0f, 0.0f, 1.0f}, {-1.0f, 0.0f, -1.0f});
  const reference::Lighting lit = lighting_of(setup);
  EXPECT_EQ(reference::phong_pixel(lit, span, 1), 0.1f);
  for (Isa isa : supported_isas()) {
    for (Method m : kShadingMethods) {
      const Shaded out = shade_with(setup, m, isa, span);
      EXPECT_EQ(out.intensity[1], 0.1f) << label_of(isa, m, "zero normal at pixel 1");
    }
    const Span antipodal = span_of(5, {0.0f, 0.6f, 0.8f}, {0.0f, -0.3f, -0.4f});  // zero at pixel 2
    const Shaded g = shade_with(setup, Method::gouraud, isa, antipodal);
    EXPECT_EQ(g.intensity[2], 0.1f) << label_of(isa, Method::gouraud, "zero normal at pixel 2");
  }
}

// Coefficient products above kMaxCoefficient would overflow the dot-form kernels: prepare() refuses them, and
// up to it every method shades right.
TEST(Contracts, HugeCoefficientsRefusedOrShadedRight) {
  ShadingSetup setup;
  setup.material.ambient = 0.0f;
  setup.material.diffuse = 0.9f;
  setup.lights[0].intensity = 3.40282347e38f;
  const float light[3] = {0x1.064d4p-3f, -0x1.b6f1a6p-1f, 0x1.fe9396p-2f};
  for (int c = 0; c < 3; ++c) setup.lights[0].direction[c] = light[c];
  Shader shader;
  for (Method m : kShadingMethods) {
    setup.method = m;
    EXPECT_EQ(prepare(setup, &shader), Status::bad_coefficient) << method_name(m);
  }
  ShadingSetup big = setup;
  big.material.diffuse = 1.0f;
  big.lights[0].intensity = kMaxCoefficient;
  ShadingSetup ambient = setup;
  ambient.lights[0].intensity = 1.0f;
  ambient.material.ambient = kMaxCoefficient * 2.0f;
  EXPECT_EQ(prepare(ambient, &shader), Status::bad_coefficient);
  const Span span =
      span_of(6, {0x1.54ce5ap+0f, -0x1.2457fcp+0f, 0x1.00e6eep+0f}, {-0x1.0cc85ep-2f, 0x1.8b7edap-2f, -0x1.902adp-3f});
  const float want[6] = {1, 1, 1, 1, 0, 0};
  for (Isa isa : supported_isas()) {
    for (Method m : kShadingMethods) {
      // gouraud interpolates between the ends (1 and 0); angular and bisection follow slerp, whose N.L near the
      // terminator (pixel 3) has another sign than Phong's.
      if (m == Method::gouraud || m == Method::angular || m == Method::bisection) continue;
      big.method = m;
      big.isa = isa;
      if (prepare(big, &shader) != Status::ok) {
        ADD_FAILURE() << label_of(isa, m, "kMaxCoefficient refused");
        continue;
      }
      const Shaded out = shade_with(big, m, isa, span);
      for (int i = 0; i < 6; ++i)
        EXPECT_EQ(out.intensity[std::size_t(i)], want[i]) << label_of(isa, m, "pixel " + std::to_string(i));
    }
  }
}

// Ill-conditioned pixels (|P_i| << |n0| + i |dn|, kappa 2e6 at pixel 3): the exact bound holds at any
// conditioning, for every exact method and adaptive (the careful paths recentre the span), in directional and
// positional scenes alike. The point light sees the surface (at the origin) from the directional light's
// direction, so both scenes have the same Phong; fuzz_span found the positional careful path without recentring
// (pixel 3 about 4 LSB off).
TEST(Contracts, IllConditionedPixelsAreExact) {
  ShadingSetup directional;
  directional.lights[0].direction[0] = -1.0f;
  directional.lights[0].direction[1] = 1.0f;
  directional.lights[0].direction[2] = 0.0f;
  ShadingSetup point = directional;
  point.lights[0].kind = LightKind::point;
  point.lights[0].position[0] = -0x1p20f;
  point.lights[0].position[1] = 0x1p20f;
  const Span span = span_of(4, {1.0f, 1e-6f, 0.0f}, {-0x1.555556p-2f, 0.0f, 0.0f});
  EXPECT_GT(kappa(span, 3), 1e6);
  for (const ShadingSetup& setup : {directional, point}) {
    const bool positional = setup.lights[0].kind == LightKind::point;
    const reference::Lighting lit = lighting_of(setup);
    const Terms t = terms_of(lit);
    EXPECT_NEAR(reference::phong_pixel(lit, span, 3), 0.755071, 1e-6);
    for (Isa isa : supported_isas()) {
      for (Method m : {Method::exact_naive, Method::exact, Method::exact_ieee, Method::adaptive, Method::lyon}) {
        if (positional && m == Method::lyon) continue;  // lyon shades directional scenes only
        const Shaded out = shade_with(setup, m, isa, span);
        for (int i = 0; i < span.count; ++i) {
          EXPECT_NEAR(out.intensity[std::size_t(i)], reference::phong_pixel(lit, span, i),
                      exact_bound(Method::exact_naive, t, span, i))
              << label_of(isa, m,
                          std::string(positional ? "point light" : "directional") + ", pixel " + std::to_string(i) +
                              ", kappa " + std::to_string(kappa(span, i)));
        }
      }
    }
  }
}

// The same cancellation in the light and view vectors: a point light and a local eye at the origin, a surface
// passing within 1e-6 of them, so that pos (1/w) - xyz = -xyz at pixel 3 is (-3e-8, -1e-6, 0) from ends of
// length ~1. The vector form recentres Q and R as it recentres the normal.
TEST(Contracts, IllConditionedLightAndViewVectorsAreExact) {
  ShadingSetup setup;
  setup.lights[0].kind = LightKind::point;
  setup.lights[0].position[2] = 0.0f;
  setup.viewer.kind = ViewerKind::local;
  Span span = span_of(4, {1.0f, -1.0f, 0.0f}, {0.0f, 0.0f, 0.0f});
  const float p0[4] = {1.0f, 1e-6f, 0.0f, 1.0f}, dp[4] = {-0x1.555556p-2f, 0.0f, 0.0f, 0.0f};
  for (int c = 0; c < 4; ++c) {
    span.p0[c] = p0[c];
    span.dp[c] = dp[c];
  }
  const reference::Lighting lit = lighting_of(setup);
  const Terms t = terms_of(lit);
  for (Isa isa : supported_isas()) {
    for (Method m : {Method::exact_naive, Method::exact, Method::exact_ieee, Method::adaptive}) {
      const Shaded out = shade_with(setup, m, isa, span);
      for (int i = 0; i < span.count; ++i) {
        EXPECT_NEAR(out.intensity[std::size_t(i)], reference::phong_pixel(lit, span, i),
                    exact_bound(Method::exact_naive, t, span, i))
            << label_of(isa, m, "pixel " + std::to_string(i));
      }
    }
  }
}

// gouraud's bound has two terms, sin(psi/2)/2 and the shortfall 1 - cos(psi/2) of the interpolated normal's
// length, which dominates above psi ~ 106 deg (here psi 140 deg, unit ends at +-70 deg about L).
TEST(Contracts, GouraudBoundIncludesTheLengthTerm) {
  ShadingSetup setup;  // ambient 0.1, diffuse 0.9, L = +z
  const double psi = 140.0 * M_PI / 180.0;
  const float na[3] = {float(std::sin(psi / 2)), 0.0f, float(std::cos(psi / 2))};
  const float nb[3] = {-na[0], 0.0f, na[2]};
  const Span span = span_between(257, na, nb);
  const reference::Lighting lit = lighting_of(setup);
  const double kd = 0.9, documented = kd * std::max(std::sin(psi / 2) / 2, 1.0 - std::cos(psi / 2));
  for (Isa isa : supported_isas()) {
    const Shaded out = shade_with(setup, Method::gouraud, isa, span);
    double worst = 0.0;
    for (int i = 0; i < span.count; ++i) {
      worst = std::max(worst, std::fabs(out.intensity[std::size_t(i)] - reference::phong_pixel(lit, span, i)));
    }
    // The bound is analytic; the kernel's float32 rounding adds a few 1e-7 per pixel (1e-5 covers it, and is far
    // below the 0.17 between the two terms here).
    constexpr double kFloatRounding = 1e-5;
    EXPECT_LE(worst, documented + kFloatRounding) << isa_name(isa);
    EXPECT_GT(worst, kd * std::sin(psi / 2) / 2) << isa_name(isa) << ": the first term alone is exceeded here";
  }
}

// lyon agrees across ISAs within 1 code per channel, also at the last pixel of spans that end near a zero normal.
TEST(Contracts, LyonAgreesAcrossIsasNearZero) {
  std::mt19937 rng(14009);
  const std::vector<Isa> isas = supported_isas();
  for (int k = 0; k < scaled(300); ++k) {
    const glm::dvec3 a = random_unit(rng), w = random_unit(rng);
    const double eps = std::pow(10.0, -1.0 - 6.0 * (k % 7) / 6.0);
    const float na[3] = {float(a.x), float(a.y), float(a.z)};
    const float nb[3] = {float(eps * w.x), float(eps * w.y), float(eps * w.z)};
    const Span span = span_between(2 + int(rng() % 60), na, nb);
    ShadingSetup setup = random_setup(rng, span, k % 3 ? 32.0 : -1.0, Method::lyon, Isa::scalar);
    const Shaded base = shade_with(setup, Method::lyon, Isa::scalar, span);
    for (Isa isa : isas) {
      const Shaded got = shade_with(setup, Method::lyon, isa, span);
      for (int i = 0; i < span.count; ++i) {
        for (int ch = 0; ch < 3; ++ch) {
          const int ca = int((base.rgba[std::size_t(i)] >> (8 * ch)) & 0xFFu),
                    cb = int((got.rgba[std::size_t(i)] >> (8 * ch)) & 0xFFu);
          ASSERT_LE(std::abs(ca - cb), 1)
              << label_of(isa, Method::lyon, "span " + std::to_string(k) + ", pixel " + std::to_string(i));
        }
      }
    }
  }
}

// A one-pixel span ignores its step, even an infinite one, also when another span of its batch needs the
// rescale (the setup's second pass must see the step it zeroed): shade_spans() equals shade_span() bit for bit.
TEST(Contracts, OnePixelSpanWithInfiniteStepInARescaledBatch) {
  Span bad;
  bad.count = 1;
  const float n0[3] = {0x1.e0a0ep-1f, 0x1.3ef698p+0f, -0x1.3d0068p-1f};
  const float dn[3] = {-std::numeric_limits<float>::infinity(), 0x1.a91608p+0f, 0x1.2eb674p+0f};
  for (int c = 0; c < 3; ++c) {
    bad.n0[c] = n0[c];
    bad.dn[c] = dn[c];
  }
  Span huge;  // needs the rescale
  huge.count = 5;
  huge.n0[2] = 1e30f;
  huge.dn[0] = 1e28f;
  for (Isa isa : supported_isas()) {
    for (Method m : kShadingMethods) {
      ShadingSetup setup;
      setup.method = m;
      setup.isa = isa;
      const Shader shader = must_prepare(setup);
      float alone = -1.0f, batched = -2.0f;
      std::vector<float> other(5);
      ASSERT_EQ(shade_span(shader, bad, &alone, nullptr), Status::ok);
      const SpanJob jobs[2] = {{huge, other.data(), nullptr}, {bad, &batched, nullptr}};
      ASSERT_EQ(shade_spans(shader, jobs, 2), Status::ok);
      EXPECT_EQ(alone, 0.1f) << label_of(isa, m, "NaN/Inf input: ambient only");
      EXPECT_EQ(batched, alone) << label_of(isa, m, "shade_spans != shade_span");
    }
  }
}

}  // namespace
}  // namespace spanshade::test
