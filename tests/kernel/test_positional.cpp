// Point and spot lights and a local viewer (spanshade.h, Span::p0/dp): every method that shades them, on
// every ISA, against the float64 reference; exact-ieee across ISAs; shade_spans() == shade_span();
// shade_triangle(); the hostile cases (a light on the surface, behind it, 1/w -> 0 and <= 0, huge and tiny
// positions, a viewer at the surface) for the contracts: finite, [0, 1], nothing written outside [0, count).
// The long adversarial sweep (>= 10^6 spans) is `spanshade accuracy --scene ...`, not ctest.
#include <gtest/gtest.h>

#include <spanshade/spanshade.h>

#include <cmath>
#include <random>
#include <string>
#include <vector>

#include <glm/geometric.hpp>

#include "fp_control.hpp"
#include "reference.hpp"
#include "support.hpp"

namespace spanshade::test {
namespace {

inline constexpr Method kPositionalMethods[] = {Method::exact, Method::exact_ieee, Method::exact_naive,
                                                Method::adaptive, Method::floor};

enum class Scene { point_infinite, point_local, spot_attenuated_local, mixed_local, directional_local };
inline constexpr Scene kScenes[] = {Scene::point_infinite, Scene::point_local, Scene::spot_attenuated_local,
                                    Scene::mixed_local, Scene::directional_local};
const char* scene_name(Scene s) {
  switch (s) {
    case Scene::point_infinite: return "point, infinite viewer";
    case Scene::point_local: return "point, local viewer";
    case Scene::spot_attenuated_local: return "attenuated spot, local viewer";
    case Scene::mixed_local: return "point+point+spot+directional, local viewer";
    case Scene::directional_local: return "directional, local viewer";
  }
  return "?";
}

void put3(float* out, const glm::dvec3& v) {
  out[0] = float(v.x);
  out[1] = float(v.y);
  out[2] = float(v.z);
}

// A span of a surface seen by an eye at the origin looking down -z: a straight piece of surface from Xa to
// Xb, homogeneous positions (X/w, 1/w) with w = -z (the clip w of a perspective camera), perspective-correct
// normals passed as n/w. Its lights sit on the eye's side of the surface (no L = -V, where H is undefined).
struct PositionalCase {
  Span span;
  glm::dvec3 xa, xb;
};
PositionalCase random_positional_span(std::mt19937& rng, int max_count) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  PositionalCase c;
  const int count = u(rng) < 0.4 ? 1 + int(u(rng) * 12) : 1 + int(u(rng) * max_count);
  c.xa = glm::dvec3(2.0 * u(rng) - 1.0, 2.0 * u(rng) - 1.0, -2.0 - 4.0 * u(rng));
  const glm::dvec3 dir = random_unit(rng);
  c.xb = c.xa + (0.01 + 1.5 * u(rng)) * dir;
  if (c.xb.z > -0.5) c.xb.z = -0.5;
  const double wa = -c.xa.z, wb = -c.xb.z;
  const glm::dvec3 towards_eye = glm::normalize(-c.xa);
  const glm::dvec3 na = glm::normalize(towards_eye + 0.8 * random_unit(rng));
  const glm::dvec3 nb = glm::normalize(na + 0.6 * u(rng) * random_unit(rng));
  c.span.count = count;
  const double m = count > 1 ? double(count - 1) : 1.0;
  const double ha[4] = {c.xa.x / wa, c.xa.y / wa, c.xa.z / wa, 1.0 / wa};
  const double hb[4] = {c.xb.x / wb, c.xb.y / wb, c.xb.z / wb, 1.0 / wb};
  for (int k = 0; k < 4; ++k) {
    c.span.p0[k] = float(ha[k]);
    c.span.dp[k] = count > 1 ? float((hb[k] - ha[k]) / m) : 0.0f;
  }
  const glm::dvec3 n0 = na / wa, n1 = nb / wb;
  put3(c.span.n0, n0);
  put3(c.span.dn, count > 1 ? (n1 - n0) / m : glm::dvec3(0.0));
  return c;
}

// A light position near the span, on the eye's side of it, at distance in [near, far] from its midpoint.
glm::dvec3 light_near(std::mt19937& rng, const PositionalCase& c, double near, double far) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const glm::dvec3 mid = 0.5 * (c.xa + c.xb);
  const glm::dvec3 to_eye = glm::normalize(-mid);
  glm::dvec3 d = random_unit(rng);
  if (glm::dot(d, to_eye) < 0.3) d = glm::normalize(d + to_eye);
  return mid + (near + (far - near) * u(rng)) * d;
}

