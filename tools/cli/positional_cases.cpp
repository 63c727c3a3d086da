#include "positional_cases.hpp"

#include <cmath>

#include <glm/geometric.hpp>
#include <glm/vec3.hpp>

#include "common.hpp"

namespace spanshade::cli {
namespace {

glm::dvec3 random_unit(std::mt19937& rng) {
  std::normal_distribution<double> g;
  for (;;) {
    const glm::dvec3 v(g(rng), g(rng), g(rng));
    const double len = glm::length(v);
    if (len > 1e-6) return v / len;
  }
}

void put3(float* out, const glm::dvec3& v) {
  for (int k = 0; k < 3; ++k) out[k] = static_cast<float>(v[k]);
}

}  // namespace

const char* family_name(PositionalFamily f) noexcept {
  switch (f) {
    case PositionalFamily::light_close: return "light close to the surface";
    case PositionalFamily::grazing: return "grazing view";
    case PositionalFamily::highlight: return "span through the highlight";
    case PositionalFamily::general: return "general";
  }
  return "?";
}

PositionalCase positional_case(std::mt19937& rng, PositionalFamily family, int max_count) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  PositionalCase c;
  const int count = u(rng) < 0.33 ? 1 + int(u(rng) * 16) : 1 + int(u(rng) * max_count);
  const glm::dvec3 xa(2.0 * u(rng) - 1.0, 2.0 * u(rng) - 1.0, -2.0 - 4.0 * u(rng));
  const glm::dvec3 to_eye = glm::normalize(-xa);
  glm::dvec3 na = glm::normalize(to_eye + 0.9 * random_unit(rng));
  if (family == PositionalFamily::grazing) {
    // N nearly perpendicular to the view ray, tipped a little towards the eye.
    const glm::dvec3 side = glm::normalize(glm::cross(to_eye, random_unit(rng)));
    na = glm::normalize(side + (0.01 + 0.1 * u(rng)) * to_eye);
  }
  // The span runs across the surface (perpendicular to its normal, as a real surface's span does).
  const glm::dvec3 along = glm::normalize(glm::cross(na, random_unit(rng)));
  const double length = 0.005 + 0.5 * u(rng);
  glm::dvec3 xb = xa + length * along;
  if (xb.z > -0.5) xb.z = -0.5;
  const glm::dvec3 nb = glm::normalize(na + 0.5 * u(rng) * random_unit(rng));
  const double wa = -xa.z, wb = -xb.z, m = count > 1 ? double(count - 1) : 1.0;
  const double ha[4] = {xa.x / wa, xa.y / wa, xa.z / wa, 1.0 / wa};
  const double hb[4] = {xb.x / wb, xb.y / wb, xb.z / wb, 1.0 / wb};
  for (int k = 0; k < 4; ++k) {
    c.span.p0[k] = float(ha[k]);
    c.span.dp[k] = count > 1 ? float((hb[k] - ha[k]) / m) : 0.0f;
  }
  c.span.count = count;
  put3(c.span.n0, na / wa);
  put3(c.span.dn, count > 1 ? (nb / wb - na / wa) / m : glm::dvec3(0.0));
  const glm::dvec3 mid = 0.5 * (xa + xb), nmid = glm::normalize(na + nb);
  for (int l = 0; l < 2; ++l) {
    glm::dvec3 pos;
    switch (family) {
      case PositionalFamily::light_close: {
        const glm::dvec3 at = xa + u(rng) * (xb - xa);
        pos = at + length * (0.001 + 0.05 * u(rng)) * glm::normalize(nmid + 0.5 * random_unit(rng));
        break;
      }
      case PositionalFamily::highlight: {
        const glm::dvec3 v = glm::normalize(-mid);
        const glm::dvec3 r = 2.0 * glm::dot(nmid, v) * nmid - v;  // the mirror direction: H = N at the middle
        pos = mid + (0.3 + 2.0 * u(rng)) * glm::normalize(r + 0.05 * random_unit(rng));
        break;
      }
      default: {
        glm::dvec3 d = random_unit(rng);
        if (glm::dot(d, nmid) < 0.2) d = glm::normalize(d + nmid);
        pos = mid + (0.5 + 2.5 * u(rng)) * d;
      }
    }
    put3(c.light[l], pos);
  }
  return c;
}

ShadingSetup positional_setup(const PositionalCase& c, int lights, bool specular, Method method, Isa isa,
                              float tolerance_lsb) {
  ShadingSetup s = material_setup(specular);
  s.light_count = lights;
  for (int l = 0; l < lights; ++l) {
    s.lights[l].kind = LightKind::point;
    for (int k = 0; k < 3; ++k) s.lights[l].position[k] = c.light[l][k];
    s.lights[l].intensity = 1.0f / float(lights);
  }
  s.viewer.kind = ViewerKind::local;
  s.method = method;
  s.isa = isa;
  s.tolerance_lsb = tolerance_lsb;
  return s;
}

}  // namespace spanshade::cli
