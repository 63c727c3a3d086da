// The colour model (spanshade.h): per channel I_c = ambient A_c + sum_l g_l intensity_l C_l,c (diffuse D_c N.L +
// specular S_c (N.H)^n), rgba = round(255 clamp(I_c, 0, 1)), against float64 per channel on every ISA, for the
// exact methods and adaptive, through shade_span, shade_spans and shade_triangle, directional and positional,
// both byte orders; the two_terms float output; and the checks of the colours prepare() applies.
// Setups whose channels are not proportional shade in passes that merge their bytes into the packed words,
// so every case here uses such colours (and partial vectors, guards around every output).
#include <random>
#include <vector>

#include "support.hpp"
#include "triangle_support.hpp"

namespace spanshade::test {
namespace {

constexpr Method kColourMethods[] = {Method::exact_naive, Method::exact, Method::exact_ieee, Method::adaptive};

int channel_of(std::uint32_t px, int c, PixelFormat f) {
  const int byte = f == PixelFormat::bgra8 ? 2 - c : c;
  return int((px >> (8 * byte)) & 0xFFu);
}

// Random material and light colours, none proportional to another (a channel at 0 now and then), and
// coefficients whose sum exceeds 1 where lit, so the per-channel clamp matters.
void random_colours(std::mt19937& rng, ShadingSetup& s) {
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  const auto pick = [&](float* rgb) {
    for (int c = 0; c < 3; ++c) rgb[c] = u(rng) < 0.1f ? 0.0f : u(rng);
  };
  pick(s.material.colour);
  pick(s.material.specular_colour);
  if (u(rng) < 0.5f) pick(s.material.ambient_colour);  // else A = D (the default)
  for (int l = 0; l < s.light_count; ++l) pick(s.lights[l].colour);
  s.material.ambient = 0.1f + 0.3f * u(rng);
  s.material.diffuse *= 1.8f;
  s.material.specular *= 1.8f;
}

// The same setup with one colour for every term and white lights: one kernel call, rgba = I D_c.
void one_colour(ShadingSetup& s) {
  for (int c = 0; c < 3; ++c) {
    s.material.specular_colour[c] = s.material.colour[c];
    s.material.ambient_colour[c] = -1.0f;
    for (int l = 0; l < s.light_count; ++l) s.lights[l].colour[c] = 1.0f;
  }
}

std::string where(Isa isa, Method m, PixelFormat f, int k, int i, int c) {
  return label_of(isa, m,
                  std::string(pixel_format_name(f)) + ", case " + std::to_string(k) + ", pixel " + std::to_string(i) +
                      ", channel " + std::to_string(c));
}

// Each channel within 1 of round(255 clamp(I_c, 0, 1)) for float64's I_c (the exact methods' error is far
// below an LSB; adaptive runs at 0.25 LSB).
void expect_channels(const ShadingSetup& setup, const Shaded& out, const std::vector<double> (&want)[3], Isa isa,
                     int k) {
  for (std::size_t i = 0; i < out.rgba.size(); ++i) {
    ASSERT_EQ(out.rgba[i] >> 24, 255u);
    for (int c = 0; c < 3; ++c) {
      const int expected = reference::to_lsb(want[c][i], 1.0);
      ASSERT_LE(std::abs(channel_of(out.rgba[i], c, setup.format) - expected), 1)
          << where(isa, setup.method, setup.format, k, int(i), c) << ": I_c = " << want[c][i];
    }
  }
}

class ColourModel : public IsaTest {};

TEST_P(ColourModel, ChannelsMatchFloat64) {
  std::mt19937 rng(19001);
  for (Method m : kColourMethods) {
    for (int k = 0; k < scaled(48); ++k) {
      const SpanCase c = random_span(rng, k % 3 == 0 ? (k % 2 ? 2500 : 600) : 70);  // beyond 1024: merged
      ShadingSetup setup = random_setup(rng, c.span, k % 2 ? 24.0 : -1.0, m, isa());
      random_colours(rng, setup);
      setup.format = k % 4 == 1 ? PixelFormat::bgra8 : PixelFormat::rgba8;
      setup.tolerance_lsb = 0.25f;
      const Shader shader = must_prepare(setup);
      const Shaded out = shade_checked(shader, c.span, k % 16, label_of(isa(), m));
      std::vector<double> want[3];
      for (int ch = 0; ch < 3; ++ch) {
        const reference::Lighting lit = reference::channel_lighting(setup, ch);
        for (int i = 0; i < c.span.count; ++i) want[ch].push_back(reference::phong_pixel_unclamped(lit, c.span, i));
      }
      expect_channels(setup, out, want, isa(), k);
      // The intensity output has no colour: clamp(I, 0, 1) of the grey model, as without colours.
      ShadingSetup grey = setup;
      for (int ch = 0; ch < 3; ++ch) {
        grey.material.colour[ch] = grey.material.specular_colour[ch] = 1.0f;
        grey.material.ambient_colour[ch] = -1.0f;
        for (int l = 0; l < setup.light_count; ++l) grey.lights[l].colour[ch] = 1.0f;
      }
      const Shaded plain = shade_checked(must_prepare(grey), c.span, 3, label_of(isa(), m));
      if (out.intensity.empty()) continue;
      ASSERT_EQ(std::memcmp(plain.intensity.data(), out.intensity.data(), out.intensity.size() * sizeof(float)), 0)
          << label_of(isa(), m, "case " + std::to_string(k) + ": the intensity output depends on the colours");
    }
  }
}

// A batch shades each span as shade_span() does, bit for bit, in passes too; every entry writes only its pixels.
TEST_P(ColourModel, BatchesEqualSingleSpans) {
  std::mt19937 rng(19002);
  for (Method m : kAllMethods) {
    std::vector<SpanCase> cases;
    for (int k = 0; k < 150; ++k) cases.push_back(random_span(rng, k % 10 == 0 ? 300 : 20));
    ShadingSetup setup = random_setup(rng, cases[0].span, 16.0, m, isa());
    random_colours(rng, setup);
    const Shader shader = must_prepare(setup);
    std::vector<Guarded> batch;
    std::vector<SpanJob> jobs;
    for (const SpanCase& c : cases) batch.emplace_back(c.span.count, 1);
    for (std::size_t k = 0; k < cases.size(); ++k)
      jobs.push_back({cases[k].span, batch[k].intensity(), batch[k].rgba()});
    ASSERT_EQ(shade_spans(shader, jobs.data(), std::int32_t(jobs.size())), Status::ok);
    for (std::size_t k = 0; k < cases.size(); ++k) {
      std::string at;
      ASSERT_TRUE(batch[k].intact(&at)) << label_of(isa(), m, "batch wrote outside at " + at);
      const Shaded single = shade_checked(shader, cases[k].span, int(k % 7), label_of(isa(), m));
      const std::size_t n = single.rgba.size();
      if (n == 0) continue;  // memcmp's pointers must not be null
      ASSERT_EQ(std::memcmp(batch[k].rgba(), single.rgba.data(), n * sizeof(std::uint32_t)), 0)
          << label_of(isa(), m, "span " + std::to_string(k));
      ASSERT_EQ(std::memcmp(batch[k].intensity(), single.intensity.data(), n * sizeof(float)), 0);
    }
  }
}

TEST_P(ColourModel, TrianglesMatchFloat64) {
  std::mt19937 rng(19003);
  for (Method m : kColourMethods) {
    for (int k = 0; k < scaled(24); ++k) {
      const TriangleCase t = random_triangle(rng);
      ShadingSetup setup = triangle_setup(rng, t.axis, k % 2 ? 16.0 : -1.0, m, isa());
      random_colours(rng, setup);
      setup.tolerance_lsb = 0.25f;
      const std::vector<PixelRun> runs = rasterize(t.tri);
      const std::vector<Shaded> out = shade_runs(must_prepare(setup), t.tri, runs, label_of(isa(), m, t.label));
      const Field field(t.tri);
      for (std::size_t r = 0; r < runs.size(); ++r) {
        std::vector<double> want[3];
        for (int ch = 0; ch < 3; ++ch) {
          const reference::Lighting lit = reference::channel_lighting(setup, ch);
          for (int i = 0; i < runs[r].count; ++i) {
            const glm::dvec3 n = field.normal(double(runs[r].x) + i + 0.5, double(runs[r].y) + 0.5);
            const double len = glm::length(n);
            want[ch].push_back(reference::shade_unit_unclamped(lit, len > 0.0 ? n / len : glm::dvec3(0.0)));
          }
        }
        expect_channels(setup, out[r], want, isa(), k);
      }
    }
  }
}

// A point light near the surface and a local viewer: L, V and H vary along the span in every pass (and in the
// one-colour setups, which shade in one call).
TEST_P(ColourModel, PositionalChannelsMatchFloat64) {
  std::mt19937 rng(19004);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (Method m : kColourMethods) {
    for (int k = 0; k < scaled(40); ++k) {
      SpanCase c = random_span(rng, k % 3 == 0 ? 1500 : 50);
      const double x0 = u(rng), z = -3.0 + 0.5 * u(rng), step = 2.0 / std::max(1, c.span.count);
      c.span.p0[0] = float(x0), c.span.p0[1] = float(0.3 * u(rng)), c.span.p0[2] = float(z), c.span.p0[3] = 1.0f;
      c.span.dp[0] = float(step), c.span.dp[1] = 0.0f, c.span.dp[2] = float(0.1 * step), c.span.dp[3] = 0.0f;
      ShadingSetup setup = random_setup(rng, c.span, k % 2 ? 24.0 : -1.0, m, isa());
      setup.viewer.kind = ViewerKind::local;
      for (float& e : setup.viewer.position) e = 0.0f;
      setup.lights[0].kind = LightKind::point;
      setup.lights[0].position[0] = float(x0 + 0.5 * u(rng));
      setup.lights[0].position[1] = 1.0f;
      setup.lights[0].position[2] = float(z + 1.0);
      random_colours(rng, setup);
      if (k % 2 == 0) one_colour(setup);  // the grey kernels' colour scaling, clamped after the colour too
      setup.tolerance_lsb = 0.25f;
      const Shaded out = shade_checked(must_prepare(setup), c.span, k % 16, label_of(isa(), m, "positional"));
      std::vector<double> want[3];
      for (int ch = 0; ch < 3; ++ch) {
        const reference::Lighting lit = reference::channel_lighting(setup, ch);
        for (int i = 0; i < c.span.count; ++i) want[ch].push_back(reference::phong_pixel_unclamped(lit, c.span, i));
      }
      expect_channels(setup, out, want, isa(), k);
    }
  }
}

// Spans that pass within 1e-6 of zero length (the careful path, kappa ~ 1e6) with coloured passes: every channel
// of the exact methods still within 1 LSB of float64.
TEST_P(ColourModel, IllConditionedPixels) {
  std::mt19937 rng(19006);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (Method m : {Method::exact_naive, Method::exact, Method::exact_ieee}) {
    for (int k = 0; k < scaled(40); ++k) {
      const int count = 3 + k % 61;
      const glm::dvec3 a = glm::normalize(glm::dvec3(u(rng), u(rng), 1.0));
      const glm::dvec3 off = 1e-6 * glm::dvec3(u(rng), u(rng), u(rng));
      const double zero_at = (count - 1) * (0.2 + 0.6 * (u(rng) + 1.0) / 2.0);  // where the line passes zero
      Span span;
      span.count = count;
      for (int c = 0; c < 3; ++c) {
        span.n0[c] = float(a[c] + off[c]);
        span.dn[c] = float(-a[c] / zero_at);
      }
      ShadingSetup setup = random_setup(rng, span, k % 2 ? 32.0 : -1.0, m, isa());
      random_colours(rng, setup);
      const Shaded out = shade_checked(must_prepare(setup), span, k % 16, label_of(isa(), m, "ill-conditioned"));
      std::vector<double> want[3];
      for (int ch = 0; ch < 3; ++ch) {
        const reference::Lighting lit = reference::channel_lighting(setup, ch);
        for (int i = 0; i < span.count; ++i) want[ch].push_back(reference::phong_pixel_unclamped(lit, span, i));
      }
      expect_channels(setup, out, want, isa(), k);
    }
  }
}

// The example with a white specular colour: ambient 0.1, diffuse 0.7, specular 0.4, n = 32, colour
// (1, 0.5, 0.25), light and viewer +z, N = +z: I_c = 0.1 D_c + 0.7 D_c + 0.4, so R = 255, G = round(255 * 0.8) =
// 204, B = round(255 * 0.6) = 153 (one colour for every term would give 153 and 76 or 77).
TEST_P(ColourModel, HighlightsTakeTheLightsColour) {
  ShadingSetup setup;
  setup.material.ambient = 0.1f;
  setup.material.diffuse = 0.7f;
  setup.material.specular = 0.4f;
  setup.material.colour[1] = 0.5f;
  setup.material.colour[2] = 0.25f;
  setup.isa = isa();
  Span span;
  span.count = 37;
  for (Method m : kAllMethods) {
    if (m == Method::floor) continue;
    setup.method = m;
    const Shaded out = shade_checked(must_prepare(setup), span, 5, label_of(isa(), m));
    for (std::size_t i = 0; i < out.rgba.size(); ++i) {
      ASSERT_EQ(out.rgba[i], 0xFF99CCFFu) << label_of(isa(), m, "pixel " + std::to_string(i));
    }
    // A red light on the same material: only R is lit, G and B keep their ambient (0.05, 0.025).
    ShadingSetup red = setup;
    red.lights[0].colour[1] = red.lights[0].colour[2] = 0.0f;
    const Shaded r = shade_checked(must_prepare(red), span, 2, label_of(isa(), m, "red light"));
    for (std::size_t i = 0; i < r.rgba.size(); ++i) ASSERT_EQ(r.rgba[i], 0xFF060DFFu) << label_of(isa(), m);
  }
}

// two_terms: T_d at [0, count), T_s at [count, 2 count), unclamped, against float64; nothing else written.
TEST_P(ColourModel, TwoTermsAreTheUnclampedFactors) {
  std::mt19937 rng(19005);
  for (Method m : kColourMethods) {
    for (int k = 0; k < scaled(32); ++k) {
      const SpanCase c = random_span(rng, k % 3 == 0 ? 300 : 40);
      ShadingSetup setup = random_setup(rng, c.span, 16.0, m, isa());
      setup.material.diffuse *= 2.5f;  // T_d above 1 where lit: unclamped
      setup.material.specular *= 2.5f;
      if (k % 2) random_colours(rng, setup);
      setup.float_format = FloatFormat::two_terms;
      setup.tolerance_lsb = 0.25f;
      const Shader shader = must_prepare(setup);
      const int n = c.span.count;
      Guarded g(2 * n, 3);  // 2n floats; its rgba part is unused below
      Guarded px(n, 3);
      ASSERT_EQ(shade_span(shader, c.span, g.intensity(), px.rgba()), Status::ok);
      std::string at;
      ASSERT_TRUE(g.intact(&at)) << label_of(isa(), m, "wrote outside at " + at);
      ASSERT_TRUE(px.intact(&at)) << label_of(isa(), m, "wrote outside at " + at);
      reference::Lighting diffuse = reference::lighting_from(setup), specular = diffuse;
      specular.ambient = 0.0;
      for (int l = 0; l < setup.light_count; ++l) diffuse.ks[l] = 0.0, specular.kd[l] = 0.0;
      const double tol = m == Method::adaptive ? 0.25 / 255.0 * 1.0001 : 2e-5;
      for (int i = 0; i < n; ++i) {
        const double td = reference::phong_pixel_unclamped(diffuse, c.span, i);
        const double ts = reference::phong_pixel_unclamped(specular, c.span, i);
        ASSERT_NEAR(g.intensity()[i], td, tol * std::max(1.0, td))
            << label_of(isa(), m, "T_d, pixel " + std::to_string(i));
        ASSERT_NEAR(g.intensity()[n + i], ts, tol * std::max(1.0, ts))
            << label_of(isa(), m, "T_s, pixel " + std::to_string(i));
      }
    }
  }
}

TEST_P(ColourModel, RefusesBadColours) {
  ShadingSetup base;
  base.isa = isa();
  const float bad[] = {-0.5f, 1.0001f, std::nanf(""), INFINITY};
  for (float v : bad) {
    for (int which = 0; which < 4; ++which) {
      ShadingSetup s = base;
      float* rgb = which == 0   ? s.material.colour
                   : which == 1 ? s.material.specular_colour
                   : which == 2 ? s.material.ambient_colour
                                : s.lights[0].colour;
      if (which == 2) rgb[0] = rgb[2] = 0.5f;  // not all three negative: a colour, checked as one
      rgb[1] = v;
      Shader shader;
      EXPECT_EQ(prepare(s, &shader), Status::bad_coefficient) << "colour " << which << " = " << v;
      EXPECT_FALSE(shader_prepared(shader));
    }
  }
  ShadingSetup s = base;
  s.float_format = static_cast<FloatFormat>(kFloatFormatCount);
  Shader shader;
  EXPECT_EQ(prepare(s, &shader), Status::bad_format);
  for (float& c : s.material.ambient_colour) c = -2.0f;  // all negative: A = D
  s.float_format = FloatFormat::two_terms;
  EXPECT_EQ(prepare(s, &shader), Status::ok);
  EXPECT_STREQ(float_format_name(FloatFormat::two_terms), "two-terms");
  EXPECT_STREQ(float_format_name(FloatFormat::intensity), "intensity");
}

INSTANTIATE_TEST_SUITE_P(AllIsas, ColourModel, ::testing::ValuesIn(kAllIsas), IsaParamName{});

}  // namespace
}  // namespace spanshade::test