ShadingSetup scene_setup(std::mt19937& rng, Scene scene, const PositionalCase& c, double exponent, Method method,
                         Isa isa) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  ShadingSetup s;
  s.method = method;
  s.isa = isa;
  s.material.ambient = 0.05f;
  s.material.diffuse = 0.5f;
  s.material.specular = exponent > 0.0 ? 0.4f : 0.0f;
  s.material.exponent = exponent > 0.0 ? float(exponent) : 32.0f;
  s.viewer.kind = scene == Scene::point_infinite ? ViewerKind::infinite : ViewerKind::local;
  const auto point = [&](Light& l, double near, double far) {
    l.kind = LightKind::point;
    put3(l.position, light_near(rng, c, near, far));
  };
  switch (scene) {
    case Scene::point_infinite:
    case Scene::point_local:
      s.light_count = 1;
      point(s.lights[0], 0.05, 3.0);
      break;
    case Scene::spot_attenuated_local: {
      s.light_count = 1;
      Light& l = s.lights[0];
      point(l, 0.2, 3.0);
      l.kind = LightKind::spot;
      const glm::dvec3 mid = 0.5 * (c.xa + c.xb);
      put3(l.spot_axis, glm::normalize(mid - to_d(l.position)) + 0.3 * random_unit(rng));
      l.spot_cutoff_deg = float(10.0 + 50.0 * u(rng));
      l.spot_exponent = u(rng) < 0.3 ? 0.0f : (u(rng) < 0.5 ? 2.0f : 10.5f);
      const float att[3] = {1.0f, float(0.5 * u(rng)), float(0.5 * u(rng))};
      for (int k = 0; k < 3; ++k) l.attenuation[k] = att[k];
      break;
    }
    case Scene::mixed_local:
      s.light_count = 4;
      point(s.lights[0], 0.05, 3.0);
      point(s.lights[1], 0.5, 3.0);
      s.lights[1].attenuation[2] = 0.3f;
      point(s.lights[2], 0.5, 3.0);
      s.lights[2].kind = LightKind::spot;
      put3(s.lights[2].spot_axis, 0.5 * (c.xa + c.xb) - to_d(s.lights[2].position));
      s.lights[2].spot_cutoff_deg = 40.0f;
      s.lights[2].spot_exponent = 4.0f;
      s.lights[3].kind = LightKind::directional;
      put3(s.lights[3].direction, glm::normalize(-0.5 * (c.xa + c.xb)) + 0.5 * random_unit(rng));
      for (int l = 0; l < 4; ++l) s.lights[l].intensity = 0.25f;
      break;
    case Scene::directional_local:
      s.light_count = 1;
      put3(s.lights[0].direction, glm::normalize(-0.5 * (c.xa + c.xb)) + 0.7 * random_unit(rng));
      break;
  }
  return s;
}

// Pixels the reference itself cannot pin down in float: within float rounding of a spot cone's edge (a step),
// or where 1/w is within float rounding of 0 (the point at infinity, where "behind the eye" begins).
bool ill_conditioned(const reference::Lighting& lit, const Span& span, int i) {
  const double inv_w = double(span.p0[3]) + i * double(span.dp[3]);
  if (std::abs(inv_w) < 1e-5 * (std::abs(double(span.p0[3])) + std::abs(i * double(span.dp[3])))) return true;
  return reference::spot_edge_distance(lit, span, i) < 1e-4;
}

class PositionalTest : public IsaTest {};

// Every positional method against float64, per scene, material and ISA. Measured worst cases are printed;
// the bounds are float32 rounding (exact, exact-ieee, exact-naive) and the tolerance (adaptive).
TEST_P(PositionalTest, MatchesFloat64Reference) {
  Tally tally;
  for (Scene scene : kScenes) {
    for (double exponent : {0.0, 32.0, 20.5}) {
      std::mt19937 rng(1234 + int(scene) * 17 + int(exponent));
      for (int trial = 0; trial < scaled(300); ++trial) {
        const PositionalCase c = random_positional_span(rng, 300);
        for (Method m : kPositionalMethods) {
          std::mt19937 light_rng(trial * 31 + int(scene));
          const ShadingSetup setup = scene_setup(light_rng, scene, c, exponent, m, isa());
          const Shader shader = must_prepare(setup);
          const std::string label =
              label_of(isa(), m, std::string(scene_name(scene)) + ", n " + std::to_string(exponent));
          const Shaded out = shade_checked(shader, c.span, trial % 16, label);
          ASSERT_TRUE(outputs_sane(out, setup)) << label;
          if (m == Method::floor) continue;  // no bound: the contracts only
          const reference::Lighting lit = reference::lighting_from(setup);
          // float32 rounding: positions and normals are rounded to float on input (the reference sees the same
          // floats), the kernels' products to 2^-24; specular amplifies by up to n. adaptive: its tolerance.
          const double bound = m == Method::adaptive ? setup.tolerance_lsb / 255.0 : 4e-6 + 4e-7 * exponent;
          double worst = 0.0;
          for (int i = 0; i < c.span.count; ++i) {
            if (ill_conditioned(lit, c.span, i)) continue;
            const double want = reference::phong_pixel(lit, c.span, i);
            const double err = std::abs(double(out.intensity[std::size_t(i)]) - want);
            worst = std::max(worst, err);
            ASSERT_LE(err, bound) << label << ", pixel " << i << " of " << c.span.count << ": got "
                                  << out.intensity[std::size_t(i)] << ", float64 " << want << " (trial " << trial
                                  << ")";
          }
          tally.add(std::string(method_name(m)) + ", " + scene_name(scene), worst, bound);
        }
      }
    }
  }
  tally.print(isa());
}

