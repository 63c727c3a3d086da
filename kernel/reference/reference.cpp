#include "reference.hpp"

#include <algorithm>
#include <cmath>

#include <glm/geometric.hpp>

namespace spanshade::reference {
namespace {

bool finite(const glm::dvec3& v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }

glm::dvec3 to_d(const float* v) { return {v[0], v[1], v[2]}; }

glm::dvec3 unit_or_zero(const glm::dvec3& v) {
  const double len = glm::length(v);
  return len > 0.0 && std::isfinite(len) ? v / len : glm::dvec3(0.0);
}

}  // namespace

Lighting lighting_from(const ShadingSetup& setup) {
  Lighting lit;
  lit.light_count = setup.light_count;
  lit.ambient = setup.material.ambient;
  lit.exponent = setup.material.exponent;
  lit.colour = to_d(setup.material.colour);
  const glm::dvec3 view = unit_or_zero(to_d(setup.viewer.direction));
  for (int l = 0; l < setup.light_count; ++l) {
    lit.l[l] = unit_or_zero(to_d(setup.lights[l].direction));
    lit.h[l] = setup.viewer.kind == ViewerKind::half_vector ? unit_or_zero(to_d(setup.half_vectors[l]))
                                                             : unit_or_zero(lit.l[l] + view);
    lit.kd[l] = double{setup.material.diffuse} * setup.lights[l].intensity;
    lit.ks[l] = double{setup.material.specular} * setup.lights[l].intensity;
  }
  return lit;
}

double shade_unit(const Lighting& lit, const glm::dvec3& n) { return std::clamp(shade_unit_unclamped(lit, n), 0.0, 1.0); }

double shade_unit_unclamped(const Lighting& lit, const glm::dvec3& n) {
  // A zero normal has no direction: ambient only (spanshade.h), even with exponent 0 (0^0 = 1 lights nothing).
  if (n == glm::dvec3(0.0)) return lit.ambient;
  double sum = lit.ambient;
  for (int l = 0; l < lit.light_count; ++l) {
    sum += lit.kd[l] * std::max(glm::dot(n, lit.l[l]), 0.0);
    if (lit.ks[l] > 0.0) sum += lit.ks[l] * std::pow(std::clamp(glm::dot(n, lit.h[l]), 0.0, 1.0), lit.exponent);
  }
  return sum;
}

double phong_pixel(const Lighting& lit, const Span& span, int i) {
  return std::clamp(phong_pixel_unclamped(lit, span, i), 0.0, 1.0);
}

double phong_pixel_unclamped(const Lighting& lit, const Span& span, int i) {
  const glm::dvec3 n0 = to_d(span.n0), dn = to_d(span.dn);
  const glm::dvec3 nm = n0 + double(span.count - 1) * dn;
  if (!finite(n0) || !finite(dn) || !finite(nm)) return shade_unit_unclamped(lit, glm::dvec3(0.0));
  // Scale first so that huge or tiny normals neither overflow nor underflow in double.
  const double big = std::max({std::abs(n0.x), std::abs(n0.y), std::abs(n0.z), std::abs(nm.x), std::abs(nm.y),
                               std::abs(nm.z)});
  if (!(big > 0.0)) return shade_unit_unclamped(lit, glm::dvec3(0.0));
  const glm::dvec3 p = (n0 + double(i) * dn) / big;
  // The kernels' careful path shades a normal shorter than 2^-90 of the span's largest end component (2^e,
  // e = floor(log2 big)) as zero (spanshade.h, Span).
  if (glm::length(p) * big < std::ldexp(1.0, std::ilogb(big) - 90)) return shade_unit_unclamped(lit, glm::dvec3(0.0));
  return shade_unit_unclamped(lit, unit_or_zero(p));
}

void phong_span(const Lighting& lit, const Span& span, double* out) {
  for (int i = 0; i < span.count; ++i) out[i] = phong_pixel(lit, span, i);
}

void slerp_span(const Lighting& lit, const Span& span, double* out) {
  const glm::dvec3 n0 = to_d(span.n0), dn = to_d(span.dn);
  const glm::dvec3 a = unit_or_zero(n0), b = unit_or_zero(n0 + double(span.count - 1) * dn);
  // psi = 2 atan2(|b - a|, |b + a|) (accurate near 0 and 180 deg).
  const double psi = 2.0 * std::atan2(glm::length(b - a), glm::length(b + a));
  const double sin_psi = std::sin(psi);
  for (int i = 0; i < span.count; ++i) {
    const double t = span.count > 1 ? double(i) / double(span.count - 1) : 0.0;
    glm::dvec3 n;
    if (sin_psi < 1e-12) {
      n = unit_or_zero((1.0 - t) * a + t * b);
    } else {
      n = (std::sin((1.0 - t) * psi) * a + std::sin(t * psi) * b) / sin_psi;
    }
    out[i] = shade_unit(lit, n);
  }
}

int to_lsb(double intensity, double colour) {
  return static_cast<int>(std::floor(255.0 * std::clamp(intensity * colour, 0.0, 1.0) + 0.5));
}

}  // namespace spanshade::reference
