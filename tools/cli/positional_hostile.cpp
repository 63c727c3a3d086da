#include "positional_hostile.hpp"

#include <cmath>
#include <random>

#include <glm/geometric.hpp>
#include <glm/vec3.hpp>

#include "positional_cases.hpp"

namespace spanshade::cli {
namespace {

void put3(float* out, const glm::dvec3& v) {
  for (int k = 0; k < 3; ++k) out[k] = static_cast<float>(v[k]);
}

glm::dvec3 position_at(const Span& s, int i) {
  const double w = double(s.p0[3]) + i * double(s.dp[3]);
  return glm::dvec3(double(s.p0[0]) + i * double(s.dp[0]), double(s.p0[1]) + i * double(s.dp[1]),
                    double(s.p0[2]) + i * double(s.dp[2])) /
         w;
}

// The surface point behind the span's middle pixel, in view space (the span runs across a straight piece).
glm::dvec3 middle(const Span& s) { return position_at(s, s.count / 2); }

void scale_positions(HostileCase* c, int e) {
  for (int k = 0; k < 3; ++k) {
    c->span.p0[k] = std::ldexp(c->span.p0[k], e);
    c->span.dp[k] = std::ldexp(c->span.dp[k], e);
    c->setup.viewer.position[k] = std::ldexp(c->setup.viewer.position[k], e);
  }
  for (int l = 0; l < c->setup.light_count; ++l) {
    for (int k = 0; k < 3; ++k) c->setup.lights[l].position[k] = std::ldexp(c->setup.lights[l].position[k], e);
  }
}

}  // namespace

bool skipped_pixel(const Span& span, int i) {
  const double inv_w = double(span.p0[3]) + i * double(span.dp[3]);
  return std::abs(inv_w) < 1e-5 * (std::abs(double(span.p0[3])) + std::abs(i * double(span.dp[3])));
}

double hostile_bound_lsb(Method m, const ShadingSetup& setup) {
  if (m == Method::floor) return -1.0;
  return m == Method::adaptive ? double(setup.tolerance_lsb) : 2e-5 * 255.0;
}

std::vector<HostileFamily> hostile_families(bool quick) {
  struct Kind {
    const char* name;
    const char* behaviour;
    bool bounded;
  };
  const Kind kinds[] = {
      {"light on the surface (d = 0 at a pixel)",
       "that pixel gets nothing from the light (spanshade.h); its neighbours' L is a cancellation of rounded positions",
       false},
      {"light behind the surface", "N.L < 0: no diffuse; L near -V, where H is undefined (N.H counts as 0 at L = -V)",
       false},
      {"1/w crosses zero", "pixels with 1/w <= 0 (behind the eye) shade ambient only; the others as Phong", true},
      {"1/w -> 0 (positions x 2^-100)", "positions far away in homogeneous form: directions unchanged, shaded as Phong",
       true},
      {"positions x 2^60", "surface, lights and eye scaled together: directions unchanged, shaded as Phong", true},
      {"positions x 2^-60", "surface, lights and eye scaled together: directions unchanged, shaded as Phong", true},
      {"viewer at the surface",
       "V is a cancellation of rounded positions at the pixels next to the eye; finite, [0, 1]", false},
  };
  const int per_kind = quick ? 60 : 600;
  std::vector<HostileFamily> out;
  for (int k = 0; k < static_cast<int>(sizeof kinds / sizeof kinds[0]); ++k) {
    HostileFamily f{kinds[k].name, kinds[k].behaviour, kinds[k].bounded, {}};
    std::mt19937 rng(9100 + k);
    for (int t = 0; t < per_kind; ++t) {
      const PositionalCase pc = positional_case(rng, PositionalFamily::general, 64);
      HostileCase c{positional_setup(pc, 1 + t % 2, t % 3 != 0, Method::exact, Isa::best, 0.5f), pc.span};
      switch (k) {
        case 0: {
          const int j = c.span.count / 2;
          put3(c.setup.lights[0].position, position_at(c.span, j));
          break;
        }
        case 1: {
          const glm::dvec3 mid = middle(c.span);
          put3(c.setup.lights[0].position, mid + 1.5 * glm::normalize(mid));  // beyond the surface, seen from the eye
          break;
        }
        case 2:
          if (c.span.count > 1) {
            c.span.dp[3] = -2.0f * c.span.p0[3] / float(c.span.count - 1);
          } else {
            c.span.p0[3] = -c.span.p0[3];
          }
          break;
        case 3:
          for (int i = 0; i < 4; ++i) {
            c.span.p0[i] *= 0x1p-100f;
            c.span.dp[i] *= 0x1p-100f;
          }
          break;
        case 4: scale_positions(&c, 60); break;
        case 5: scale_positions(&c, -60); break;
        default: put3(c.setup.viewer.position, position_at(c.span, 0)); break;
      }
      f.cases.push_back(c);
    }
    out.push_back(std::move(f));
  }
  return out;
}

}  // namespace spanshade::cli