// shade_spans() gives shade_span()'s bits (the setup runs in SIMD lanes for a batch, in one lane for one span).
TEST_P(PositionalTest, BatchEqualsSingleSpans) {
  for (Method m : kPositionalMethods) {
    for (Scene scene : {Scene::point_local, Scene::mixed_local}) {
      std::mt19937 rng(99 + int(m));
      std::vector<PositionalCase> cases;
      for (int k = 0; k < 37; ++k) cases.push_back(random_positional_span(rng, 100));
      std::mt19937 light_rng(5);
      const ShadingSetup setup = scene_setup(light_rng, scene, cases[0], 32.0, m, isa());
      const Shader shader = must_prepare(setup);
      std::vector<std::vector<float>> batch(cases.size()), single(cases.size());
      std::vector<SpanJob> jobs(cases.size());
      for (std::size_t k = 0; k < cases.size(); ++k) {
        batch[k].resize(std::size_t(cases[k].span.count));
        single[k].resize(std::size_t(cases[k].span.count));
        jobs[k] = SpanJob{cases[k].span, batch[k].data(), nullptr};
        ASSERT_EQ(shade_span(shader, cases[k].span, single[k].data(), nullptr), Status::ok);
      }
      ASSERT_EQ(shade_spans(shader, jobs.data(), std::int32_t(jobs.size())), Status::ok);
      for (std::size_t k = 0; k < cases.size(); ++k) {
        for (std::size_t i = 0; i < batch[k].size(); ++i) {
          ASSERT_EQ(batch[k][i], single[k][i])
              << label_of(isa(), m, scene_name(scene)) << ", span " << k << " pixel " << i;
        }
      }
    }
  }
}

// adaptive's cost model (adaptive_by_length.inl): a span too short for the fit to pay (under 24 px) is shaded
// by exact's kernel, with exact's bits through both entries; a long smooth span is fitted on scalar and NEON
// (it differs from exact somewhere) and shaded with exact's kernels on the x86 SIMD ISAs.
TEST_P(PositionalTest, AdaptiveFitsOnlyWhereItPays) {
  const bool fits = isa() == Isa::scalar || isa() == Isa::neon;
  for (Scene scene : {Scene::point_infinite, Scene::point_local}) {
    std::mt19937 rng(314);
    int fitted = 0;
    for (int trial = 0; trial < 40; ++trial) {
      PositionalCase c = random_positional_span(rng, 100);
      std::mt19937 light_rng(trial);
      const ShadingSetup base = scene_setup(light_rng, scene, c, 32.0, Method::exact, isa());
      ShadingSetup adaptive_setup = base;
      adaptive_setup.method = Method::adaptive;
      const Shader exact = must_prepare(base), adaptive = must_prepare(adaptive_setup);
      for (const int count : {1, 2, 5, 12, 23, 400}) {
        // The same piece of surface in count pixels.
        Span sp = c.span;
        const double scale = c.span.count > 1 ? double(c.span.count - 1) / double(count > 1 ? count - 1 : 1) : 0.0;
        for (int k = 0; k < 3; ++k) sp.dn[k] = float(double(c.span.dn[k]) * scale);
        for (int k = 0; k < 4; ++k) sp.dp[k] = float(double(c.span.dp[k]) * scale);
        sp.count = count;
        const std::size_t n = static_cast<std::size_t>(count);
        std::vector<float> want(n), single(n), batch(n);
        ASSERT_EQ(shade_span(exact, sp, want.data(), nullptr), Status::ok);
        ASSERT_EQ(shade_span(adaptive, sp, single.data(), nullptr), Status::ok);
        const SpanJob job{sp, batch.data(), nullptr};
        ASSERT_EQ(shade_spans(adaptive, &job, 1), Status::ok);
        const std::string label =
            label_of(isa(), Method::adaptive, scene_name(scene)) + ", " + std::to_string(count) + " px";
        EXPECT_EQ(single, batch) << label;
        if (count < 24 || !fits) {
          EXPECT_EQ(single, want) << label << ": shaded by exact's kernel";
        } else {
          fitted += single != want;
        }
      }
    }
    if (fits) {
      EXPECT_GT(fitted, 0) << isa_name(isa()) << ", " << scene_name(scene) << ": no 400-px span was fitted";
    }
  }
}

