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
  lit.view = view;
  lit.local_viewer = setup.viewer.kind == ViewerKind::local;
  lit.positional = lit.local_viewer;
  lit.eye = to_d(setup.viewer.position);
  for (int l = 0; l < setup.light_count; ++l) {
    const Light& light = setup.lights[l];
    lit.kind[l] = light.kind;
    lit.positional = lit.positional || light.kind != LightKind::directional;
    lit.position[l] = to_d(light.position);
    lit.attenuation[l] = to_d(light.attenuation);
    lit.spot_axis[l] = unit_or_zero(to_d(light.spot_axis));
    const bool cone = light.kind == LightKind::spot && light.spot_cutoff_deg <= 90.0f;
    lit.spot_cos[l] = cone ? std::cos(double(light.spot_cutoff_deg) * M_PI / 180.0) : -2.0;
    lit.spot_exponent[l] = light.spot_exponent;
    lit.l[l] = unit_or_zero(to_d(setup.lights[l].direction));
    lit.h[l] = setup.viewer.kind == ViewerKind::half_vector ? unit_or_zero(to_d(setup.half_vectors[l]))
                                                            : unit_or_zero(lit.l[l] + view);
    lit.kd[l] = double{setup.material.diffuse} * setup.lights[l].intensity;
    lit.ks[l] = double{setup.material.specular} * setup.lights[l].intensity;
  }
  return lit;
}

Lighting channel_lighting(const ShadingSetup& setup, int c) {
  Lighting lit = lighting_from(setup);
  const Material& m = setup.material;
  const bool ambient_is_diffuse =
      m.ambient_colour[0] < 0.0f && m.ambient_colour[1] < 0.0f && m.ambient_colour[2] < 0.0f;
  lit.ambient *= ambient_is_diffuse ? m.colour[c] : m.ambient_colour[c];
  for (int l = 0; l < setup.light_count; ++l) {
    lit.kd[l] *= double(m.colour[c]) * setup.lights[l].colour[c];
    lit.ks[l] *= double(m.specular_colour[c]) * setup.lights[l].colour[c];
  }
  lit.colour = glm::dvec3(1.0);
  return lit;
}

double shade_unit(const Lighting& lit, const glm::dvec3& n) {
  return std::clamp(shade_unit_unclamped(lit, n), 0.0, 1.0);
}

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

namespace {

// What a positional pixel sees: its unit normal, unit V, and per light unit L and the factor g.
struct PositionalPixel {
  bool ambient_only = false;
  glm::dvec3 n{0.0}, v{0.0}, l[kMaxLights];
  double g[kMaxLights] = {}, minus_ls[kMaxLights] = {};
};

bool finite4(const float* v) {
  return std::isfinite(v[0]) && std::isfinite(v[1]) && std::isfinite(v[2]) && std::isfinite(v[3]);
}

PositionalPixel positional_at(const Lighting& lit, const double h[4], const glm::dvec3& n);

PositionalPixel positional_pixel(const Lighting& lit, const Span& span, int i, const glm::dvec3& n) {
  if (!finite4(span.p0) || !finite4(span.dp)) {
    PositionalPixel px;
    px.n = n;
    px.ambient_only = true;
    return px;
  }
  double h[4];
  for (int c = 0; c < 4; ++c) h[c] = double(span.p0[c]) + double(i) * double(span.dp[c]);
  return positional_at(lit, h, n);
}

// The pixel at homogeneous position h = (X/w, Y/w, Z/w, 1/w).
PositionalPixel positional_at(const Lighting& lit, const double h[4], const glm::dvec3& n) {
  PositionalPixel px;
  px.n = n;
  if (!(std::isfinite(h[0]) && std::isfinite(h[1]) && std::isfinite(h[2]) && std::isfinite(h[3]))) {
    px.ambient_only = true;
    return px;
  }
  const double inv_w = h[3];
  if (!(inv_w > 0.0)) {
    px.ambient_only = true;
    return px;
  }
  const glm::dvec3 xyz(h[0], h[1], h[2]);
  // pos (1/w) - xyz = (pos - X) / w: the direction of pos - X, and |.| / (1/w) the true distance.
  px.v = lit.local_viewer ? unit_or_zero(lit.eye * inv_w - xyz) : lit.view;
  for (int l = 0; l < lit.light_count; ++l) {
    px.g[l] = 1.0;
    if (lit.kind[l] == LightKind::directional) {
      px.l[l] = lit.l[l];
      continue;
    }
    const glm::dvec3 q = lit.position[l] * inv_w - xyz;
    px.l[l] = unit_or_zero(q);
    const double d = glm::length(q) / inv_w;
    const glm::dvec3& k = lit.attenuation[l];
    px.g[l] = 1.0 / (k.x + d * (k.y + d * k.z));
    px.minus_ls[l] = -glm::dot(px.l[l], lit.spot_axis[l]);
    if (lit.spot_cos[l] > -1.5) {
      const double c = px.minus_ls[l];
      px.g[l] *= c >= lit.spot_cos[l] ? std::pow(std::max(c, 0.0), lit.spot_exponent[l]) : 0.0;
    }
  }
  return px;
}

double shade_positional(const Lighting& lit, const PositionalPixel& px) {
  if (px.ambient_only) return lit.ambient;
  double sum = lit.ambient;
  for (int l = 0; l < lit.light_count; ++l) {
    double term = lit.kd[l] * std::max(glm::dot(px.n, px.l[l]), 0.0);
    if (lit.ks[l] > 0.0) {
      // H = normalize(L + V); at L = -V there is none and N.H counts as 0 (0^0 = 1, as in the kernels).
      const glm::dvec3 hv = unit_or_zero(px.l[l] + px.v);
      term += lit.ks[l] * std::pow(std::clamp(glm::dot(px.n, hv), 0.0, 1.0), lit.exponent);
    }
    sum += px.g[l] * term;
  }
  return sum;  // unclamped: phong_pixel clamps (the intensity), the rgba channels clamp after the colour
}

}  // namespace

