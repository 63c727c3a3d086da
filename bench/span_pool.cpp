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
    const glm::dvec3 u = glm::normalize(axis);              // unit, perpendicular to a
    const glm::dvec3 b = std::cos(psi) * a + std::sin(psi) * u;  // a rotated by psi towards u
    const glm::dvec3 na = scale(rng) * a, nb = scale(rng) * b;
    const float fa[3] = {float(na.x), float(na.y), float(na.z)};
    const float fb[3] = {float(nb.x), float(nb.y), float(nb.z)};
    pool.push_back(span_between(length, fa, fb));
  }
  return pool;
}

}  // namespace spanshade::bench
