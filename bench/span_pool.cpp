#include "span_pool.hpp"

#include <cmath>
#include <random>

#include <glm/geometric.hpp>
#include <glm/vec3.hpp>

namespace spanshade::bench {

std::vector<Span> make_span_pool(int length, double psi_deg, int spans, std::uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> unit(-1.0, 1.0), scale(0.75, 1.25);
  const double psi = psi_deg * M_PI / 180.0;
  std::vector<Span> pool;
  pool.reserve(static_cast<std::size_t>(spans));
  while (static_cast<int>(pool.size()) < spans) {
    // Rejection sampling gives a uniform direction; keep those facing the viewer (+z).
    const glm::dvec3 v(unit(rng), unit(rng), unit(rng));
    const double len = glm::length(v);
    if (len < 1e-3 || len > 1.0) continue;
    const glm::dvec3 a = v / len;
    if (a.z < 0.2) continue;
    const glm::dvec3 w(unit(rng), unit(rng), unit(rng));
    const glm::dvec3 axis = glm::cross(a, w);
    if (glm::length(axis) < 1e-3) continue;
    const glm::dvec3 u = glm::normalize(axis);                   // unit, perpendicular to a
    const glm::dvec3 b = std::cos(psi) * a + std::sin(psi) * u;  // a rotated by psi towards u
    const glm::dvec3 na = scale(rng) * a, nb = scale(rng) * b;
    const float fa[3] = {float(na.x), float(na.y), float(na.z)};
    const float fb[3] = {float(nb.x), float(nb.y), float(nb.z)};
    pool.push_back(span_between(length, fa, fb));
  }
  return pool;
}

std::vector<Span> make_unit_end_pool(int min_length, int max_length, double psi_deg, int pixels, std::uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  std::uniform_int_distribution<int> length(min_length, max_length);
  const double half = 0.5 * psi_deg * M_PI / 180.0, cap = std::cos(40.0 * M_PI / 180.0);
  std::vector<Span> pool;
  int total = 0;
  while (total < pixels) {
    const glm::dvec3 v(unit(rng), unit(rng), unit(rng));
    const double len = glm::length(v);
    if (len < 1e-3 || len > 1.0) continue;
    const glm::dvec3 mid = v / len;  // uniform on the sphere; kept inside the cap around +z
    if (mid.z < cap) continue;
    const glm::dvec3 w(unit(rng), unit(rng), unit(rng));
    const glm::dvec3 axis = glm::cross(mid, w);
    if (glm::length(axis) < 1e-3) continue;
    const glm::dvec3 t = glm::normalize(axis);  // unit, perpendicular to the bisector
    const glm::dvec3 a = std::cos(half) * mid - std::sin(half) * t, b = std::cos(half) * mid + std::sin(half) * t;
    Span s;
    s.count = length(rng);
    for (int c = 0; c < 3; ++c) {
      s.n0[c] = static_cast<float>(a[c]);
      s.dn[c] = static_cast<float>((b[c] - a[c]) / s.count);
    }
    pool.push_back(s);
    total += s.count;
  }
  return pool;
}

}  // namespace spanshade::bench
