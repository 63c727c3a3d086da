// adaptive's cost model in directional scenes (adaptive_by_length.inl, kernels.hpp): a span too short for the
// tiers to pay (under 48 px) is shaded by exact's kernel, with exact's bits through shade_span() and
// shade_spans(), in a batch that mixes short and long spans too; longer smooth spans are still fitted on scalar
// and NEON, and shaded with exact's kernels on the x86 SIMD ISAs. Positional scenes: test_positional.cpp.
#include <gtest/gtest.h>

#include <spanshade/spanshade.h>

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
      const int counts[] = {1, 300, 2, 5, 47, 300, 7};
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

INSTANTIATE_TEST_SUITE_P(AllIsas, AdaptiveCostModel, ::testing::ValuesIn(kAllIsas), IsaParamName{});

}  // namespace
}  // namespace spanshade::test