// exact-ieee: the same bits on every ISA (integer exponents and diffuse).
TEST(PositionalCrossIsa, ExactIeeeBitIdentical) {
  for (Scene scene : kScenes) {
    for (double exponent : {0.0, 32.0}) {
      std::mt19937 rng(7 + int(scene));
      for (int trial = 0; trial < scaled(100); ++trial) {
        const PositionalCase c = random_positional_span(rng, 200);
        std::vector<float> first;
        for (Isa isa : kAllIsas) {
          if (!isa_supported(isa)) continue;
          std::mt19937 light_rng(trial);
          ShadingSetup setup = scene_setup(light_rng, scene, c, exponent, Method::exact_ieee, isa);
          // Non-integer exponents (specular or spot) use each ISA's exp and log: 1 ulp apart (spanshade.h).
          for (Light& l : setup.lights) l.spot_exponent = std::floor(l.spot_exponent);
          const Shader shader = must_prepare(setup);
          std::vector<float> out(std::size_t(c.span.count));
          ASSERT_EQ(shade_span(shader, c.span, out.data(), nullptr), Status::ok);
          if (first.empty()) {
            first = out;
            continue;
          }
          for (std::size_t i = 0; i < out.size(); ++i) {
            ASSERT_EQ(out[i], first[i]) << isa_name(isa) << " vs scalar, " << scene_name(scene) << ", pixel " << i;
          }
        }
      }
    }
  }
}

// The hostile cases: contracts for every method, and accuracy where the reference is well conditioned.
TEST_P(PositionalTest, HostileGeometry) {
  std::mt19937 rng(4242);
  for (int trial = 0; trial < scaled(200); ++trial) {
    PositionalCase c = random_positional_span(rng, 64);
    std::mt19937 light_rng(trial);
    ShadingSetup base = scene_setup(light_rng, trial % 2 ? Scene::mixed_local : Scene::spot_attenuated_local, c, 32.0,
                                    Method::exact, isa());
    const int kind = trial % 7;
    std::string what;
    bool accurate = true;  // the reference is well conditioned: exact must match it
    if (kind == 0) {
      // The light on the surface: at pixel j exactly (d = 0 there).
      what = "light on the surface";
      const int j = c.span.count / 2;
      const double w = double(c.span.p0[3]) + j * double(c.span.dp[3]);
      for (int k = 0; k < 3; ++k)
        base.lights[0].position[k] = float((double(c.span.p0[k]) + j * double(c.span.dp[k])) / w);
      accurate = false;
    } else if (kind == 1) {
      what = "light behind the surface";
      const glm::dvec3 mid = 0.5 * (c.xa + c.xb);
      put3(base.lights[0].position, mid + 1.5 * glm::normalize(mid));  // beyond the surface, seen from the eye
      accurate = false;                                                // L near -V: H undefined where they meet
    } else if (kind == 2) {
      what = "1/w crosses zero";
      c.span.dp[3] = c.span.count > 1 ? -2.0f * c.span.p0[3] / float(c.span.count - 1) : 0.0f;
      if (c.span.count == 1) c.span.p0[3] = -c.span.p0[3];
    } else if (kind == 3) {
      what = "1/w -> 0 (far away)";
      for (int k = 0; k < 4; ++k) {
        c.span.p0[k] *= 0x1p-100f;
        c.span.dp[k] *= 0x1p-100f;
      }
    } else if (kind == 4 || kind == 5) {
      // Everything (surface, lights, eye) scaled by 2^+-60: the directions do not change.
      const int e = kind == 4 ? 60 : -60;
      what = "positions scaled by 2^" + std::to_string(e);
      for (int k = 0; k < 3; ++k) {
        c.span.p0[k] = std::ldexp(c.span.p0[k], e);
        c.span.dp[k] = std::ldexp(c.span.dp[k], e);
        base.viewer.position[k] = std::ldexp(base.viewer.position[k], e);
      }
      for (int l = 0; l < base.light_count; ++l) {
        for (int k = 0; k < 3; ++k) base.lights[l].position[k] = std::ldexp(base.lights[l].position[k], e);
        base.lights[l].attenuation[1] = 0.0f;  // d changes with the scale: keep g unchanged
        base.lights[l].attenuation[2] = 0.0f;
      }
    } else {
      what = "viewer at the surface";
      put3(base.viewer.position, c.xa);
      accurate = false;
    }
    const reference::Lighting lit = reference::lighting_from(base);
    for (Method m : kPositionalMethods) {
      ShadingSetup setup = base;
      setup.method = m;
      const Shader shader = must_prepare(setup);
      const std::string label = label_of(isa(), m, what + " (trial " + std::to_string(trial) + ")");
      const Shaded out = shade_checked(shader, c.span, trial % 16, label);
      ASSERT_TRUE(outputs_sane(out, setup)) << label;
      if (!accurate || m == Method::floor) continue;
      const double bound = m == Method::adaptive ? setup.tolerance_lsb / 255.0 : 2e-5;
      for (int i = 0; i < c.span.count; ++i) {
        if (ill_conditioned(lit, c.span, i)) continue;
        const double want = reference::phong_pixel(lit, c.span, i);
        ASSERT_NEAR(out.intensity[std::size_t(i)], want, bound) << label << ", pixel " << i << " of " << c.span.count
                                                                << ", 1/w " << c.span.p0[3] << " + i " << c.span.dp[3];
      }
    }
  }
}