double spot_edge_distance(const Lighting& lit, const Span& span, int i) {
  double best = 1.0;
  if (!lit.positional) return best;
  const PositionalPixel px = positional_pixel(lit, span, i, glm::dvec3(0.0));
  if (px.ambient_only) return best;
  for (int l = 0; l < lit.light_count; ++l) {
    if (lit.kind[l] == LightKind::spot && lit.spot_cos[l] > -1.5) {
      best = std::min(best, std::abs(px.minus_ls[l] - lit.spot_cos[l]));
    }
  }
  return best;
}

double phong_pixel(const Lighting& lit, const Span& span, int i) {
  return std::clamp(phong_pixel_unclamped(lit, span, i), 0.0, 1.0);
}

double phong_pixel_unclamped(const Lighting& lit, const Span& span, int i) {
  const glm::dvec3 n0 = to_d(span.n0), dn = to_d(span.dn);
  const glm::dvec3 nm = n0 + double(span.count - 1) * dn;
  // Whole spans of non-finite or zero normals: ambient only in positional scenes (the kernels' ambient state).
  const glm::dvec3 zero(0.0);
  if (!finite(n0) || !finite(dn) || !finite(nm)) return lit.positional ? lit.ambient : shade_unit_unclamped(lit, zero);
  // Scale first so that huge or tiny normals neither overflow nor underflow in double.
  const double big =
      std::max({std::abs(n0.x), std::abs(n0.y), std::abs(n0.z), std::abs(nm.x), std::abs(nm.y), std::abs(nm.z)});
  if (!(big > 0.0)) return lit.positional ? lit.ambient : shade_unit_unclamped(lit, zero);
  const glm::dvec3 p = (n0 + double(i) * dn) / big;
  // The kernels' careful path shades a normal shorter than 2^-90 of the span's largest end component (2^e,
  // e = floor(log2 big)) as zero (spanshade.h, Span).
  if (glm::length(p) * big < std::ldexp(1.0, std::ilogb(big) - 90)) {
    return lit.positional ? lit.ambient : shade_unit_unclamped(lit, zero);
  }
  if (lit.positional) return shade_positional(lit, positional_pixel(lit, span, i, unit_or_zero(p)));
  return shade_unit_unclamped(lit, unit_or_zero(p));
}

double phong_at(const Lighting& lit, const glm::dvec3& n, const double position[4]) {
  const glm::dvec3 unit = finite(n) ? unit_or_zero(n) : glm::dvec3(0.0);
  if (!lit.positional) return shade_unit(lit, unit);
  if (unit == glm::dvec3(0.0)) return std::clamp(lit.ambient, 0.0, 1.0);
  return std::clamp(shade_positional(lit, positional_at(lit, position, unit)), 0.0, 1.0);
}

TrianglePlanes::TrianglePlanes(const Triangle& tri) : x0(tri.x[0]), y0(tri.y[0]) {
  const double ex1 = double(tri.x[1]) - tri.x[0], ey1 = double(tri.y[1]) - tri.y[0];
  const double ex2 = double(tri.x[2]) - tri.x[0], ey2 = double(tri.y[2]) - tri.y[0];
  const double det = ex1 * ey2 - ex2 * ey1;
  // The gradient of the plane through (0, a), (e1, b), (e2, c) relative to vertex 0.
  const auto gradient = [&](double a, double b, double c, double* gx, double* gy) {
    const double d1 = b - a, d2 = c - a;
    *gx = (d1 * ey2 - d2 * ey1) / det;
    *gy = (d2 * ex1 - d1 * ex2) / det;
  };
  for (int c = 0; c < 3; ++c) {
    n0[c] = tri.normal[0][c];
    gradient(tri.normal[0][c], tri.normal[1][c], tri.normal[2][c], &n_dx[c], &n_dy[c]);
  }
  for (int c = 0; c < 4; ++c) {
    p0[c] = tri.position[0][c];
    gradient(tri.position[0][c], tri.position[1][c], tri.position[2][c], &p_dx[c], &p_dy[c]);
  }
}

double TrianglePlanes::phong(const Lighting& lit, double x, double y) const {
  const double dx = x - x0, dy = y - y0;
  const glm::dvec3 n = n0 + dx * n_dx + dy * n_dy;
  double p[4];
  for (int c = 0; c < 4; ++c) p[c] = p0[c] + dx * p_dx[c] + dy * p_dy[c];
  return phong_at(lit, n, p);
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
