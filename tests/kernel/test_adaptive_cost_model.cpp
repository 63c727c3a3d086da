// adaptive's cost model in directional scenes (adaptive_by_length.inl, kernels.hpp): a span too short for the
// tiers to pay (under 48 px) is shaded by exact's kernel, with exact's bits through shade_span() and
// shade_spans(), in a batch that mixes short and long spans too; longer smooth spans are still fitted on scalar
// and NEON, and shaded with exact's kernels on the x86 SIMD ISAs. Positional scenes: test_positional.cpp.
#include <gtest/gtest.h>

#include <spanshade/spanshade.h>

#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "support.hpp"

namespace spanshade::test {
namespace {

class AdaptiveCostModel : public IsaTest {};

TEST_P(AdaptiveCostModel, ShortSpansShadeExactLongOnesFit) {
  const bool fits = isa() == Isa::scalar || isa() == Isa::neon;
  std::mt19937 rng(2718);
  for (const double exponent : {-1.0, 32.0}) {
    int fitted = 0;
    for (int trial = 0; trial < 40; ++trial) {
      // A smooth span (psi 2 deg, unit ends) drawn once, then shaded in several lengths, one batch of them all.
      const SpanCase c = make_span(rng, 2, 2.0, 1.0, 1.0);
      ShadingSetup base = random_setup(rng, c.span, exponent, Method::exact, isa());
      ShadingSetup adaptive_setup = base;
      adaptive_setup.method = Method::adaptive;
      const Shader exact = must_prepare(base), adaptive = must_prepare(adaptive_setup);
      float nb[3];
      for (int k = 0; k < 3; ++k) nb[k] = c.span.n0[k] + c.span.dn[k];
      const int counts[] = {1, 300, 2, 5, 47, 48, 300, 7};
      std::vector<std::vector<float>> want, single, batch;
      std::vector<SpanJob> jobs;
      for (const int count : counts) {
        const std::size_t n = static_cast<std::size_t>(count);
        want.emplace_back(n);
        single.emplace_back(n);
        batch.emplace_back(n);
      }
      for (std::size_t k = 0; k < std::size(counts); ++k) {
        const Span sp = span_between(counts[k], c.span.n0, nb);
        ASSERT_EQ(shade_span(exact, sp, want[k].data(), nullptr), Status::ok);
        ASSERT_EQ(shade_span(adaptive, sp, single[k].data(), nullptr), Status::ok);
        jobs.push_back(SpanJob{sp, batch[k].data(), nullptr});
      }
      ASSERT_EQ(shade_spans(adaptive, jobs.data(), std::int32_t(jobs.size())), Status::ok);
      for (std::size_t k = 0; k < std::size(counts); ++k) {
        const std::string label = label_of(
            isa(), Method::adaptive, (exponent < 0.0 ? "diffuse, " : "n=32, ") + std::to_string(counts[k]) + " px");
        EXPECT_EQ(single[k], batch[k]) << label;
        if (counts[k] < 48 || !fits) {
          EXPECT_EQ(single[k], want[k]) << label << ": shaded by exact's kernel";
        } else {
          fitted += single[k] != want[k];
        }
      }
    }
    if (fits) {
      EXPECT_GT(fitted, 0) << isa_name(isa()) << ": no 300-px span was fitted";
    }
  }
}

// Strongly curved spans (unit ends 60 deg apart, a light in the plane of their arc) miss both tiers' budgets
// on the diffuse terms alone, so classify_lanes rejects them early (method_adaptive.inl); shorter than
// kSegmentMinPixels they then shade exact per pixel, with exact's bits through both entries, in batches that
// mix them with smooth spans the tiers fit, and the smooth spans still fit.
TEST_P(AdaptiveCostModel, CurvedSpansRejectedEarlyShadeExact) {
  const bool fits = isa() == Isa::scalar || isa() == Isa::neon;
  for (const double exponent : {-1.0, 32.0, 7.5}) {
    ShadingSetup base;
    base.isa = isa();
    base.material.ambient = 0.1f;
    base.material.diffuse = exponent < 0.0 ? 0.9f : 0.6f;
    base.material.specular = exponent < 0.0 ? 0.0f : 0.3f;
    base.material.exponent = exponent < 0.0 ? 1.0f : float(exponent);
    base.lights[0].direction[0] = 0.6f, base.lights[0].direction[1] = 0.0f, base.lights[0].direction[2] = 0.8f;
    ShadingSetup adaptive_setup = base;
    adaptive_setup.method = Method::adaptive;
    const Shader exact = must_prepare(base), adaptive = must_prepare(adaptive_setup);
    // Arcs in the x-z plane around +z: psi 60 deg (curved) and 2 deg (smooth), alternating, 48-500 px.
    const auto ends = [](double psi_deg, float* na, float* nb) {
      const double h = 0.5 * psi_deg * 3.14159265358979 / 180.0;
      na[0] = float(-std::sin(h)), na[1] = 0.0f, na[2] = float(std::cos(h));
      nb[0] = float(std::sin(h)), nb[1] = 0.0f, nb[2] = float(std::cos(h));
    };
    const int counts[] = {48, 300, 64, 511, 129, 200, 500, 97};
    std::vector<std::vector<float>> want(std::size(counts)), single(std::size(counts)), batch(std::size(counts));
    std::vector<SpanJob> jobs;
    for (std::size_t k = 0; k < std::size(counts); ++k) {
      float na[3], nb[3];
      ends(k % 2 == 0 ? 60.0 : 2.0, na, nb);
      const Span sp = span_between(counts[k], na, nb);
      for (auto* out : {&want[k], &single[k], &batch[k]}) out->assign(std::size_t(counts[k]), -1.0f);
      ASSERT_EQ(shade_span(exact, sp, want[k].data(), nullptr), Status::ok);
      ASSERT_EQ(shade_span(adaptive, sp, single[k].data(), nullptr), Status::ok);
      jobs.push_back(SpanJob{sp, batch[k].data(), nullptr});
    }
    ASSERT_EQ(shade_spans(adaptive, jobs.data(), std::int32_t(jobs.size())), Status::ok);
    for (std::size_t k = 0; k < std::size(counts); ++k) {
      const std::string label = label_of(isa(), Method::adaptive,
                                         "n=" + std::to_string(exponent) + ", psi " + (k % 2 == 0 ? "60, " : "2, ") +
                                             std::to_string(counts[k]) + " px");
      EXPECT_EQ(single[k], batch[k]) << label;
      if (k % 2 == 0 || !fits) {
        EXPECT_EQ(single[k], want[k]) << label << ": shaded exact per pixel";
      } else {
        EXPECT_NE(single[k], want[k]) << label << ": a smooth span should be fitted";
      }
    }
  }
}

// shade_triangle() decides by the triangle's longest row (2 area / height): under 48 px it is exact's triangle
// kernel, bit for bit, on every ISA; a large smooth triangle is fitted on scalar and NEON.
TEST_P(AdaptiveCostModel, SmallTrianglesShadeExactLargeOnesFit) {
  const bool fits = isa() == Isa::scalar || isa() == Isa::neon;
  for (const double exponent : {-1.0, 32.0}) {
    for (const float size : {6.0f, 40.0f, 400.0f}) {
      // A right triangle of legs `size` (longest row = size), vertex normals 2 deg apart around +z.
      Triangle tri;
      tri.x[0] = 10.0f, tri.y[0] = 10.0f;
      tri.x[1] = 10.0f + size, tri.y[1] = 10.0f;
      tri.x[2] = 10.0f, tri.y[2] = 10.0f + size;
      const float tilt = 0.035f;
      const float normals[3][3] = {{0.0f, 0.0f, 1.0f}, {tilt, 0.0f, 1.0f}, {0.0f, tilt, 1.0f}};
      for (int v = 0; v < 3; ++v) {
        for (int c = 0; c < 3; ++c) tri.normal[v][c] = normals[v][c];
      }
      std::mt19937 rng(99);
      const SpanCase c = make_span(rng, 2, 2.0, 1.0, 1.0);
      ShadingSetup base = random_setup(rng, c.span, exponent, Method::exact, isa());
      base.lights[0].direction[0] = 0.2f, base.lights[0].direction[1] = 0.1f, base.lights[0].direction[2] = 1.0f;
      ShadingSetup adaptive_setup = base;
      adaptive_setup.method = Method::adaptive;
      const Shader exact = must_prepare(base), adaptive = must_prepare(adaptive_setup);
      // The row through the middle of the triangle, inside it.
      const int row = static_cast<int>(10.0f + 0.5f * size);
      const int count = static_cast<int>(0.5f * size) - 1;
      std::vector<float> want(static_cast<std::size_t>(count)), got(want.size());
      TriangleSpan span;
      span.x = 10, span.y = row, span.count = count, span.intensity = want.data();
      ASSERT_EQ(shade_triangle(exact, tri, &span, 1), Status::ok);
      span.intensity = got.data();
      ASSERT_EQ(shade_triangle(adaptive, tri, &span, 1), Status::ok);
      const std::string label = label_of(isa(), Method::adaptive, "triangle of " + std::to_string(int(size)) + " px");
      if (size < 48.0f || !fits) {
        EXPECT_EQ(got, want) << label << ": shaded by exact's triangle kernel";
      } else {
        EXPECT_NE(got, want) << label << ": a large smooth triangle should be fitted";
      }
    }
  }
}

INSTANTIATE_TEST_SUITE_P(AllIsas, AdaptiveCostModel, ::testing::ValuesIn(kAllIsas), IsaParamName{});

}  // namespace
}  // namespace spanshade::test