// A span whose light is nearly opposite the viewer (L^.V^ -> -1: the eye looks at the light through the
// surface), N near L^ + V^: the light's direction is delta (log-uniform in [0.003, 0.5] rad) off -V^.
struct OpposedCase {
  PositionalCase c;
  glm::dvec3 light;
};
OpposedCase opposed_case(std::mt19937& rng) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  OpposedCase o{random_positional_span(rng, 48), {}};
  PositionalCase& c = o.c;
  const glm::dvec3 mid = 0.5 * (c.xa + c.xb), away = glm::normalize(mid);
  const double delta = 0.003 * std::pow(0.5 / 0.003, u(rng));
  const glm::dvec3 side = glm::normalize(glm::cross(away, random_unit(rng)));
  o.light = mid + (0.3 + 2.0 * u(rng)) * glm::normalize(away + std::tan(delta) * side);
  // N near H = L^ + V^ (perpendicular to the view ray), the span across the surface.
  const glm::dvec3 h = glm::normalize(glm::normalize(o.light - mid) - away);
  const glm::dvec3 na = glm::normalize(h + 0.05 * random_unit(rng));
  const glm::dvec3 nb = glm::normalize(na + 0.05 * random_unit(rng));
  const double len = 0.002 + 0.05 * u(rng);
  c.xa = mid - 0.5 * len * glm::normalize(glm::cross(na, random_unit(rng)));
  c.xb = 2.0 * mid - c.xa;
  const double wa = -c.xa.z, wb = -c.xb.z, m = c.span.count > 1 ? double(c.span.count - 1) : 1.0;
  for (int k = 0; k < 3; ++k) {
    c.span.p0[k] = float(c.xa[k] / wa);
    c.span.dp[k] = c.span.count > 1 ? float((c.xb[k] / wb - c.xa[k] / wa) / m) : 0.0f;
    c.span.n0[k] = float(na[k] / wa);
    c.span.dn[k] = c.span.count > 1 ? float((nb[k] / wb - na[k] / wa) / m) : 0.0f;
  }
  c.span.p0[3] = float(1.0 / wa);
  c.span.dp[3] = c.span.count > 1 ? float((1.0 / wb - 1.0 / wa) / m) : 0.0f;
  return o;
}

// |L^ + V^| at pixel i of a span seen by an eye at the origin (local viewer), in double.
double half_sum_length(const Span& span, const float* light, int i) {
  const double w = double(span.p0[3]) + i * double(span.dp[3]);
  glm::dvec3 x;
  for (int k = 0; k < 3; ++k) x[k] = (double(span.p0[k]) + i * double(span.dp[k])) / w;
  return glm::length(glm::normalize(to_d(light) - x) + glm::normalize(-x));
}

// Checks every pixel of out with |L^ + V^| >= 1e-3 against float64: within the tolerance for adaptive, else
// within the float32 bound 4e-6 + 4e-7 n, divided by |L^ + V^| below 1 (the conditioning of H itself). Returns
// the number of pixels checked; worst and bound_there get the pixel with the largest err/bound.
long check_opposed(const Shaded& out, const Span& span, const ShadingSetup& setup, const std::string& label,
                   double* worst, double* bound_there) {
  const reference::Lighting lit = reference::lighting_from(setup);
  const double n = setup.material.specular > 0.0f ? double(setup.material.exponent) : 0.0;
  long checked = 0;
  for (int i = 0; i < span.count; ++i) {
    const double half = half_sum_length(span, setup.lights[0].position, i);
    if (half < 1e-3 || ill_conditioned(lit, span, i)) continue;
    const double bound =
        setup.method == Method::adaptive ? setup.tolerance_lsb / 255.0 : 4e-6 + 4e-7 * n / std::min(1.0, half);
    const double want = reference::phong_pixel(lit, span, i);
    const double err = std::abs(double(out.intensity[std::size_t(i)]) - want);
    if (err / bound > *worst / *bound_there) {
      *worst = err;
      *bound_there = bound;
    }
    EXPECT_LE(err, bound) << label << ", pixel " << i << " of " << span.count << ", |L^ + V^| " << half << ": got "
                          << out.intensity[std::size_t(i)] << ", float64 " << want;
    ++checked;
  }
  return checked;
}

// The light nearly opposite the viewer: 2 + 2 L^.V^ cancels there, so |L^ + V^| is taken from the vectors'
// components (exact-naive's H) wherever it is below 1. Once exact's N.H came from 2 + 2 L.V itself: 1.01 LSB at
// |L^ + V^| = 0.0135 (n = 32), and adaptive, shading with exact's kernels, over its tolerance.
TEST_P(PositionalTest, LightOpposedToViewerAccurate) {
  Tally tally;
  std::mt19937 rng(2718);
  long checked = 0;
  for (int trial = 0; trial < scaled(400); ++trial) {
    const OpposedCase o = opposed_case(rng);
    for (const double exponent : {32.0, 512.0}) {
      for (const Method method : kPositionalMethods) {
        if (method == Method::floor) continue;
        std::mt19937 light_rng(trial);
        ShadingSetup setup = scene_setup(light_rng, Scene::point_local, o.c, exponent, method, isa());
        put3(setup.lights[0].position, o.light);
        const Shader shader = must_prepare(setup);
        const std::string label = label_of(isa(), method, "L opposed to V, n " + std::to_string(int(exponent)));
        const Shaded out =
            shade_checked(shader, o.c.span, trial % 16, label + " (trial " + std::to_string(trial) + ")");
        ASSERT_TRUE(outputs_sane(out, setup)) << label;
        double worst = 0.0, bound_there = 1.0;
        checked +=
            check_opposed(out, o.c.span, setup, label + " (trial " + std::to_string(trial) + ")", &worst, &bound_there);
        ASSERT_FALSE(HasFailure()) << label;
        tally.add(std::string(method_name(method)) + ", n " + std::to_string(int(exponent)), worst, bound_there);
      }
    }
  }
  EXPECT_GT(checked, 1000);
  tally.print(isa());
}

