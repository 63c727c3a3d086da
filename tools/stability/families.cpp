#include "families.hpp"

#include <cmath>
#include <limits>
#include <random>

#include <glm/geometric.hpp>
#include <glm/vec3.hpp>

namespace spanshade::stability {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kDiffuseOnly = -1.0;  // exponent argument meaning "no specular term"

glm::dvec3 random_unit(std::mt19937& rng) {
  std::normal_distribution<double> g;
  for (;;) {
    const glm::dvec3 v{g(rng), g(rng), g(rng)};
    const double len = glm::length(v);
    if (len > 1e-6) return v / len;
  }
}

glm::dvec3 random_perpendicular(std::mt19937& rng, const glm::dvec3& a) {
  for (;;) {
    const glm::dvec3 r = random_unit(rng);
    const glm::dvec3 w = r - glm::dot(r, a) * a;
    const double len = glm::length(w);
    if (len > 1e-3) return w / len;
  }
}

void store(const glm::dvec3& v, float* out) {
  for (int k = 0; k < 3; ++k) out[k] = static_cast<float>(v[k]);
}

// Unit ends psi apart in a random plane, scaled by len_a and len_b; pixel 0 is na, pixel count-1 is nb.
Span make_span(std::mt19937& rng, int count, double psi_deg, double len_a, double len_b) {
  const glm::dvec3 a = random_unit(rng);
  const glm::dvec3 w = random_perpendicular(rng, a);
  const double psi = psi_deg * kPi / 180.0;
  float na[3], nb[3];
  store(a * len_a, na);
  store((std::cos(psi) * a + std::sin(psi) * w) * len_b, nb);
  return span_between(count, na, nb);
}

// A material whose terms sum to at most 1 (no clamp hides an error) and one light plus half vector drawn
// near the span's middle normal, so that both terms and the terminator occur on the span.
ShadingSetup setup_near(std::mt19937& rng, const Span& span, double exponent) {
  ShadingSetup s;
  s.material.ambient = 0.1f;
  s.material.diffuse = exponent < 0.0 ? 0.9f : 0.5f;
  s.material.specular = exponent < 0.0 ? 0.0f : 0.4f;
  s.material.exponent = exponent < 0.0 ? 32.0f : static_cast<float>(exponent);
  const glm::dvec3 n0{span.n0[0], span.n0[1], span.n0[2]}, dn{span.dn[0], span.dn[1], span.dn[2]};
  const glm::dvec3 mid = n0 + 0.5 * double(span.count > 0 ? span.count - 1 : 0) * dn;
  const double len = glm::length(mid);
  const glm::dvec3 centre = len > 0.0 && std::isfinite(len) ? mid / len : glm::dvec3(0, 0, 1);
  s.viewer.kind = ViewerKind::half_vector;
  store(glm::normalize(centre + 1.2 * random_unit(rng)), s.lights[0].direction);
  store(glm::normalize(centre + 0.4 * random_unit(rng)), s.half_vectors[0]);
  return s;
}

// Diffuse-only and specular n = 32, `trials` random orientations each, of the spans `make` draws.
template <class Make>
void add_cases(Family& f, int trials, std::mt19937& rng, Make&& make,
               std::vector<double> exponents = {kDiffuseOnly, 32.0}) {
  for (double n : exponents) {
    for (int t = 0; t < trials; ++t) {
      const Span span = make(rng);
      f.cases.push_back({setup_near(rng, span, n), span});
    }
  }
}

Span scaled(const Span& s, double factor) {
  Span out = s;
  for (int k = 0; k < 3; ++k) {
    out.n0[k] = static_cast<float>(double(s.n0[k]) * factor);
    out.dn[k] = static_cast<float>(double(s.dn[k]) * factor);
  }
  return out;
}

// The random spans of the tolerance families: lengths 1-2048, psi 0-179 deg (half below 45, log-uniform),
// unit or edge-interpolated (shorter than unit) ends.
Span random_span(std::mt19937& rng) {
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  const int count = 1 + int(u01(rng) * 2048);
  const double psi = u01(rng) < 0.5 ? 179.0 * u01(rng) : std::pow(10.0, -2.0 + u01(rng) * std::log10(4500.0));
  const bool unit = u01(rng) < 0.5;
  return make_span(rng, count, psi, unit ? 1.0 : std::cos(u01(rng) * kPi / 6),
                   unit ? 1.0 : std::cos(u01(rng) * kPi / 6));
}

}  // namespace

