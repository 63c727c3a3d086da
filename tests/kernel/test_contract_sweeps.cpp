// The contract swept over its whole input domain, per ISA: exponents up to kMaxExponent, coefficients from 0 and the
// denormals to FLT_MAX, pixels by conditioning, and FTZ/DAZ on every input family. Each checks spanshade.h's
// contract as stated: the exact methods within bounds.hpp's exact_bound (kappa capped at 12) of float64 Phong,
// adaptive within its tolerance of it, and the caller's FTZ/DAZ changing no 8-bit output.

#include "bounds.hpp"
#include "fp_control.hpp"
#include "support.hpp"
#include <shader_state.hpp>

namespace spanshade::test {
namespace {

constexpr Method kExactFamily[] = {Method::exact_naive, Method::exact, Method::exact_ieee};
constexpr Method kShadingMethods[] = {Method::exact_naive, Method::exact,   Method::exact_ieee, Method::gouraud,
                                      Method::lyon,        Method::angular, Method::bisection,  Method::adaptive};

// float64 Phong with prepare()'s unit vectors.
reference::Lighting lighting_of(const ShadingSetup& setup, const Shader& shader) {
  reference::Lighting lit = reference::lighting_from(setup);
  for (int l = 0; l < lit.light_count; ++l) {
    const auto& pl = spanshade::detail::state_of(shader).prepared.lights[l];
    lit.l[l] = glm::dvec3(pl.l[0], pl.l[1], pl.l[2]);
    lit.h[l] = glm::dvec3(pl.h[0], pl.h[1], pl.h[2]);
    lit.kd[l] = pl.kd;
    lit.ks[l] = pl.ks;
  }
  lit.ambient = spanshade::detail::state_of(shader).prepared.ambient;
  return lit;
}

// Shades with prepare() and shade_span() under FTZ+DAZ or not.
Shaded shade_mxcsr(const ShadingSetup& setup, const Span& span, bool ftz, Shader* shader_out = nullptr) {
  const std::uint64_t saved = test::fp_control();
  if (ftz) test::set_fp_control(saved | test::kFlushDenormals);
  Shader shader;
  const Status st = prepare(setup, &shader);
  Guarded g(span.count, 1);
  const Status shaded = st == Status::ok ? shade_span(shader, span, g.intensity(), g.rgba()) : st;
  test::set_fp_control(saved);
  EXPECT_EQ(shaded, Status::ok) << status_message(shaded);
  std::string where;
  EXPECT_TRUE(g.intact(&where)) << where;
  if (shader_out) *shader_out = shader;
  Shaded out;
  out.intensity.assign(g.intensity(), g.intensity() + span.count);
  out.rgba.assign(g.rgba(), g.rgba() + span.count);
  return out;
}

class ContractSweeps : public IsaTest {
 protected:
  // Exact family within exact_bound, adaptive within tolerance + exact's bound, every method sane and unchanged
  // (rgba) by FTZ/DAZ.
  void check(ShadingSetup setup, const Span& span, const std::string& what) {
    for (Method m : kShadingMethods) {
      setup.method = m;
      setup.isa = isa();
      Shader shader;
      const Shaded out = shade_mxcsr(setup, span, false, &shader);
      const Shaded flushed = shade_mxcsr(setup, span, true);
      const std::string label = label_of(isa(), m, what);
      ASSERT_TRUE(outputs_sane(out, setup)) << label;
      ASSERT_EQ(out.rgba, flushed.rgba) << label << ": FTZ/DAZ changed the 8-bit output";
      const bool exact = m == Method::exact_naive || m == Method::exact || m == Method::exact_ieee;
      if (!exact && m != Method::adaptive) continue;
      const reference::Lighting lit = lighting_of(setup, shader);
      const Terms t = terms_of(lit);
      for (int i = 0; i < span.count; ++i) {
        const double ref = reference::phong_pixel(lit, span, i);
        const double bound = exact_bound(exact ? m : Method::exact, t, span, i) +
                             (m == Method::adaptive ? setup.tolerance_lsb / 255.0 : 0.0);
        ASSERT_LE(std::fabs(out.intensity[std::size_t(i)] - ref), bound)
            << label << ", pixel " << i << " of " << span.count << ": " << out.intensity[std::size_t(i)] << " against "
            << ref << ", kappa " << kappa(span, i);
      }
    }
  }
};

// Exponents 0 .. kMaxExponent, integer and not, on spans whose highlight lies on or near the span.
TEST_P(ContractSweeps, ExponentsUpToTheMaximum) {
  std::mt19937 rng(14201);
  for (double n :
       {0.0, 1.0, 1.5, 2.0, 7.25, 32.0, 128.0, 1000.0, 2047.5, 2048.0, 3000.0, 4095.5, double(kMaxExponent)}) {
    for (int k = 0; k < scaled(12); ++k) {
      const SpanCase c = random_span(rng, 300);
      ShadingSetup setup = random_setup(rng, c.span, n, Method::exact, isa());
      setup.tolerance_lsb = k % 3 == 0 ? 0.25f : k % 3 == 1 ? 1.0f : 4.0f;
      check(setup, c.span, "exponent " + std::to_string(n) + ", span " + std::to_string(k));
    }
  }
}

// Every coefficient from 0 and the denormals to kMaxCoefficient (accepted) and beyond (refused).
TEST_P(ContractSweeps, CoefficientsFromZeroToTheMaximum) {
  std::mt19937 rng(14202);
  const float values[] = {0.0f, 0x1p-149f, 0x1p-127f, 0x1p-126f, 1e-30f,  1e-7f,
                          0.3f, 1.0f,      7.0f,      1e6f,      0x1p63f, kMaxCoefficient};
  const SpanCase c = random_span(rng, 100);
  for (int field = 0; field < 4; ++field) {
    for (float v : values) {
      ShadingSetup setup = random_setup(rng, c.span, 8.0, Method::exact, isa());
      float* target = field == 0   ? &setup.material.ambient
                      : field == 1 ? &setup.material.diffuse
                      : field == 2 ? &setup.material.specular
                                   : &setup.lights[0].intensity;
      *target = v;
      if (field == 3) setup.material.diffuse = setup.material.specular = 1.0f;  // intensity v: kd = ks = v
      check(setup, c.span, "coefficient " + std::to_string(field) + " = " + std::to_string(v));
    }
    for (float v : {2.0f * kMaxCoefficient, 3.4028235e38f}) {
      ShadingSetup setup = random_setup(rng, c.span, 8.0, Method::exact, isa());
      float* target = field == 0   ? &setup.material.ambient
                      : field == 1 ? &setup.material.diffuse
                      : field == 2 ? &setup.material.specular
                                   : &setup.lights[0].intensity;
      *target = v;
      if (field == 3) setup.material.diffuse = setup.material.specular = 1.0f;
      Shader shader;
      EXPECT_EQ(prepare(setup, &shader), Status::bad_coefficient) << "field " << field << " = " << v;
    }
  }
  // Colours: [0, 1] accepted (denormals flushed), above 1 refused.
  for (float v : {0.0f, 0x1p-140f, 0.5f, 1.0f}) {
    ShadingSetup setup = random_setup(rng, c.span, 8.0, Method::exact, isa());
    setup.material.colour[1] = setup.material.specular_colour[1] = v;  // one colour for every term
    check(setup, c.span, "colour " + std::to_string(v));
  }
  ShadingSetup over;
  over.material.colour[2] = 1.0f + 1e-6f;
  Shader shader;
  EXPECT_EQ(prepare(over, &shader), Status::bad_coefficient);
}

// Pixels by conditioning kappa_i = (|n0| + i |dn|) / |P_i| from 1 to 1e8: spans that end, start or pass near
// zero (the careful path), and spans between nearly antipodal ends.
TEST_P(ContractSweeps, PixelsAtEveryConditioning) {
  std::mt19937 rng(14203);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  double worst_kappa = 0.0;
  for (int k = 0; k < scaled(160); ++k) {
    const glm::dvec3 a = random_unit(rng), w = random_unit(rng);
    const double eps = std::pow(10.0, -double(k % 9)) * (0.5 + u01(rng));  // every decade, in quick mode too
    glm::dvec3 na, nb;
    switch (k % 3) {
      case 0:
        na = a;
        nb = eps * w;
        break;
      case 1:
        na = eps * w;
        nb = a;
        break;
      default:
        na = a + eps * w;
        nb = -a + eps * random_unit(rng);
        break;
    }
    const float fa[3] = {float(na.x), float(na.y), float(na.z)}, fb[3] = {float(nb.x), float(nb.y), float(nb.z)};
    const Span span = span_between(2 + int(u01(rng) * 200), fa, fb);
    for (int i = 0; i < span.count; ++i) {
      if (std::isfinite(kappa(span, i))) worst_kappa = std::max(worst_kappa, kappa(span, i));
    }
    ShadingSetup setup = random_setup(rng, span, k % 2 ? 32.0 : -1.0, Method::exact, isa());
    check(setup, span, "eps " + std::to_string(eps) + ", span " + std::to_string(k));
  }
  EXPECT_GT(worst_kappa, 1e6);
  std::printf("[ measured ] %-7s conditioning sweep up to kappa %.3g\n", isa_name(isa()), worst_kappa);
}

// The exact methods agree bit for bit on the careful path's spans with and without FTZ/DAZ, at any kappa.
TEST_P(ContractSweeps, CarefulPathIgnoresFtzDaz) {
  std::mt19937 rng(14204);
  for (int k = 0; k < scaled(60); ++k) {
    const glm::dvec3 a = random_unit(rng), w = random_unit(rng);
    const double scale = std::ldexp(1.0, int(rng() % 200) - 100);
    const float fa[3] = {float(a.x * scale), float(a.y * scale), float(a.z * scale)};
    const float fb[3] = {float(1e-5 * w.x * scale), float(1e-5 * w.y * scale), float(1e-5 * w.z * scale)};
    const Span span = span_between(3 + int(rng() % 100), fa, fb);
    ShadingSetup setup = random_setup(rng, span, 16.0, Method::exact, isa());
    for (Method m : kExactFamily) {
      setup.method = m;
      const Shaded plain = shade_mxcsr(setup, span, false), flushed = shade_mxcsr(setup, span, true);
      ASSERT_TRUE(same_bits(plain.intensity, flushed.intensity))
          << label_of(isa(), m, "span " + std::to_string(k) + " at scale " + std::to_string(scale));
    }
  }
}

INSTANTIATE_TEST_SUITE_P(AllIsas, ContractSweeps, ::testing::ValuesIn(kAllIsas), IsaParamName{});

}  // namespace
}  // namespace spanshade::test