// The same at every power-of-two scale of the scene (surface, light and eye together), with and without FTZ/DAZ,
// diffuse-free specular to the largest exponent.
TEST_P(PositionalTest, LightOpposedToViewerEveryScaleAndFtz) {
  std::mt19937 rng(31415);
  long checked = 0;
  for (int trial = 0; trial < scaled(4); ++trial) {
    const OpposedCase o = opposed_case(rng);
    for (const double exponent : {1.0, 32.0, double(kMaxExponent)}) {
      std::mt19937 light_rng(trial);
      ShadingSetup unscaled = scene_setup(light_rng, Scene::point_local, o.c, exponent, Method::exact, isa());
      put3(unscaled.lights[0].position, o.light);
      for (int e = -60; e <= 60; ++e) {
        ShadingSetup base = unscaled;
        Span span = o.c.span;
        for (int k = 0; k < 3; ++k) {
          span.p0[k] = std::ldexp(span.p0[k], e);
          span.dp[k] = std::ldexp(span.dp[k], e);
          base.viewer.position[k] = std::ldexp(base.viewer.position[k], e);
          base.lights[0].position[k] = std::ldexp(base.lights[0].position[k], e);
        }
        for (const Method m : {Method::exact, Method::exact_ieee, Method::adaptive}) {
          ShadingSetup setup = base;
          setup.method = m;
          const Shader shader = must_prepare(setup);
          for (const bool ftz : {false, true}) {
            const std::string label =
                label_of(isa(), m,
                         "L opposed to V, scale 2^" + std::to_string(e) + ", n " + std::to_string(exponent) +
                             (ftz ? ", FTZ/DAZ" : "") + " (trial " + std::to_string(trial) + ")");
            const Shaded out =
                test::with_denormals_flushed(ftz, [&] { return shade_checked(shader, span, trial % 16, label); });
            ASSERT_TRUE(outputs_sane(out, setup)) << label;
            double worst = 0.0, bound_there = 1.0;
            // The reference from the unscaled setup and span: the directions do not change with the scale.
            ShadingSetup reference_setup = unscaled;
            reference_setup.method = m;
            checked += check_opposed(out, o.c.span, reference_setup, label, &worst, &bound_there);
            ASSERT_FALSE(HasFailure()) << label;
          }
        }
      }
    }
  }
  EXPECT_GT(checked, 1000);
}

// Positional exact and adaptive at every power-of-two scale of the scene (surface, light and eye together:
// the directions do not change), with and without FTZ/DAZ, diffuse to the largest exponent, on smooth spans
// and on spans whose normal turns 45 deg (adaptive's classification rejects those early:
// method_positional_adaptive.inl).
TEST_P(PositionalTest, EveryScaleFtzAndExponentWithinContract) {
  std::mt19937 rng(8086);
  long checked = 0;
  for (int trial = 0; trial < scaled(4); ++trial) {
    PositionalCase c = random_positional_span(rng, 64);
    if (trial % 2) {
      // The end normal a unit perpendicular of n0 away: a 45 deg turn across the span.
      const glm::dvec3 n0(c.span.n0[0], c.span.n0[1], c.span.n0[2]);
      const glm::dvec3 side = glm::normalize(glm::cross(n0, glm::dvec3(0.3, 0.8, 0.5))) * glm::length(n0);
      for (int k = 0; k < 3; ++k) c.span.dn[k] = float(side[k] / std::max(1, c.span.count - 1));
    }
    for (const double exponent : {0.0, 1.0, 32.0, double(kMaxExponent)}) {
      std::mt19937 light_rng(trial);
      const ShadingSetup unscaled = scene_setup(light_rng, Scene::point_local, c, exponent, Method::exact, isa());
      for (int e = -60; e <= 60; ++e) {
        ShadingSetup base = unscaled;
        Span span = c.span;
        for (int k = 0; k < 3; ++k) {
          span.p0[k] = std::ldexp(span.p0[k], e);
          span.dp[k] = std::ldexp(span.dp[k], e);
          base.viewer.position[k] = std::ldexp(base.viewer.position[k], e);
        }
        for (int l = 0; l < base.light_count; ++l) {
          for (int k = 0; k < 3; ++k) base.lights[l].position[k] = std::ldexp(base.lights[l].position[k], e);
          base.lights[l].attenuation[1] = 0.0f;  // d changes with the scale: keep the attenuation at 1
          base.lights[l].attenuation[2] = 0.0f;
        }
        const reference::Lighting lit = reference::lighting_from(base);
        for (const Method m : {Method::exact, Method::adaptive}) {
          ShadingSetup setup = base;
          setup.method = m;
          const Shader shader = must_prepare(setup);
          const double bound = m == Method::adaptive ? setup.tolerance_lsb / 255.0 : 4e-6 + 4e-7 * exponent;
          for (const bool ftz : {false, true}) {
            const std::string label = label_of(isa(), m,
                                               "scale 2^" + std::to_string(e) + ", n " + std::to_string(exponent) +
                                                   (ftz ? ", FTZ/DAZ" : "") + " (trial " + std::to_string(trial) + ")");
            const Shaded out =
                test::with_denormals_flushed(ftz, [&] { return shade_checked(shader, span, trial % 16, label); });
            ASSERT_TRUE(outputs_sane(out, setup)) << label;
            for (int i = 0; i < span.count; ++i) {
              if (ill_conditioned(lit, span, i)) continue;
              const double want = reference::phong_pixel(lit, span, i);
              ASSERT_NEAR(out.intensity[std::size_t(i)], want, bound) << label << ", pixel " << i;
              ++checked;
            }
          }
        }
      }
    }
  }
  EXPECT_GT(checked, 0);
}

