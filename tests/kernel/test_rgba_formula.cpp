// spanshade.h's output formula, rgba8 = round(255 clamp(I colour_c, 0, 1)) per channel with the clamp after
// the colour, intensity output clamp(I, 0, 1) (clamping I first would keep a highlight on a coloured material
// from ever whitening), on every method, ISA and entry point.
#include "support.hpp"
#include "triangle_support.hpp"

namespace spanshade::test {
namespace {

constexpr Method kShadingMethods[] = {Method::exact_naive, Method::exact,   Method::exact_ieee, Method::gouraud,
                                      Method::lyon,        Method::angular, Method::bisection,  Method::adaptive};

std::uint32_t channel(std::uint32_t px, int c) { return (px >> (8 * c)) & 0xFFu; }

class RgbaFormula : public IsaTest {};

// A highlight: ambient 0.1, diffuse 0.7, specular 0.5, n = 32, colour (1, 0.5, 0.25) for every term (the
// specular colour too; test_colour_model.cpp has the white one), light and viewer +z,
// N = +z: I = 1.3, so R = 255, G = round(255 * 0.65) = 166, B = round(255 * 0.325) = 83 (clamping I first
// would give 128, 64).
TEST_P(RgbaFormula, HighlightsWhitenOnAColouredMaterial) {
  ShadingSetup setup;
  setup.material.ambient = 0.1f;
  setup.material.diffuse = 0.7f;
  setup.material.specular = 0.5f;
  setup.material.exponent = 32.0f;
  setup.material.colour[0] = 1.0f;
  setup.material.colour[1] = 0.5f;
  setup.material.colour[2] = 0.25f;
  for (int c = 0; c < 3; ++c) setup.material.specular_colour[c] = setup.material.colour[c];  // one colour
  setup.isa = isa();
  Span span;
  span.count = 37;  // N = +z everywhere
  Triangle tri;
  tri.x[1] = 40.0f;
  tri.y[2] = 40.0f;
  const std::vector<PixelRun> runs = rasterize(tri);
  for (Method m : kShadingMethods) {
    setup.method = m;
    const Shader shader = must_prepare(setup);
    const Shaded out = shade_checked(shader, span, 5, label_of(isa(), m));
    std::vector<Shaded> batched(1);
    batched[0].intensity.resize(std::size_t(span.count));
    batched[0].rgba.resize(std::size_t(span.count));
    const SpanJob job{span, batched[0].intensity.data(), batched[0].rgba.data()};
    ASSERT_EQ(shade_spans(shader, &job, 1), Status::ok);
    const std::vector<Shaded> tri_out = shade_runs(shader, tri, runs, label_of(isa(), m, "triangle"));
    std::vector<const Shaded*> all = {&out, &batched[0]};
    for (const Shaded& s : tri_out) all.push_back(&s);
    for (const Shaded* s : all) {
      for (std::size_t i = 0; i < s->rgba.size(); ++i) {
        ASSERT_EQ(s->intensity[i], 1.0f) << label_of(isa(), m, "pixel " + std::to_string(i));
        EXPECT_EQ(channel(s->rgba[i], 0), 255u) << label_of(isa(), m);
        EXPECT_EQ(channel(s->rgba[i], 1), 166u) << label_of(isa(), m);
        EXPECT_EQ(channel(s->rgba[i], 2), 83u) << label_of(isa(), m);
        EXPECT_EQ(s->rgba[i] >> 24, 255u) << label_of(isa(), m);
      }
    }
  }
}

// Random spans, materials whose sum exceeds 1 where lit (so the clamp matters) and colours in [0, 1]: every
// channel of every pixel is within 1 of round(255 clamp(I c, 0, 1)) for float64 Phong's unclamped I, wherever
// the method is exact (exact family) or the pixel's I is well away from a rounding boundary for the others.
TEST_P(RgbaFormula, ChannelsFollowTheFormulaAgainstFloat64) {
  std::mt19937 rng(16001);
  for (Method m : {Method::exact_naive, Method::exact, Method::exact_ieee, Method::adaptive}) {
    for (int k = 0; k < scaled(64); ++k) {
      const SpanCase c = random_span(rng, 256);
      ShadingSetup setup = random_setup(rng, c.span, k % 2 ? 16.0 : -1.0, m, isa());  // one colour
      setup.material.diffuse *= 1.8f;
      setup.material.specular *= 1.8f;
      setup.tolerance_lsb = 0.25f;
      const reference::Lighting lit = reference::lighting_from(setup);
      const Shaded out = shade_checked(must_prepare(setup), c.span, k % 16, label_of(isa(), m));
      for (int i = 0; i < c.span.count; ++i) {
        const double I = reference::phong_pixel_unclamped(lit, c.span, i);
        for (int ch = 0; ch < 3; ++ch) {
          const int want = reference::to_lsb(I, setup.material.colour[ch]);
          const int got = int(channel(out.rgba[std::size_t(i)], ch));
          ASSERT_LE(std::abs(got - want), 1) << label_of(isa(), m,
                                                         "span " + std::to_string(k) + ", pixel " + std::to_string(i) +
                                                             ", channel " + std::to_string(ch))
                                             << ": I = " << I;
        }
      }
    }
  }
}

INSTANTIATE_TEST_SUITE_P(AllIsas, RgbaFormula, ::testing::ValuesIn(kAllIsas), IsaParamName{});

}  // namespace
}  // namespace spanshade::test
