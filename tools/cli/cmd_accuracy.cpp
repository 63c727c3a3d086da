// spanshade accuracy: each method's max and mean error (LSB) against float64 standard Phong over a sweep
// of span lengths, angles psi between the unit span ends, and exponents, with light directions swept
// densely (in the arc plane, where the worst cases lie, plus a sphere grid). Beside the measured diffuse
// worst cases it prints what docs/MATH.md's formulas predict, computed here from the same psi:
//   gouraud    sin(psi/2)/2                                    (docs/MATH.md §5.5)
//   lyon       1 - sqrt(1-e)(1 + e/2 + 3e^2/8), e = sin^2(psi/2) (docs/MATH.md §5.6, unit ends)
//   slerp gap  2 sin(gap/2), gap = max_t |theta_nlerp - theta_slerp| (docs/MATH.md §3.2) for angular/bisection
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <vector>

#include <glm/geometric.hpp>
#include <glm/vec3.hpp>

#include "common.hpp"
#include "positional_cases.hpp"
#include "reference.hpp"

namespace spanshade::cli {
namespace {

constexpr double kPi = 3.14159265358979323846;

struct Stats {
  double max_lsb = 0.0, sum_lsb = 0.0;
  long long pixels = 0;
  void add(double err_lsb) {
    max_lsb = std::max(max_lsb, err_lsb);
    sum_lsb += err_lsb;
    ++pixels;
  }
  double mean() const { return pixels ? sum_lsb / double(pixels) : 0.0; }
};

// Max angle between nlerp and slerp of unit ends psi apart (docs/MATH.md §3.2), by a dense sweep over t.
double slerp_nlerp_gap(double psi) {
  double gap = 0.0;
  for (int k = 0; k <= 4000; ++k) {
    const double t = k / 4000.0;
    const double theta_n = std::atan2(t * std::sin(psi), 1.0 - t + t * std::cos(psi));
    gap = std::max(gap, std::abs(theta_n - t * psi));
  }
  return gap;
}

double predicted_lsb(Method m, double psi) {
  switch (m) {
    case Method::gouraud: return 255.0 * std::sin(psi / 2) / 2;
    case Method::lyon: {
      const double e = std::pow(std::sin(psi / 2), 2);
      return 255.0 * std::abs(1.0 - std::sqrt(1.0 - e) * (1.0 + e / 2 + 3 * e * e / 8));
    }
    case Method::angular:
    case Method::bisection: return 255.0 * 2 * std::sin(slerp_nlerp_gap(psi) / 2);
    default: return -1.0;
  }
}

// Light directions: a sweep in the arc plane (spanned by e0, e1) plus a coarse sphere grid.
// The two directions perpendicular to the span's mid normal (at psi/2 in the arc plane) are added exactly:
// that is where Gouraud's clamp-before-interpolation error peaks (the terminator).
std::vector<glm::dvec3> light_directions(const glm::dvec3& e0, const glm::dvec3& e1, int arc_steps, double psi) {
  std::vector<glm::dvec3> dirs;
  const glm::dvec3 e2 = glm::cross(e0, e1);
  for (double a : {psi / 2 + kPi / 2, psi / 2 - kPi / 2}) dirs.push_back(std::cos(a) * e0 + std::sin(a) * e1);
  for (int k = 0; k < arc_steps; ++k) {
    const double a = 2 * kPi * k / arc_steps;
    for (double lift : {0.0, 0.3}) dirs.push_back(glm::normalize(std::cos(a) * e0 + std::sin(a) * e1 + lift * e2));
  }
  for (int i = 1; i < 6; ++i) {
    for (int j = 0; j < 12; ++j) {
      const double th = kPi * i / 6, ph = 2 * kPi * j / 12;
      dirs.push_back({std::sin(th) * std::cos(ph), std::sin(th) * std::sin(ph), std::cos(th)});
    }
  }
  return dirs;
}

struct Sweep {
  std::vector<double> psis_deg;
  std::vector<int> lengths;
  std::vector<float> exponents;  // 0 = diffuse only
  int arc_steps;
  int spans_per_case;
};

// Max and mean error of one method at one psi, over lengths, light directions and random orientations.
Stats measure(Method method, Isa isa, float tolerance, double psi, float exponent, double end_ratio, const Sweep& sweep,
              std::mt19937& rng) {
  Stats st;
  std::normal_distribution<double> gauss;
  std::vector<float> out;
  std::vector<double> ref;
  for (int rep = 0; rep < sweep.spans_per_case; ++rep) {
    // A random orthonormal pair (e0, e1): the ends are e0 and cos(psi) e0 + sin(psi) e1.
    glm::dvec3 e0 = glm::normalize(glm::dvec3(gauss(rng), gauss(rng), gauss(rng)));
    glm::dvec3 e1 = glm::dvec3(gauss(rng), gauss(rng), gauss(rng));
    e1 = glm::normalize(e1 - glm::dot(e1, e0) * e0);
    const glm::dvec3 na = e0, nb = (std::cos(psi) * e0 + std::sin(psi) * e1) * end_ratio;
    for (glm::dvec3 L : light_directions(e0, e1, sweep.arc_steps, psi)) {
      ShadingSetup setup = material_setup(exponent > 0.0f);
      setup.material.exponent = exponent > 0.0f ? exponent : 1.0f;
      setup.material.ambient = 0.0f;
      setup.material.diffuse = exponent > 0.0f ? 0.0f : 1.0f;  // isolate one term: docs/MATH.md's units (k = 1)
      setup.material.specular = exponent > 0.0f ? 1.0f : 0.0f;
      setup.method = method;
      setup.isa = isa;
      setup.tolerance_lsb = tolerance;
      for (int k = 0; k < 3; ++k) setup.lights[0].direction[k] = static_cast<float>(L[k]);
      // The half vector is swept like the light: specular worst cases need H anywhere.
      setup.viewer.kind = ViewerKind::half_vector;
      for (int k = 0; k < 3; ++k) setup.half_vectors[0][k] = static_cast<float>(L[k]);
      Shader shader;
      if (prepare(setup, &shader) != Status::ok) continue;
      const reference::Lighting lit = reference::lighting_from(setup);
      for (int count : sweep.lengths) {
        const float fa[3] = {float(na.x), float(na.y), float(na.z)};
        const float fb[3] = {float(nb.x), float(nb.y), float(nb.z)};
        const Span span = span_between(count, fa, fb);
        out.assign(count, 0.0f);
        ref.assign(count, 0.0);
        shade_span(shader, span, out.data(), nullptr);
        reference::phong_span(lit, span, ref.data());
        for (int i = 0; i < count; ++i) st.add(255.0 * std::abs(out[i] - ref[i]));
      }
    }
  }
  return st;
}

// Point lights and a local viewer (docs/MATH.md §11): the adversarial families, every positional method, the
// float64 reference computed once per span. Returns false if adaptive exceeded its tolerance anywhere.
bool run_positional(Isa isa, float tolerance, long long spans_per_family) {
  const Method methods[] = {Method::exact_naive, Method::exact, Method::exact_ieee, Method::adaptive};
  std::printf(
      "\npoint lights, local viewer (positions per pixel, docs/MATH.md §11): %lld spans per family and "
      "material, 1-128 px; max / mean LSB\n",
      spans_per_family);
  bool within = true;
  for (bool specular : {false, true}) {
    for (int lights : {1, 2}) {
      std::printf("\n%s, %d point light%s\n%-28s", specular ? "specular n = 32" : "diffuse", lights,
                  lights == 1 ? "" : "s", "family");
      for (Method m : methods) std::printf(" %18s", method_name(m));
      std::printf("\n");
      for (PositionalFamily family : kPositionalFamilies) {
        std::mt19937 rng(777 + int(family) + (specular ? 100 : 0) + 1000 * lights);
        Stats st[4];
        std::vector<float> out;
        std::vector<double> ref;
        for (long long n = 0; n < spans_per_family; ++n) {
          const PositionalCase c = positional_case(rng, family, 128);
          const reference::Lighting lit =
              reference::lighting_from(positional_setup(c, lights, specular, Method::exact, isa, tolerance));
          ref.resize(std::size_t(c.span.count));
          reference::phong_span(lit, c.span, ref.data());
          out.resize(std::size_t(c.span.count));
          for (int mi = 0; mi < 4; ++mi) {
            Shader shader;
            if (prepare(positional_setup(c, lights, specular, methods[mi], isa, tolerance), &shader) != Status::ok)
              continue;
            shade_span(shader, c.span, out.data(), nullptr);
            for (int i = 0; i < c.span.count; ++i)
              st[mi].add(255.0 * std::abs(double(out[std::size_t(i)]) - ref[std::size_t(i)]));
          }
        }
        std::printf("%-28s", family_name(family));
        for (int mi = 0; mi < 4; ++mi) std::printf(" %9.3g/%-8.2g", st[mi].max_lsb, st[mi].mean());
        std::printf("\n");
        std::fflush(stdout);
        if (st[3].max_lsb > tolerance) within = false;
      }
    }
  }
  std::printf("\nadaptive %s its tolerance of %.3g LSB on every pixel\n", within ? "stayed within" : "EXCEEDED",
              double(tolerance));
  return within;
}

int run(const Args& args) {
  Options opt(args);
  if (opt.has("--help")) {
    std::printf(
        "usage: spanshade accuracy [--isa I] [--quick] [--tolerance T] [--positional-spans N] [--positional-only]\n"
        "  max/mean error (LSB) of every method against float64 standard Phong, unit and non-unit ends,\n"
        "  diffuse and specular n = 8, 32, 128, beside MATH.md's predicted diffuse worst cases; then point\n"
        "  lights with a local viewer on adversarial spans (light close to the surface, grazing views, spans\n"
        "  through the highlight), N spans per family and material (default 250000: 10^6 per method and\n"
        "  material; --quick 2500). Exit status 1 if adaptive exceeds its tolerance.\n");
    return 0;
  }
  if (const std::string bad =
          opt.unknown({"--isa", "--quick", "--tolerance", "--positional-spans", "--positional-only"});
      !bad.empty()) {
    return fail("accuracy", "unknown option " + bad);
  }
  Isa isa = Isa::best;
  std::string error;
  if (auto v = opt.value("--isa"); v && !parse_isa(*v, &isa, &error)) return fail("accuracy", error);
  if (!check_isa(isa, &error)) return fail("accuracy", error);
  float tolerance = 0.5f;
  if (auto v = opt.value("--tolerance"); v && (!parse_float(*v, &tolerance) || !(tolerance >= 0.0f))) {
    return fail("accuracy", "--tolerance must be a number >= 0");
  }
  const bool quick = opt.has("--quick");
  long long positional_spans = quick ? 2500 : 250000;
  if (auto v = opt.value("--positional-spans"); v && !parse_int(*v, 0, 1ll << 40, &positional_spans)) {
    return fail("accuracy", "--positional-spans must be an integer >= 0");
  }
  if (opt.has("--positional-only")) return run_positional(isa, tolerance, positional_spans) ? 0 : 1;
  Sweep sweep;
  sweep.psis_deg = {2, 5, 10, 16, 32, 45, 60, 90};
  sweep.lengths = quick ? std::vector<int>{17, 64} : std::vector<int>{2, 5, 17, 64, 257};
  sweep.exponents = {0.0f, 8.0f, 32.0f, 128.0f};
  sweep.arc_steps = quick ? 90 : 360;
  sweep.spans_per_case = quick ? 1 : 3;

  std::printf("spanshade accuracy: error in LSB (1/255) against float64 standard Phong, normalize(lerp)\n");
  std::printf("isa %s, adaptive tolerance %.3g LSB, k = 1 per term, lengths",
              isa_name(isa == Isa::best ? default_isa() : isa), tolerance);
  for (int n : sweep.lengths) std::printf(" %d", n);
  std::printf(" px, %d light/half-vector directions per span\n", 2 * sweep.arc_steps + 62);

  for (double end_ratio : {1.0, 0.94}) {
    for (float n : sweep.exponents) {
      std::printf("\n%s, %s ends (|Nb'| / |Na'| = %.2f): max / mean LSB\n",
                  n > 0.0f ? ("specular n = " + std::to_string(int(n))).c_str() : "diffuse",
                  end_ratio == 1.0 ? "unit" : "non-unit", end_ratio);
      std::printf("%-12s", "method");
      for (double p : sweep.psis_deg) std::printf(" %15.0f", p);
      std::printf("   (psi, deg)\n");
      for (int mi = 0; mi < kShadingMethodCount; ++mi) {
        const auto m = static_cast<Method>(mi);
        std::mt19937 rng(1234 + mi);
        std::printf("%-12s", method_name(m));
        for (double p : sweep.psis_deg) {
          const Stats st = measure(m, isa, tolerance, p * kPi / 180.0, n, end_ratio, sweep, rng);
          std::printf(" %7.3g/%-7.2g", st.max_lsb, st.mean());
        }
        std::printf("\n");
        std::fflush(stdout);
      }
      if (n == 0.0f && end_ratio == 1.0) {
        for (Method m : {Method::gouraud, Method::lyon, Method::angular}) {
          std::printf("%-12s", m == Method::angular ? "MATH slerp" : (std::string("MATH ") + method_name(m)).c_str());
          for (double p : sweep.psis_deg) std::printf(" %7.3g        ", predicted_lsb(m, p * kPi / 180.0));
          std::printf("   (predicted worst case)\n");
        }
      }
    }
  }
  return run_positional(isa, tolerance, positional_spans) ? 0 : 1;
}

const Register reg{{"accuracy", "each method's max/mean error against float64 Phong over a sweep", &run}};

}  // namespace
}  // namespace spanshade::cli