// shade_triangle() with positions: each span as the Span of the triangle's planes, against float64.
TEST_P(PositionalTest, TrianglesMatchReference) {
  std::mt19937 rng(77);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int trial = 0; trial < scaled(60); ++trial) {
    Triangle tri;
    glm::dvec3 world[3];
    for (int v = 0; v < 3; ++v) {
      world[v] = glm::dvec3(2.0 * u(rng) - 1.0, 2.0 * u(rng) - 1.0, -2.0 - 3.0 * u(rng));
      const double w = -world[v].z;
      tri.x[v] = float(32.0 + 40.0 * world[v].x / w * 2.0 + 20.0 * u(rng));
      tri.y[v] = float(32.0 + 40.0 * world[v].y / w * 2.0 + 20.0 * u(rng));
      const glm::dvec3 n = glm::normalize(glm::normalize(-world[v]) + 0.5 * random_unit(rng));
      for (int k = 0; k < 3; ++k) {
        tri.normal[v][k] = float(n[k] / w);
        tri.position[v][k] = float(world[v][k] / w);
      }
      tri.position[v][3] = float(1.0 / w);
    }
    PositionalCase near_case;
    near_case.xa = world[0];
    near_case.xb = world[1];
    for (Method m : kPositionalMethods) {
      std::mt19937 light_rng(trial);
      const ShadingSetup setup = scene_setup(light_rng, Scene::mixed_local, near_case, 32.0, m, isa());
      const Shader shader = must_prepare(setup);
      const reference::Lighting lit = reference::lighting_from(setup);
      std::vector<TriangleSpan> spans;
      std::vector<std::vector<float>> rows(40);
      for (int r = 0; r < 40; ++r) {
        rows[std::size_t(r)].resize(48);
        spans.push_back(TriangleSpan{30 + r % 5, 20 + r, 17 + r % 23, rows[std::size_t(r)].data(), nullptr});
      }
      ASSERT_EQ(shade_triangle(shader, tri, spans.data(), std::int32_t(spans.size())), Status::ok);
      if (m == Method::floor) continue;
      // The reference span: the triangle's planes in double at the span's pixel centres.
      const double ex1 = double(tri.x[1]) - tri.x[0], ey1 = double(tri.y[1]) - tri.y[0];
      const double ex2 = double(tri.x[2]) - tri.x[0], ey2 = double(tri.y[2]) - tri.y[0];
      const double det = ex1 * ey2 - ex2 * ey1;
      const auto plane = [&](double v0, double v1, double v2, double x, double y) {
        const double gx = ((v1 - v0) * ey2 - (v2 - v0) * ey1) / det, gy = ((v2 - v0) * ex1 - (v1 - v0) * ex2) / det;
        return v0 + (x - tri.x[0]) * gx + (y - tri.y[0]) * gy;
      };
      for (const TriangleSpan& ts : spans) {
        Span ref;
        ref.count = ts.count;
        const double y = ts.y + 0.5, x0 = ts.x + 0.5;
        for (int k = 0; k < 3; ++k) {
          ref.n0[k] = float(plane(tri.normal[0][k], tri.normal[1][k], tri.normal[2][k], x0, y));
          ref.dn[k] = float(plane(tri.normal[0][k], tri.normal[1][k], tri.normal[2][k], x0 + 1.0, y) - ref.n0[k]);
        }
        for (int k = 0; k < 4; ++k) {
          ref.p0[k] = float(plane(tri.position[0][k], tri.position[1][k], tri.position[2][k], x0, y));
          ref.dp[k] = float(plane(tri.position[0][k], tri.position[1][k], tri.position[2][k], x0 + 1.0, y) - ref.p0[k]);
        }
        for (int i = 0; i < ts.count; ++i) {
          if (ill_conditioned(lit, ref, i)) continue;
          const double want = reference::phong_pixel(lit, ref, i);
          ASSERT_NEAR(ts.intensity[i], want, m == Method::adaptive ? setup.tolerance_lsb / 255.0 : 2e-5)
              << label_of(isa(), m, "triangle " + std::to_string(trial)) << ", row " << ts.y << " pixel " << i;
        }
      }
    }
  }
}