std::vector<Family> build_families(bool quick) {
  const int trials = quick ? 2 : 16;
  std::mt19937 rng(20240611);
  std::vector<Family> fams;
  fams.reserve(32);  // family() hands out references into it
  auto family = [&](const char* name, const char* behaviour) -> Family& {
    fams.push_back({name, behaviour, false, {}});
    return fams.back();
  };

  add_cases(
      family("psi 0 (identical ends)", "dn = 0: every method shades the constant normal; the arc methods see no arc"),
      trials, rng, [](std::mt19937& r) { return make_span(r, 333, 0.0, 1.0, 1.0); });
  for (double psi : {179.0, 179.9, 179.99}) {
    if (psi == 179.0) {
      family("psi 179-179.99 (nearly antipodal)",
             "angular, bisection: exact fallback when |Na + Nb| < 1e-3 (psi > 179.94 deg); adaptive: exact fallback "
             "(bisects only psi <= 45 deg); exact family: the careful path (recentred on the shortest pixel), float32 "
             "rounding at any conditioning; gouraud: its own formula; lyon: exact there");
    }
    add_cases(fams.back(), trials, rng, [psi](std::mt19937& r) { return make_span(r, 257, psi, 1.0, 1.0); });
  }
  {
    Family& f = family("antipodal (Na + Nb = 0)",
                       "the P = 0 pixel is ambient only (the reference too); angular, bisection, adaptive: exact "
                       "fallback; gouraud interpolates the end intensities");
    add_cases(f, trials, rng, [](std::mt19937& r) {
      float na[3], nb[3];
      store(random_unit(r), na);
      for (int k = 0; k < 3; ++k) nb[k] = -na[k];
      return span_between(129, na, nb);  // dn = -2 na / 128 exactly: P(64) = 0
    });
  }
  for (double psi : {95.0, 120.0, 150.0, 178.0}) {
    if (psi == 95.0) {
      family(
          "psi 95-178 (> 90 deg)",
          "adaptive: exact per pixel (it bisects only psi <= 45 deg); exact family: float32 rounding (the careful path "
          "beyond ~150 deg); angular, bisection follow slerp (docs/MATH.md §3.2 gap against Phong)");
    }
    add_cases(fams.back(), trials, rng, [psi](std::mt19937& r) { return make_span(r, 500, psi, 1.0, 0.95); });
  }
  {
    Family& f = family("zero-length normals",
                       "a zero normal shades ambient only at that pixel; an end of zero length: angular, bisection, "
                       "adaptive fall back to exact (docs/MATH.md §5.1)");
    add_cases(f, trials, rng, [](std::mt19937&) {
      Span s;
      s.count = 40;
      s.n0[2] = 0.0f;
      return s;
    });
    // One end exactly zero in float: n0 = 0, or n0 = N and dn = -N / 64 (power of two: P(64) = 0 exactly).
    // (span_between(count, N, 0) would leave a rounding residual of ~1e-8 at the last pixel, whose
    // direction is noise: an ill-posed input, not a zero normal.)
    add_cases(f, trials, rng, [](std::mt19937& r) {
      const float zero[3] = {0.0f, 0.0f, 0.0f};
      float nb[3];
      store(random_unit(r), nb);
      return span_between(50, zero, nb);
    });
    add_cases(f, trials, rng, [](std::mt19937& r) {
      Span s;
      s.count = 65;
      store(random_unit(r), s.n0);
      for (int k = 0; k < 3; ++k) s.dn[k] = -s.n0[k] / 64.0f;
      return s;
    });
  }
  {
    Family& f =
        family("denormal normals (2^-140, 1e-41)", "each span is rescaled by a power of two: shaded as at unit scale");
    for (double factor : {std::ldexp(1.0, -140), 1e-41}) {
      add_cases(f, trials, rng,
                [factor](std::mt19937& r) { return scaled(make_span(r, 1 + int(r() % 300), 40.0, 0.9, 0.7), factor); });
    }
  }
  {
    Family& f =
        family("huge normals (2^100, 1e30)", "each span is rescaled by a power of two: shaded as at unit scale");
    for (double factor : {std::ldexp(1.0, 100), 1e30}) {
      add_cases(f, trials, rng,
                [factor](std::mt19937& r) { return scaled(make_span(r, 1 + int(r() % 300), 40.0, 0.9, 0.7), factor); });
    }
  }
  const float nan = std::numeric_limits<float>::quiet_NaN(), inf = std::numeric_limits<float>::infinity();
  for (const bool is_nan : {true, false}) {
    Family& f = family(is_nan ? "NaN components" : "Inf components",
                       "ambient only on every pixel (spanshade.h); the reference is ambient only");
    f.ambient_reference = true;
    for (const float bad : is_nan ? std::vector<float>{nan} : std::vector<float>{inf, -inf}) {
      for (int where = 0; where < 6; ++where) {
        add_cases(f, 1, rng, [bad, where](std::mt19937& r) {
          Span s = make_span(r, 37, 30.0, 1.0, 1.0);
          if (where < 3) {
            s.n0[where] = bad;
          } else {
            s.dn[where - 3] = bad;
          }
          return s;
        });
      }
    }
  }
  {
    Family& f = family("overflowing end (n0 + m dn beyond float)",
                       "finite inputs: the span is rescaled by a power of two and shaded as Phong");
    add_cases(f, 1, rng, [](std::mt19937&) {
      Span s;  // n0 + 2 dn = 9e38: overflows float
      s.count = 3;
      s.n0[2] = 3e38f;
      s.dn[2] = 3e38f;
      return s;
    });
    add_cases(f, 1, rng, [](std::mt19937&) {
      Span s;  // every pixel representable, 2 dn = -6e38 is not
      s.count = 3;
      s.n0[0] = 3e38f;
      s.n0[2] = 1e38f;
      s.dn[0] = -3e38f;
      return s;
    });
  }
  {
    Family& f = family("non-unit ends (ratio 1000, 4, edge-interpolated)",
                       "direction as standard Phong; lyon's series assumes |P| near 1 (docs/MATH.md §5.6)");
    add_cases(f, trials, rng, [](std::mt19937& r) { return make_span(r, 700, 30.0, 1e-3, 1.0); });
    add_cases(f, trials, rng, [](std::mt19937& r) { return make_span(r, 300, 20.0, 0.25, 1.0); });
    add_cases(f, trials, rng,
              [](std::mt19937& r) { return make_span(r, 300, 20.0, std::cos(kPi / 6), std::cos(kPi / 12)); });
  }
  {
    Family& f = family("length 0, 1, 2, 3", "count 0 writes nothing; count 1 shades n0");
    for (int count : {0, 1, 2, 3}) {
      add_cases(f, trials, rng, [count](std::mt19937& r) { return make_span(r, count, 20.0, 1.0, 1.0); });
    }
  }
  {
    Family& f = family("length 2^k - 1, 2^k, 2^k + 1", "no special behaviour (SIMD tails and bisection depths)");
    for (int k = 2; k <= (quick ? 10 : 13); ++k) {
      for (int d : {-1, 0, 1}) {
        const int count = (1 << k) + d;
        add_cases(f, quick ? 1 : 2, rng, [count](std::mt19937& r) { return make_span(r, count, 20.0, 1.0, 1.0); });
      }
    }
  }
  {
    Family& f = family("length 8192, 65535", "no special behaviour");
    for (int count : {8192, 65535}) {
      add_cases(f, quick ? 1 : 2, rng, [count](std::mt19937& r) { return make_span(r, count, 20.0, 1.0, 0.97); });
    }
  }
  for (const float tol : {0.0f, 1e-6f, 1e6f}) {
    Family& f = family(tol == 0.0f  ? "tolerance 0"
                       : tol < 1.0f ? "tolerance 1e-6"
                                    : "tolerance 1e6",
                       tol == 0.0f  ? "adaptive shades as exact"
                       : tol < 1.0f ? "adaptive within 1e-6 LSB plus float rounding (as exact)"
                                    : "adaptive: any tier; its error is bounded only by the tolerance");
    add_cases(f, 4 * trials, rng, random_span);
    for (Case& c : f.cases) c.setup.tolerance_lsb = tol;
  }
  for (const double n : {0.0, 1.0, 1000.0, 2.5}) {
    Family& f = family(n == 0.0   ? "exponent 0"
                       : n == 1.0 ? "exponent 1"
                       : n == 2.5 ? "exponent 2.5 (non-integer)"
                                  : "exponent 1000",
                       n == 0.0   ? "specular = ks everywhere (0^0 = 1)"
                       : n == 2.5 ? "general exponent: exp/log kernel"
                                  : "integer exponent: repeated squaring");
    add_cases(f, trials, rng, [](std::mt19937& r) { return make_span(r, 400, 25.0, 1.0, 1.0); }, {n});
  }
  {
    Family& f = family("light parallel to the surface", "N.L = 0 on every pixel: the diffuse term is exactly 0");
    const float na[3] = {0.0f, -0.6f, 0.8f}, nb[3] = {0.0f, 0.7f, 0.7f};  // all normals in the y-z plane
    for (const double n : {kDiffuseOnly, 32.0}) {
      Case c{setup_near(rng, span_between(300, na, nb), n), span_between(300, na, nb)};
      c.setup.lights[0].direction[0] = 1.0f;
      c.setup.lights[0].direction[1] = 0.0f;
      c.setup.lights[0].direction[2] = 0.0f;
      f.cases.push_back(c);
    }
  }
  return fams;
}

}  // namespace spanshade::stability
