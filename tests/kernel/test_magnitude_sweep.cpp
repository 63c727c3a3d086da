// The magnitude sweep: a span or triangle scaled by 2^k, k = -149..127, is the same shading problem
// (every method normalizes, or follows the unit ends), so every shading method must give the same bits at every
// scale as at scale 1, on every ISA, with and without the caller's FTZ/DAZ. The shapes have small integer
// (or few-bit fractional) components, so every scaled copy is exactly representable down to the denormals:
// nothing but the magnitude changes. Scale 1 is itself checked against float64 Phong. `floor` is left out (it
// does not normalize: its output scales with the normal). Grey setups and coloured ones (the colour passes).

#include "bounds.hpp"
#include "fp_control.hpp"
#include "support.hpp"
#include "triangle_support.hpp"

namespace spanshade::test {
namespace {

constexpr Method kShadingMethods[] = {Method::exact_naive, Method::exact,   Method::exact_ieee, Method::gouraud,
                                      Method::lyon,        Method::angular, Method::bisection,  Method::adaptive};

// A shape and the exponent range over which its scaled copies are exact.
struct Shape {
  Span span;
  int k_min, k_max;
  const char* name;
};

Span make(int count, std::initializer_list<float> n0, std::initializer_list<float> dn) {
  Span s;
  s.count = count;
  std::copy(n0.begin(), n0.end(), s.n0);
  std::copy(dn.begin(), dn.end(), s.dn);
  return s;
}

// Integer shapes cover k = -149 (components are integer multiples of the smallest denormal) up to where the
// largest component reaches FLT_MAX; the fractional one (multiples of 2^-5, < 1) covers the top to k = 127.
std::vector<Shape> shapes() {
  return {
      {make(1, {3, -2, 11}, {-1, 1, 0}), -149, 123, "1 px, integer"},  // its step unused (the setup zeroes it)
      {make(9, {3, -2, 11}, {-1, 1, 0}), -149, 123, "9 px, integer"},
      {make(40, {60, 25, 100}, {-3, 1, -1}), -149, 120, "40 px, integer"},
      {make(12, {0.375f, 0.5f, 0.75f}, {-0.0625f, 0.03125f, 0.0f}), -144, 127, "12 px, fractional"},
      {make(300, {120, -90, 200}, {-1, 1, -1}), -149, 119, "300 px, integer"},
  };
}

Span scaled_span(const Span& s, int k) {
  Span out = s;
  for (int c = 0; c < 3; ++c) {
    out.n0[c] = std::ldexp(s.n0[c], k);
    out.dn[c] = std::ldexp(s.dn[c], k);
  }
  return out;
}

// Diffuse and specular setups with the light and half vector near the shape's middle normal.
std::vector<ShadingSetup> setups_for(const Span& span) {
  std::mt19937 rng(7100 + span.count);
  std::vector<ShadingSetup> out;
  for (double n : {-1.0, 32.0, 4096.0}) out.push_back(random_setup(rng, span, n, Method::exact, Isa::scalar));
  // The colour model's passes too (a coloured material with a white specular colour, a second, reddish light):
  // each channel is its own shading, packed into the words.
  for (double n : {32.0, 4096.0}) {
    ShadingSetup s = random_setup(rng, span, n, Method::exact, Isa::scalar);
    s.material.colour[1] = 0.6f, s.material.colour[2] = 0.3f;
    for (float& c : s.material.specular_colour) c = 1.0f;
    s.lights[s.light_count - 1].colour[2] = 0.25f;
    out.push_back(s);
  }
  return out;
}

class MagnitudeSweep : public IsaTest {
 protected:
  // Shades the span (guarded) with or without FTZ/DAZ, restoring the caller's floating-point control.
  static Shaded shade(const Shader& shader, const Span& span, bool ftz, const std::string& label) {
    Guarded g(span.count, 3);
    const Status st =
        test::with_denormals_flushed(ftz, [&] { return shade_span(shader, span, g.intensity(), g.rgba()); });
    EXPECT_EQ(st, Status::ok) << label;
    std::string where;
    EXPECT_TRUE(g.intact(&where)) << label << ": wrote outside the output at " << where;
    Shaded out;
    out.intensity.assign(g.intensity(), g.intensity() + span.count);
    out.rgba.assign(g.rgba(), g.rgba() + span.count);
    return out;
  }
};

TEST_P(MagnitudeSweep, SpansGiveTheSameBitsAtEveryScale) {
  long checked = 0;
  for (const Shape& shape : shapes()) {
    for (ShadingSetup setup : setups_for(shape.span)) {
      for (Method m : kShadingMethods) {
        setup.method = m;
        setup.isa = isa();
        const Shader shader = must_prepare(setup);
        const std::string what =
            label_of(isa(), m,
                     std::string(shape.name) + ", exponent " +
                         std::to_string(setup.material.specular > 0 ? setup.material.exponent : 0.0f));
        const Shaded base = shade(shader, shape.span, false, what);
        if (m == Method::exact || m == Method::exact_ieee || m == Method::exact_naive || m == Method::adaptive) {
          const reference::Lighting lit = reference::lighting_from(setup);
          const double slack = m == Method::adaptive ? setup.tolerance_lsb / 255.0 : 0.0;
          for (int i = 0; i < shape.span.count; ++i) {
            ASSERT_NEAR(base.intensity[std::size_t(i)], reference::phong_pixel(lit, shape.span, i), slack + 2e-5)
                << what << ", scale 1, pixel " << i;
          }
        }
        for (int k = shape.k_min; k <= shape.k_max; ++k) {
          const Span s = scaled_span(shape.span, k);
          for (bool ftz : {false, true}) {
            const Shaded got = shade(shader, s, ftz, what);
            const bool same = same_bits(got.intensity, base.intensity) && got.rgba == base.rgba;
            ++checked;
            if (!same) {
              int i = 0;
              while (i < s.count && got.intensity[std::size_t(i)] == base.intensity[std::size_t(i)]) ++i;
              i = std::min(i, s.count - 1);
              FAIL() << what << ": scale 2^" << k << (ftz ? " with FTZ/DAZ" : "") << ", pixel " << i << " gives "
                     << got.intensity[std::size_t(i)] << " against " << base.intensity[std::size_t(i)] << " at scale 1";
            }
          }
        }
      }
    }
  }
  std::printf("[ measured ] %-7s %ld scaled spans bit-identical to scale 1\n", isa_name(isa()), checked);
}

// A triangle whose vertex normals are scaled by 2^k shades its spans with the same bits as at scale 1.
TEST_P(MagnitudeSweep, TrianglesGiveTheSameBitsAtEveryScale) {
  Triangle tri;
  const float xs[3] = {2.25f, 31.5f, 9.75f}, ys[3] = {1.5f, 12.25f, 27.0f};
  const float normals[3][3] = {{3, -2, 11}, {-4, 1, 9}, {1, 5, 10}};
  for (int v = 0; v < 3; ++v) {
    tri.x[v] = xs[v];
    tri.y[v] = ys[v];
    for (int c = 0; c < 3; ++c) tri.normal[v][c] = normals[v][c];
  }
  const std::vector<PixelRun> runs = rasterize(tri);
  ASSERT_FALSE(runs.empty());
  Span centre;
  centre.count = 1;
  centre.n0[0] = 0.0f;
  centre.n0[1] = 0.25f;
  centre.n0[2] = 1.0f;
  long checked = 0;
  for (ShadingSetup setup : setups_for(centre)) {
    for (Method m : kShadingMethods) {
      setup.method = m;
      setup.isa = isa();
      const Shader shader = must_prepare(setup);
      const std::string what = label_of(isa(), m, "triangle");
      const std::vector<Shaded> base = shade_runs(shader, tri, runs, what);
      // Down to 2^-149, where every component is a denormal (under DAZ the setup once read them as 0).
      for (int k = -149; k <= 123; ++k) {
        Triangle t = tri;
        for (auto& n : t.normal) {
          for (float& c : n) c = std::ldexp(c, k);
        }
        for (bool ftz : {false, true}) {
          TriangleRun run(runs);
          const Status st = test::with_denormals_flushed(ftz, [&] { return run.shade(shader, t); });
          ASSERT_EQ(st, Status::ok);
          const std::vector<Shaded> got = run.collect(what);
          for (std::size_t r = 0; r < runs.size(); ++r) {
            ++checked;
            for (std::size_t i = 0; i < base[r].intensity.size(); ++i) {
              ASSERT_EQ(got[r].intensity[i], base[r].intensity[i])
                  << what << ": scale 2^" << k << ", " << run_label(runs[r]) << ", pixel " << i;
              ASSERT_EQ(got[r].rgba[i], base[r].rgba[i]) << what << ": scale 2^" << k;
            }
          }
        }
      }
    }
  }
  std::printf("[ measured ] %-7s %ld scaled triangle spans bit-identical to scale 1\n", isa_name(isa()), checked);
}

INSTANTIATE_TEST_SUITE_P(AllIsas, MagnitudeSweep, ::testing::ValuesIn(kAllIsas), IsaParamName{});

}  // namespace
}  // namespace spanshade::test