INSTANTIATE_TEST_SUITE_P(AllIsas, PositionalTest, ::testing::ValuesIn(kAllIsas), IsaParamName());

// prepare(): every positional parameter is validated, with its own status.
TEST(PositionalPrepare, Validation) {
  const auto status_of = [](const ShadingSetup& s) {
    Shader shader;
    return prepare(s, &shader);
  };
  ShadingSetup ok;
  ok.lights[0].kind = LightKind::point;
  ok.lights[0].position[2] = 5.0f;
  ok.viewer.kind = ViewerKind::local;
  EXPECT_EQ(status_of(ok), Status::ok);
  ShadingSetup s = ok;
  s.lights[0].position[1] = NAN;
  EXPECT_EQ(status_of(s), Status::bad_light_position);
  s = ok;
  s.viewer.position[0] = INFINITY;
  EXPECT_EQ(status_of(s), Status::bad_light_position);
  s = ok;
  s.lights[0].attenuation[1] = -1.0f;
  EXPECT_EQ(status_of(s), Status::bad_attenuation);
  s = ok;
  s.lights[0].attenuation[0] = 0.0f;
  EXPECT_EQ(status_of(s), Status::bad_attenuation);  // all zero
  s = ok;
  s.lights[0].attenuation[2] = NAN;
  EXPECT_EQ(status_of(s), Status::bad_attenuation);
  s = ok;
  s.lights[0].kind = LightKind::spot;
  EXPECT_EQ(status_of(s), Status::ok);
  s.lights[0].spot_cutoff_deg = 91.0f;
  EXPECT_EQ(status_of(s), Status::bad_spot);
  s.lights[0].spot_cutoff_deg = 180.0f;
  EXPECT_EQ(status_of(s), Status::ok);
  s.lights[0].spot_cutoff_deg = -1.0f;
  EXPECT_EQ(status_of(s), Status::bad_spot);
  s.lights[0].spot_cutoff_deg = 30.0f;
  s.lights[0].spot_axis[0] = s.lights[0].spot_axis[1] = s.lights[0].spot_axis[2] = 0.0f;
  EXPECT_EQ(status_of(s), Status::bad_spot);
  s.lights[0].spot_axis[2] = -1.0f;
  s.lights[0].spot_exponent = kMaxExponent * 2.0f;
  EXPECT_EQ(status_of(s), Status::bad_spot);
  s.lights[0].spot_exponent = NAN;
  EXPECT_EQ(status_of(s), Status::bad_spot);
  s = ok;
  s.lights[0].kind = static_cast<LightKind>(7);
  EXPECT_EQ(status_of(s), Status::unsupported_light);
  s = ok;
  s.viewer.kind = ViewerKind::half_vector;
  EXPECT_EQ(status_of(s), Status::unsupported_viewer);
  for (Method m : {Method::gouraud, Method::lyon, Method::angular, Method::bisection}) {
    s = ok;
    s.method = m;
    EXPECT_EQ(status_of(s), Status::unsupported_method) << method_name(m);
    EXPECT_STRNE(status_message(Status::unsupported_method), "unknown status");
  }
  // A directional scene ignores positions, so these methods still shade it.
  s = ShadingSetup{};
  s.method = Method::lyon;
  s.lights[0].position[0] = NAN;  // not read for a directional light
  EXPECT_EQ(status_of(s), Status::ok);
}

// A directional scene with an infinite viewer never reads Span::p0/dp: garbage positions change no bit.
TEST(PositionalPrepare, DirectionalIgnoresPositions) {
  std::mt19937 rng(3);
  for (Method m : kAllMethods) {
    ShadingSetup setup;
    setup.method = m;
    setup.material.specular = 0.3f;
    const Shader shader = must_prepare(setup);
    for (int t = 0; t < 20; ++t) {
      Span span = random_span(rng, 200).span;
      std::vector<float> a(std::size_t(span.count)), b(std::size_t(span.count));
      ASSERT_EQ(shade_span(shader, span, a.data(), nullptr), Status::ok);
      for (int k = 0; k < 4; ++k) span.p0[k] = span.dp[k] = NAN;
      ASSERT_EQ(shade_span(shader, span, b.data(), nullptr), Status::ok);
      ASSERT_EQ(a, b) << method_name(m);
    }
  }
}

}  // namespace
}  // namespace spanshade::test
