#include "sweeps.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

#include <glm/geometric.hpp>
#include <glm/vec3.hpp>

#include "reference.hpp"

namespace spanshade::stability {
namespace {

constexpr double kPi = 3.14159265358979323846;

glm::dvec3 random_unit(std::mt19937& rng) {
  std::normal_distribution<double> g;
  for (;;) {
    const glm::dvec3 v{g(rng), g(rng), g(rng)};
    const double len = glm::length(v);
    if (len > 1e-6) return v / len;
  }
}

// Diffuse-only or specular n = 32 (alternating), light and half vector near the span's middle normal.
ShadingSetup setup_for(std::mt19937& rng, const glm::dvec3& centre, bool specular) {
  ShadingSetup s;
  s.material.ambient = 0.1f;
  s.material.diffuse = specular ? 0.5f : 0.9f;
  s.material.specular = specular ? 0.4f : 0.0f;
  s.material.exponent = 32.0f;
  s.viewer.kind = ViewerKind::half_vector;
  const glm::dvec3 l = glm::normalize(centre + 1.2 * random_unit(rng)),
                   h = glm::normalize(centre + 0.4 * random_unit(rng));
  for (int k = 0; k < 3; ++k) {
    s.lights[0].direction[k] = static_cast<float>(l[k]);
    s.half_vectors[0][k] = static_cast<float>(h[k]);
  }
  return s;
}

// Shades the span with every shading method; bucket(i) picks pixel i's row (or -1: not counted).
template <class Bucket>
void measure(const ShadingSetup& base, const Span& span, Isa isa, std::vector<SweepRow>& rows, Bucket&& bucket) {
  const reference::Lighting lit = reference::lighting_from(base);
  std::vector<double> ref(static_cast<std::size_t>(span.count));
  reference::phong_span(lit, span, ref.data());
  std::vector<float> out;
  for (int mi = 0; mi < kShadingMethodCount; ++mi) {
    ShadingSetup s = base;
    s.method = static_cast<Method>(mi);
    s.isa = isa;
    Shader shader;
    out.assign(static_cast<std::size_t>(span.count), std::numeric_limits<float>::quiet_NaN());
    const bool ok = prepare(s, &shader) == Status::ok && shade_span(shader, span, out.data(), nullptr) == Status::ok;
    for (int i = 0; i < span.count; ++i) {
      const int r = bucket(i);
      if (r < 0) continue;
      SweepCell& c = rows[static_cast<std::size_t>(r)].cells[static_cast<std::size_t>(mi)];
      const float v = out[static_cast<std::size_t>(i)];
      ++c.pixels;
      if (!ok || !(v >= 0.0f && v <= 1.0f)) {
        ++c.bad;
        continue;
      }
      c.max_lsb = std::max(c.max_lsb, 255.0 * std::abs(double(v) - ref[static_cast<std::size_t>(i)]));
    }
  }
}

std::vector<SweepRow> empty_rows(int first, int count) {
  std::vector<SweepRow> rows;
  for (int d = 0; d < count; ++d) rows.push_back({first + d, std::vector<SweepCell>(kShadingMethodCount)});
  return rows;
}

Span span_from(const glm::dvec3& n0, const glm::dvec3& dn, int count) {
  Span s;
  s.count = count;
  for (int k = 0; k < 3; ++k) {
    s.n0[k] = static_cast<float>(n0[k]);
    s.dn[k] = static_cast<float>(dn[k]);
  }
  return s;
}

double kappa_of(const Span& s, int i) {
  const glm::dvec3 n0{s.n0[0], s.n0[1], s.n0[2]}, dn{s.dn[0], s.dn[1], s.dn[2]};
  const double len = glm::length(n0 + double(i) * dn);
  return len > 0.0 ? (glm::length(n0) + double(i) * glm::length(dn)) / len : INFINITY;
}

}  // namespace

std::vector<SweepRow> magnitude_sweep(Isa isa, bool quick) {
  std::mt19937 rng(14141);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  std::vector<SweepRow> rows = empty_rows(kMagnitudeLow, kMagnitudeHigh - kMagnitudeLow + 1);
  const int per_decade = quick ? 2 : 8;
  for (int d = kMagnitudeLow; d <= kMagnitudeHigh; ++d) {
    for (int t = 0; t < per_decade; ++t) {
      const int count = 1 + int(u01(rng) * 300);
      const glm::dvec3 a = random_unit(rng), w = glm::normalize(glm::cross(a, random_unit(rng)));
      const double psi = 60.0 * u01(rng) * kPi / 180.0;
      const glm::dvec3 b = (std::cos(psi) * a + std::sin(psi) * w) * (0.7 + 0.6 * u01(rng));
      // The largest end component, scaled into [10^d, 10^(d+1)) (clamped to the float range at both ends).
      const double largest =
          std::max({std::abs(a.x), std::abs(a.y), std::abs(a.z), std::abs(b.x), std::abs(b.y), std::abs(b.z)});
      double target = std::pow(10.0, d + u01(rng));
      target = std::min(target, 3.0e38);
      const double f = target / largest;
      const glm::dvec3 n0 = a * f, dn = count > 1 ? (b - a) * f / double(count - 1) : glm::dvec3(0.0);
      const Span span = span_from(n0, dn, count);
      const ShadingSetup setup = setup_for(rng, glm::normalize(a + b), t % 2 == 1);
      measure(setup, span, isa, rows, [&](int) { return d - kMagnitudeLow; });
    }
  }
  return rows;
}

std::vector<SweepRow> conditioning_sweep(Isa isa, bool quick) {
  std::mt19937 rng(14142);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  std::vector<SweepRow> rows = empty_rows(0, kKappaDecades);
  const int trials = quick ? 40 : 400;
  for (int t = 0; t < trials; ++t) {
    const glm::dvec3 a = random_unit(rng), w = random_unit(rng);
    const int count = 2 + int(u01(rng) * (t % 3 == 0 ? 300 : 40));
    const double eps = std::pow(10.0, -8.0 * u01(rng));
    glm::dvec3 n0, nm;
    switch (t % 4) {
      case 0:
        n0 = a;
        nm = eps * w;
        break;  // ends near zero
      case 1:
        n0 = a + eps * w;
        nm = -a + eps * random_unit(rng);
        break;  // passes near zero (nearly antipodal)
      case 2:
        n0 = eps * w;
        nm = a;
        break;  // starts near zero
      default:
        n0 = a;
        nm = glm::normalize(a + 2.0 * u01(rng) * random_unit(rng));
        break;  // benign
    }
    const Span span = span_from(n0, (nm - n0) / double(count - 1), count);
    const ShadingSetup setup = setup_for(rng, glm::normalize(n0 + nm + 1e-3 * w), t % 2 == 1);
    measure(setup, span, isa, rows, [&](int i) {
      const double k = kappa_of(span, i);
      if (!std::isfinite(k)) return -1;  // a zero normal: ambient only, not a conditioning question
      return std::min(kKappaDecades - 1, std::max(0, int(std::floor(std::log10(std::max(k, 1.0))))));
    });
  }
  return rows;
}

}  // namespace spanshade::stability
