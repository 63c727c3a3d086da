// shade_triangle() (spanshade.h "triangles"), once per ISA: seeded random triangles (unit vertex normals in caps
// of 2-40 deg, 3-300 px, near the origin and far from it) cut into spans by a pixel-centre scan
// (triangle_support.hpp), every pixel against the float64 reference of the triangle's normal field; the same
// spans through shade_span(); exact-ieee across ISAs; spans that leave the triangle; degenerate and extreme
// inputs; status codes; many spans per call.
#include <cstdio>
#include <map>

#include "bounds.hpp"
#include "triangle_support.hpp"

namespace spanshade::test {
namespace {

constexpr double kExponents[] = {-1.0, 32.0, 7.5};  // -1: diffuse only; 7.5 takes the general-exponent kernel
constexpr float kTolerances[] = {0.25f, 0.5f, 1.0f};
constexpr Method kExactFamily[] = {Method::exact_naive, Method::exact, Method::exact_ieee};

std::string material_name(double n) { return n < 0.0 ? "diffuse" : "n=" + std::to_string(n).substr(0, 4); }

// The exact family's contract in spanshade.h: <= 2e-6 + 1e-7 n absolute on the intensity (n = 0 diffuse).
double exact_contract(double n) { return 2e-6 + 1e-7 * std::max(n, 0.0); }

// The kernel evaluates N and the dot products from planes anchored at the pixel of the triangle's centroid
// (float multiply-adds, triangle_state.cpp / triangle_kernel.inl): about 4 roundings of the terms
// |N_b| + |dx||gx| + |dy||gy| for the span start, inherited by its pixels, and again in |N|^2: 8u of that sum
// over |N| on the dot products.
PixelRun anchor_of(const Triangle& t) {
  const auto pixel = [](const float* v) {
    return static_cast<std::int32_t>(std::floor((double(v[0]) + double(v[1]) + double(v[2])) / 3.0));
  };
  return PixelRun{pixel(t.x), pixel(t.y), 0};
}

double plane_error(const Field& f, const Triangle& t, const PixelRun& r, int i) {
  const PixelRun base = anchor_of(t);
  const glm::dvec3 nb = f.normal(base.x + 0.5, base.y + 0.5), gx = f.gx(), gy = f.gy();
  const double dx = std::fabs(double(r.x) - base.x), dy = std::fabs(double(r.y) - base.y);
  const double sum = glm::length(nb) + (dx + i) * glm::length(gx) + dy * glm::length(gy);
  const double len = glm::length(f.normal(r.x + i + 0.5, r.y + 0.5));
  return len > 0.0 ? 8.0 * kU * sum / len : INFINITY;
}

// A triangle with its spans, its lighting and the float64 reference of every pixel.
struct Scene {
  Triangle tri;
  std::vector<PixelRun> runs;
  ShadingSetup setup;
  reference::Lighting lit;
  Terms terms;
  std::vector<std::vector<double>> ref;
  std::string label;
};

Scene make_scene(const Triangle& tri, std::vector<PixelRun> runs, const ShadingSetup& setup, const std::string& label) {
  Scene s{tri, std::move(runs), setup, reference::lighting_from(setup), {}, {}, label};
  s.terms = terms_of(s.lit);
  const Field f(tri);
  for (const PixelRun& r : s.runs) {
    std::vector<double> row(std::size_t(std::max(r.count, 0)));
    for (int i = 0; i < r.count; ++i) row[std::size_t(i)] = reference_pixel(s.lit, f, r, i);
    s.ref.push_back(std::move(row));
  }
  return s;
}

Shader prepared(const Scene& s, Method m, Isa isa, float tolerance = 0.5f) {
  ShadingSetup setup = s.setup;
  setup.method = m;
  setup.isa = isa;
  setup.tolerance_lsb = tolerance;
  return must_prepare(setup);
}

std::vector<Shaded> shade_scene(const Scene& s, const Shader& shader, const std::string& label) {
  std::vector<Shaded> out = shade_runs(shader, s.tri, s.runs, label);
  for (std::size_t k = 0; k < out.size(); ++k) {
    EXPECT_TRUE(outputs_sane(out[k], s.setup)) << label << ", " << run_label(s.runs[k]);
  }
  return out;
}

// Every pixel of every span against the reference; bound(k, i) for pixel i of span k; first 3 failures shown.
template <class BoundFn>
void check_scene(const std::string& label, const Scene& s, const std::vector<Shaded>& got, BoundFn&& bound,
                 Tally& tally, const std::string& key, const std::vector<bool>* only = nullptr) {
  int failures = 0;
  for (std::size_t k = 0; k < s.runs.size(); ++k) {
    if (only != nullptr && !(*only)[k]) continue;
    double worst_err = 0.0, worst_bound = 1.0, worst_ratio = -1.0;
    for (int i = 0; i < s.runs[k].count; ++i) {
      const double err = std::fabs(double(got[k].intensity[std::size_t(i)]) - s.ref[k][std::size_t(i)]);
      const double b = bound(k, i);
      if (!(err <= b) && failures++ < 3) {
        ADD_FAILURE() << label << ", " << run_label(s.runs[k]) << ", pixel " << i << ": got "
                      << got[k].intensity[std::size_t(i)] << ", reference " << s.ref[k][std::size_t(i)] << ", |diff| "
                      << err << " > bound " << b;
      }
      if (b > 0.0 && err / b > worst_ratio) {
        worst_ratio = err / b;
        worst_err = err;
        worst_bound = b;
      }
    }
    if (s.runs[k].count > 0) tally.add(key, worst_err, worst_bound);
  }
}

// lyon, angular, bisection: the bounds tests/kernel/test_accuracy.cpp uses for a span of the same end normals (the
// equivalent Span), plus the plane rounding.
double span_method_bound(Method m, const Scene& s, const Field& f, std::size_t k, int i) {
  const Span span = equivalent_span(f, s.runs[k]);
  const double planes = plane_error(f, s.tri, s.runs[k], i);
  if (m == Method::lyon) return lyon_bound(s.terms, span, i) + intensity_error(s.terms, planes);
  if (span.count < 2) return intensity_error(s.terms, direct_float_error(Method::exact_naive, s.terms, 1.0) + planes);
  const Arc arc = arc_of(span);
  const int levels = bisection_levels(arc);
  const double own =
      m == Method::bisection ? residual_error(s.terms, 1.0 - std::cos(arc.psi / std::ldexp(1.0, levels + 1))) : 0.0;
  return own + turn_error(s.terms, slerp_phong_gap(arc, double(i) / arc.m)) +
         intensity_error(s.terms, slerp_float_error(m, arc, levels) + planes);
}

// Per-channel rgba distance.
int rgba_distance(std::uint32_t a, std::uint32_t b) {
  int worst = 0;
  for (int c = 0; c < 4; ++c)
    worst = std::max(worst, std::abs(int((a >> (8 * c)) & 0xFFu) - int((b >> (8 * c)) & 0xFFu)));
  return worst;
}

class Triangles : public IsaTest {};

// 1. Every method within its bound against float64 Phong of the triangle's field, on rasterized triangles.
//    gouraud (its bound is for unit span ends; a triangle's spans have interpolated ends) is checked against
//    shade_span() by MatchesShadeSpanOnTheEquivalentSpan.
TEST_P(Triangles, RandomTrianglesWithinEachMethodsBound) {
  std::mt19937 rng(7001);
  Tally tally;
  for (double n : kExponents) {
    for (int t = 0; t < scaled(64); ++t) {
      const TriangleCase tc = random_triangle(rng);
      const Scene s = make_scene(tc.tri, rasterize(tc.tri), triangle_setup(rng, tc.axis, n, Method::exact, isa()),
                                 tc.label + ", " + material_name(n));
      const Field f(s.tri);
      for (Method m : kExactFamily) {
        const std::string label = label_of(isa(), m, s.label);
        check_scene(
            label, s, shade_scene(s, prepared(s, m, isa()), label), [&](std::size_t, int) { return exact_contract(n); },
            tally, std::string(method_name(m)) + " " + material_name(n));
      }
      for (float tol : kTolerances) {
        const std::string label = label_of(isa(), Method::adaptive, s.label + ", tolerance " + std::to_string(tol));
        check_scene(
            label, s, shade_scene(s, prepared(s, Method::adaptive, isa(), tol), label),
            [&](std::size_t, int) { return tol / 255.0 + exact_contract(n); }, tally,
            "adaptive tol " + std::to_string(tol).substr(0, 4) + " " + material_name(n));
      }
      for (Method m : {Method::lyon, Method::angular, Method::bisection}) {
        const std::string label = label_of(isa(), m, s.label);
        check_scene(
            label, s, shade_scene(s, prepared(s, m, isa()), label),
            [&](std::size_t k, int i) { return span_method_bound(m, s, f, k, i); }, tally,
            std::string(method_name(m)) + " " + material_name(n));
      }
    }
  }
  tally.print(isa());
}

// Vertex normals of lengths 0.5-2 (a quarter of the triangles), to exercise "normals of any length".
void scale_normals(std::mt19937& rng, Triangle& tri) {
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  for (auto& n : tri.normal) {
    const float len = float(std::pow(2.0, 2.0 * u01(rng) - 1.0));
    for (float& c : n) c *= len;
  }
}

// Each span of a shade_triangle() call against shade_span() on the Span the header says it shades as.
void compare_with_shade_span(const Scene& s, const Shader& shader, Method m, Isa isa, double* worst) {
  const std::string label = label_of(isa, m, s.label);
  const std::vector<Shaded> got = shade_scene(s, shader, label);
  const Field f(s.tri);
  const bool tight = m == Method::exact_naive || m == Method::exact || m == Method::exact_ieee;
  int failures = 0;
  for (std::size_t k = 0; k < s.runs.size(); ++k) {
    const Shaded want = shade_checked(shader, equivalent_span(f, s.runs[k]), int(k % 16), label);
    for (std::size_t i = 0; i < want.intensity.size(); ++i) {
      const double diff = std::fabs(double(got[k].intensity[i]) - want.intensity[i]);
      if (tight) *worst = std::max(*worst, diff);
      const bool ok = (!tight || diff <= 1e-5) && rgba_distance(got[k].rgba[i], want.rgba[i]) <= 1;
      if (!ok && failures++ < 3) {
        ADD_FAILURE() << label << ", " << run_label(s.runs[k]) << ", pixel " << i << ": " << got[k].intensity[i]
                      << " vs shade_span " << want.intensity[i] << ", rgba " << std::hex << got[k].rgba[i] << " vs "
                      << want.rgba[i] << std::dec;
      }
    }
  }
}

// 2. shade_triangle() against shade_span() on the equivalent Span: exact family within 1e-5 intensity, every
//    method within 1 LSB of rgba.
TEST_P(Triangles, MatchesShadeSpanOnTheEquivalentSpan) {
  std::mt19937 rng(7002);
  std::map<Method, double> worst;
  for (double n : kExponents) {
    for (int t = 0; t < scaled(16); ++t) {
      TriangleCase tc = random_triangle(rng);
      if (t % 4 == 3) scale_normals(rng, tc.tri);
      const Scene s = make_scene(tc.tri, rasterize(tc.tri), triangle_setup(rng, tc.axis, n, Method::exact, isa()),
                                 tc.label + ", " + material_name(n));
      for (Method m : kAllMethods) compare_with_shade_span(s, prepared(s, m, isa()), m, isa(), &worst[m]);
    }
  }
  for (Method m : kExactFamily) {
    std::printf("[ measured ] %-7s %-12s max |shade_triangle - shade_span| %.3g\n", isa_name(isa()), method_name(m),
                worst[m]);
  }
}

// Spans that reach outside the triangle: every rasterized row extended by 1 to size/2 + 3 px on both sides
// (every third row), and rows above and below the triangle across its bounding box.
std::vector<PixelRun> with_outside_spans(std::mt19937& rng, const TriangleCase& tc) {
  std::vector<PixelRun> runs = rasterize(tc.tri);
  std::uniform_int_distribution<int> ext(1, int(tc.size / 2) + 3);
  for (std::size_t k = 0; k < runs.size(); k += 3) {
    const int left = ext(rng), right = ext(rng);
    runs[k].x -= left;
    runs[k].count += left + right;
  }
  const PixelRun top = runs.front(), bottom = runs.back();
  const int width = int(tc.size) + 2;
  const int x = std::min(top.x, bottom.x) - int(tc.size / 4);
  runs.push_back(PixelRun{x, top.y - ext(rng), width});
  runs.push_back(PixelRun{x, bottom.y + ext(rng), width});
  return runs;
}

// Spans along which the extrapolated field stays where the span contract is stated: ends < 150 deg apart,
// no zero normal.
std::vector<bool> contract_spans(const Scene& s, const Field& f) {
  std::vector<bool> ok;
  for (const PixelRun& r : s.runs) {
    const glm::dvec3 a = f.normal(r.x + 0.5, r.y + 0.5), b = f.normal(r.x + r.count - 0.5, r.y + 0.5);
    const double la = glm::length(a), lb = glm::length(b);
    const double cos_psi = glm::dot(a, b) / (la * lb);
    const Span span = equivalent_span(f, r);
    double kmax = 1.0;
    for (int i = 0; i < r.count; ++i) kmax = std::max(kmax, kappa(span, i));
    ok.push_back(la > 0.0 && lb > 0.0 && cos_psi > std::cos(150.0 * M_PI / 180.0) && std::isfinite(kmax));
  }
  return ok;
}

// 4. Spans outside the triangle go through the span kernels and still meet their method's contract against
//    the reference of the extrapolated field (bounds.hpp with the equivalent Span's condition, plus the plane
//    rounding); the other methods against shade_span() as in 2.
TEST_P(Triangles, SpansOutsideTheTriangleMeetTheirContract) {
  std::mt19937 rng(7004);
  Tally tally;
  int skipped = 0, spans = 0;
  for (double n : kExponents) {
    for (int t = 0; t < scaled(16); ++t) {
      TriangleCase tc = random_triangle(rng);
      if (t % 4 == 3) scale_normals(rng, tc.tri);
      const Scene s =
          make_scene(tc.tri, with_outside_spans(rng, tc), triangle_setup(rng, tc.axis, n, Method::exact, isa()),
                     tc.label + ", " + material_name(n));
      const Field f(s.tri);
      const std::vector<bool> only = contract_spans(s, f);
      for (bool b : only) (b ? spans : skipped) += 1;
      const auto exact_at = [&](Method m, std::size_t k, int i) {
        const Span span = equivalent_span(f, s.runs[k]);
        return intensity_error(s.terms,
                               direct_float_error(m, s.terms, kappa(span, i)) + plane_error(f, s.tri, s.runs[k], i));
      };
      for (Method m : kExactFamily) {
        const std::string label = label_of(isa(), m, s.label + " (outside spans)");
        check_scene(
            label, s, shade_scene(s, prepared(s, m, isa()), label),
            [&](std::size_t k, int i) { return exact_at(m, k, i); }, tally,
            std::string(method_name(m)) + " outside " + material_name(n), &only);
      }
      for (float tol : kTolerances) {
        const std::string label =
            label_of(isa(), Method::adaptive, s.label + " (outside spans), tolerance " + std::to_string(tol));
        check_scene(
            label, s, shade_scene(s, prepared(s, Method::adaptive, isa(), tol), label),
            [&](std::size_t k, int i) { return tol / 255.0 + exact_at(Method::exact, k, i); }, tally,
            "adaptive tol " + std::to_string(tol).substr(0, 4) + " outside " + material_name(n), &only);
      }
      for (Method m : {Method::lyon, Method::angular, Method::bisection}) {
        const std::string label = label_of(isa(), m, s.label + " (outside spans)");
        check_scene(
            label, s, shade_scene(s, prepared(s, m, isa()), label),
            [&](std::size_t k, int i) { return span_method_bound(m, s, f, k, i); }, tally,
            std::string(method_name(m)) + " outside " + material_name(n), &only);
      }
      double unused = 0.0;
      for (Method m : kAllMethods) compare_with_shade_span(s, prepared(s, m, isa()), m, isa(), &unused);
    }
  }
  std::printf("[ measured ] %-7s %d outside spans checked against the reference, %d left out (>= 150 deg)\n",
              isa_name(isa()), spans, skipped);
  EXPECT_GT(spans, 0);
  tally.print(isa());
}

// 3. exact-ieee through shade_triangle() is bit-identical on every ISA (diffuse and integer exponents; the
//    general exponent uses each ISA's exp/log, spanshade.h), inside and outside spans; every method within
//    1 LSB of rgba.
TEST_P(Triangles, ExactIeeeBitIdenticalAcrossIsas) {
  if (isa() == Isa::scalar) GTEST_SKIP() << "scalar is the baseline";
  std::mt19937 rng(7003);
  for (double n : {-1.0, 8.0, 32.0, 7.5}) {
    for (int t = 0; t < scaled(12); ++t) {
      TriangleCase tc = random_triangle(rng);
      if (t % 4 == 3) scale_normals(rng, tc.tri);
      const Scene s =
          make_scene(tc.tri, with_outside_spans(rng, tc), triangle_setup(rng, tc.axis, n, Method::exact, isa()),
                     tc.label + ", " + material_name(n));
      for (Method m : kAllMethods) {
        const std::string label = label_of(isa(), m, s.label);
        const std::vector<Shaded> base = shade_scene(s, prepared(s, m, Isa::scalar), label + " (scalar)");
        const std::vector<Shaded> got = shade_scene(s, prepared(s, m, isa()), label);
        const bool bitwise = m == Method::exact_ieee && std::floor(n) == n;
        int failures = 0;
        for (std::size_t k = 0; k < s.runs.size(); ++k) {
          for (std::size_t i = 0; i < got[k].intensity.size(); ++i) {
            const float a = base[k].intensity[i], b = got[k].intensity[i];
            const bool ok = bitwise ? std::memcmp(&a, &b, sizeof a) == 0 && base[k].rgba[i] == got[k].rgba[i]
                                    : rgba_distance(base[k].rgba[i], got[k].rgba[i]) <= 1;
            if (!ok && failures++ < 3) {
              ADD_FAILURE() << label << ", " << run_label(s.runs[k]) << ", pixel " << i << ": " << b << " vs scalar "
                            << a << ", rgba " << std::hex << got[k].rgba[i] << " vs " << base[k].rgba[i] << std::dec;
            }
          }
        }
      }
    }
  }
}

// Rows y0 .. y0 + rows - 1, each `count` pixels from x0.
std::vector<PixelRun> block(int x0, int y0, int rows, int count) {
  std::vector<PixelRun> runs;
  for (int r = 0; r < rows; ++r) runs.push_back(PixelRun{x0, y0 + r, count});
  return runs;
}

glm::dvec3 unit_of(const float* v) { return glm::normalize(to_d(v)); }

// 5a. Zero screen area (coincident, collinear, two equal vertices): with equal vertex normals every method
//     shades that normal (within exact's contract; adaptive within its tolerance); with different normals the
//     outputs are sane (finite, in [0, 1]) and nothing is written outside the spans.
TEST_P(Triangles, ZeroAreaTrianglesStaySane) {
  std::mt19937 rng(7005);
  const float shapes[][6] = {{10.5f, 20.25f, 10.5f, 20.25f, 10.5f, 20.25f},   // one point
                             {5.0f, 5.0f, 25.0f, 15.0f, 45.0f, 25.0f},        // collinear
                             {5000.5f, 7.5f, 5000.5f, 7.5f, 5030.0f, 40.0f},  // two equal vertices
                             {-300.0f, 8.0f, -200.0f, 8.0f, -250.0f, 8.0f}};  // one horizontal line
  for (const auto& shape : shapes) {
    for (double n : kExponents) {
      for (bool equal : {true, false}) {
        Triangle tri;
        const glm::dvec3 axis = random_unit(rng);
        for (int v = 0; v < 3; ++v) {
          tri.x[v] = shape[2 * v];
          tri.y[v] = shape[2 * v + 1];
          const glm::dvec3 nv = equal ? axis : within_cap(rng, axis, 40.0 * M_PI / 180.0);
          for (int c = 0; c < 3; ++c) tri.normal[v][c] = float(nv[c]);
        }
        const int x0 = int(std::floor(std::min({tri.x[0], tri.x[1], tri.x[2]}))) - 2;
        const int y0 = int(std::floor(std::min({tri.y[0], tri.y[1], tri.y[2]}))) - 1;
        const int width = int(std::max({tri.x[0], tri.x[1], tri.x[2]})) - x0 + 3;
        const int rows = int(std::max({tri.y[0], tri.y[1], tri.y[2]})) - y0 + 2;
        const ShadingSetup setup = triangle_setup(rng, axis, n, Method::exact, isa());
        const reference::Lighting lit = reference::lighting_from(setup);
        const double want = reference::shade_unit(lit, unit_of(tri.normal[0]));
        char buf[160];
        std::snprintf(buf, sizeof buf, "zero-area triangle (%g, %g) (%g, %g) (%g, %g), %s normals, %s",
                      double(shape[0]), double(shape[1]), double(shape[2]), double(shape[3]), double(shape[4]),
                      double(shape[5]), equal ? "equal" : "different", material_name(n).c_str());
        for (Method m : kAllMethods) {
          ShadingSetup s = setup;
          s.method = m;
          const std::string label = label_of(isa(), m, buf);
          const std::vector<PixelRun> runs = block(x0, y0, rows, width);
          const std::vector<Shaded> out = shade_runs(must_prepare(s), tri, runs, label);
          for (std::size_t k = 0; k < out.size(); ++k) {
            ASSERT_TRUE(outputs_sane(out[k], s)) << label << ", " << run_label(runs[k]);
            if (!equal || m == Method::floor) continue;
            const double bound = exact_contract(n) + (m == Method::adaptive ? s.tolerance_lsb / 255.0 : 0.0);
            for (std::size_t i = 0; i < out[k].intensity.size(); ++i) {
              ASSERT_LE(std::fabs(out[k].intensity[i] - want), bound)
                  << label << ", " << run_label(runs[k]) << ", pixel " << i << ": " << out[k].intensity[i]
                  << " for the vertices' normal's " << want;
            }
          }
        }
      }
    }
  }
}

// 5b. Vertex normals that (nearly) cancel: the field passes through zero inside the triangle. Outputs sane,
//     and the exact family within its bound on the spans where the span contract is stated.
TEST_P(Triangles, CancellingVertexNormals) {
  std::mt19937 rng(7006);
  Tally tally;
  for (double n : kExponents) {
    for (int t = 0; t < scaled(12); ++t) {
      TriangleCase tc = random_triangle(rng);
      const glm::dvec3 a = random_unit(rng), b = random_perpendicular(rng, a);
      const double opposite = t % 3 == 0 ? -1.0 : t % 3 == 1 ? -(1.0 + 0x1p-20) : -(1.0 - 1e-3);
      for (int c = 0; c < 3; ++c) {
        tc.tri.normal[0][c] = float(a[c]);
        tc.tri.normal[1][c] = float(opposite * a[c]);
        tc.tri.normal[2][c] = float(b[c]);
      }
      const Scene s = make_scene(tc.tri, with_outside_spans(rng, tc), triangle_setup(rng, b, n, Method::exact, isa()),
                                 tc.label + ", n1 = " + std::to_string(opposite) + " n0, " + material_name(n));
      const Field f(s.tri);
      const std::vector<bool> only = contract_spans(s, f);
      for (Method m : kAllMethods) {
        const std::string label = label_of(isa(), m, s.label);
        const std::vector<Shaded> out = shade_scene(s, prepared(s, m, isa()), label);
        if (m != Method::exact_naive && m != Method::exact && m != Method::exact_ieee) continue;
        check_scene(
            label, s, out,
            [&](std::size_t k, int i) {
              const Span span = equivalent_span(f, s.runs[k]);
              return intensity_error(
                  s.terms, direct_float_error(m, s.terms, kappa(span, i)) + plane_error(f, s.tri, s.runs[k], i));
            },
            tally, std::string(method_name(m)) + " cancelling " + material_name(n), &only);
      }
    }
  }
  tally.print(isa());
}

// 5c. Huge, tiny and denormal normals: the same triangle with its vertex normals scaled by one factor shades
//     within 1 LSB of the unit one (every method) and within the exact contract of its own reference (exact
//     family); one vertex scaled alone (extreme magnitude ratios) shades sanely.
TEST_P(Triangles, ExtremeNormalMagnitudes) {
  std::mt19937 rng(7007);
  const double scales[] = {1e30, 1e-30, 1e-40, 0x1p100, 0x1p-100};
  for (double n : kExponents) {
    for (int t = 0; t < scaled(6); ++t) {
      const TriangleCase tc = random_triangle(rng);
      const ShadingSetup setup = triangle_setup(rng, tc.axis, n, Method::exact, isa());
      const std::vector<PixelRun> runs = rasterize(tc.tri);
      const Scene unit = make_scene(tc.tri, runs, setup, tc.label);
      for (double scale : scales) {
        for (bool all : {true, false}) {
          Triangle tri = tc.tri;
          for (int v = 0; v < (all ? 3 : 1); ++v) {
            for (float& c : tri.normal[v]) c = float(double(c) * scale);
          }
          char buf[64];
          std::snprintf(buf, sizeof buf, ", %s scaled by %g, ", all ? "normals" : "normal 0", scale);
          const Scene s = make_scene(tri, runs, setup, tc.label + buf + material_name(n));
          for (Method m : kAllMethods) {
            const Shader shader = prepared(s, m, isa());
            const std::string label = label_of(isa(), m, s.label);
            const std::vector<Shaded> got = shade_scene(s, shader, label);
            // floor is not normalized: its output depends on the (rescaled) length, no contract to compare.
            if (!all || m == Method::floor) continue;
            const std::vector<Shaded> base = shade_scene(unit, shader, label + " (unit normals)");
            int failures = 0;
            for (std::size_t k = 0; k < runs.size(); ++k) {
              for (std::size_t i = 0; i < got[k].rgba.size(); ++i) {
                const bool exact = m == Method::exact_naive || m == Method::exact || m == Method::exact_ieee;
                const double err = std::fabs(got[k].intensity[i] - s.ref[k][i]);
                const bool ok =
                    rgba_distance(got[k].rgba[i], base[k].rgba[i]) <= 1 && (!exact || err <= exact_contract(n));
                if (!ok && failures++ < 3) {
                  ADD_FAILURE() << label << ", " << run_label(runs[k]) << ", pixel " << i << ": " << got[k].intensity[i]
                                << " (reference " << s.ref[k][i] << "), unit normals " << base[k].intensity[i];
                }
              }
            }
          }
        }
      }
    }
  }
}

// 5d. NaN or infinity in any position or normal component: every pixel shades ambient only (spanshade.h: the
//     triangle goes to the span kernels, and a non-finite Span shades ambient only).
TEST_P(Triangles, NonFiniteInputShadesAmbientOnly) {
  std::mt19937 rng(7008);
  std::uniform_int_distribution<int> pick(0, 2);
  const float bad[] = {NAN, INFINITY, -INFINITY};
  for (int where = 0; where < 3; ++where) {  // x, y, normal
    for (float value : bad) {
      const TriangleCase tc = random_triangle(rng);
      const std::vector<PixelRun> runs = rasterize(tc.tri);
      Triangle tri = tc.tri;
      const int v = pick(rng), c = pick(rng);
      (where == 0 ? tri.x[v] : where == 1 ? tri.y[v] : tri.normal[v][c]) = value;
      const ShadingSetup setup = triangle_setup(rng, tc.axis, 32.0, Method::exact, isa());
      const double ambient = std::clamp(double(setup.material.ambient), 0.0, 1.0);
      const std::string what = std::string(where == 0   ? "x"
                                           : where == 1 ? "y"
                                                        : "normal") +
                               "[" + std::to_string(v) + "]" + (where == 2 ? "[" + std::to_string(c) + "]" : "") +
                               " = " + std::to_string(value);
      for (Method m : kAllMethods) {
        ShadingSetup s = setup;
        s.method = m;
        const std::string label = label_of(isa(), m, tc.label + ", " + what);
        const std::vector<Shaded> out = shade_runs(must_prepare(s), tri, runs, label);
        for (std::size_t k = 0; k < out.size(); ++k) {
          ASSERT_TRUE(outputs_sane(out[k], s)) << label;
          for (std::size_t i = 0; i < out[k].intensity.size(); ++i) {
            ASSERT_LE(std::fabs(out[k].intensity[i] - ambient), 1e-6)
                << label << ", " << run_label(runs[k]) << ", pixel " << i << ": " << out[k].intensity[i]
                << " for ambient " << ambient;
          }
        }
      }
    }
  }
}

// 6. Status codes: n <= 0 does nothing; spans == nullptr with n > 0 is null_argument; a bad count anywhere is
//    bad_count with nothing written for any span (counts are validated first); an unprepared Shader is
//    bad_shader; count-0 spans are skipped (the others shade as without them).
TEST_P(Triangles, StatusCodes) {
  std::mt19937 rng(7009);
  for (Method m : kAllMethods) {
    TriangleCase tc = random_triangle(rng);
    std::vector<PixelRun> runs = rasterize(tc.tri);
    runs.resize(std::min<std::size_t>(runs.size(), 6));
    const Scene s = make_scene(tc.tri, runs, triangle_setup(rng, tc.axis, 32.0, m, isa()), tc.label);
    const Shader shader = prepared(s, m, isa());
    const std::string label = label_of(isa(), m, tc.label);
    {
      TriangleRun run(runs);
      EXPECT_EQ(shade_triangle(shader, tc.tri, run.spans(), 0), Status::ok) << label;
      EXPECT_EQ(shade_triangle(shader, tc.tri, run.spans(), -1), Status::ok) << label;
      EXPECT_EQ(shade_triangle(shader, tc.tri, nullptr, 0), Status::ok) << label;
      EXPECT_TRUE(run.untouched()) << label << ": n <= 0 wrote something";
      EXPECT_EQ(shade_triangle(shader, tc.tri, nullptr, 3), Status::null_argument) << label;
      EXPECT_EQ(shade_triangle(Shader{}, tc.tri, run.spans(), std::int32_t(runs.size())), Status::bad_shader) << label;
      EXPECT_TRUE(run.untouched()) << label << ": an unprepared Shader wrote something";
    }
    const std::pair<std::int32_t, std::size_t> bad[] = {{-1, 0},
                                                        {-1, runs.size() / 2},
                                                        {-1, runs.size() - 1},
                                                        {-(1 << 30), runs.size() / 2},
                                                        {kMaxSpanPixels + 1, runs.size() - 1}};
    for (const auto& [bad_count, at] : bad) {
      std::vector<PixelRun> with_bad = runs;
      with_bad[at].count = bad_count;
      TriangleRun run(with_bad);
      EXPECT_EQ(run.shade(shader, tc.tri), Status::bad_count) << label << ", count " << bad_count << " at span " << at;
      EXPECT_TRUE(run.untouched()) << label << ", count " << bad_count << " at span " << at << ": wrote something";
    }
    // Count-0 spans among the others (one of them at a far-away pixel) change nothing and get nothing written.
    std::vector<PixelRun> with_empty = runs;
    with_empty.insert(with_empty.begin() + 1, PixelRun{runs[0].x, runs[0].y, 0});
    with_empty.insert(with_empty.end() - 1, PixelRun{1 << 28, -(1 << 28), 0});
    TriangleRun run(with_empty);
    const std::vector<Shaded> got = run.shade_checked(shader, tc.tri, label + " (with count-0 spans)");
    const std::vector<Shaded> want = shade_runs(shader, tc.tri, runs, label);
    EXPECT_FALSE(run.touched(1) || run.touched(with_empty.size() - 2)) << label << ": a count-0 span was written";
    std::size_t j = 0;
    for (std::size_t k = 0; k < with_empty.size(); ++k) {
      if (with_empty[k].count == 0) continue;
      EXPECT_EQ(std::memcmp(got[k].intensity.data(), want[j].intensity.data(), got[k].intensity.size() * sizeof(float)),
                0)
          << label << ", " << run_label(with_empty[k]);
      EXPECT_EQ(got[k].rgba, want[j].rgba) << label << ", " << run_label(with_empty[k]);
      ++j;
    }
  }
}

// A triangle of at least `rows` rasterized rows.
TriangleCase tall_triangle(std::mt19937& rng, std::size_t rows) {
  for (;;) {
    TriangleCase tc = random_triangle(rng);
    if (rasterize(tc.tri).size() >= rows) return tc;
  }
}

// Bit-compares span k of `all` with span 0 of `one`; reports the first differing pixel (at most 3 per label).
void expect_same_bits(const std::string& label, const PixelRun& r, const Shaded& all, const Shaded& one,
                      int* failures) {
  const bool same =
      std::memcmp(one.intensity.data(), all.intensity.data(), all.intensity.size() * sizeof(float)) == 0 &&
      one.rgba == all.rgba;
  if (same || (*failures)++ >= 3) return;
  std::size_t i = 0;
  while (i + 1 < all.intensity.size() && std::memcmp(&one.intensity[i], &all.intensity[i], sizeof(float)) == 0) ++i;
  ADD_FAILURE() << label << ", " << run_label(r) << ": alone " << one.intensity[i] << " vs in the batch "
                << all.intensity[i] << " at pixel " << i;
}

// 7. Many spans in one call (more than the span kernels' batch of 16, inside and outside spans mixed): each
//    span equals, bit for bit, a call of the first span and that span only (the planes are anchored at the
//    first span, triangle_kernel.inl, so it is kept), and is within float rounding of a call of it alone.
TEST_P(Triangles, ManySpansEqualSmallerCalls) {
  std::mt19937 rng(7010);
  for (double n : kExponents) {
    const TriangleCase tc = tall_triangle(rng, 40);
    const std::vector<PixelRun> runs = with_outside_spans(rng, tc);
    const Scene s = make_scene(tc.tri, runs, triangle_setup(rng, tc.axis, n, Method::exact, isa()), tc.label);
    for (Method m : kAllMethods) {
      const Shader shader = prepared(s, m, isa());
      const std::string label =
          label_of(isa(), m, s.label + ", " + material_name(n) + ", " + std::to_string(runs.size()) + " spans");
      const std::vector<Shaded> all = shade_runs(shader, s.tri, runs, label);
      const bool exact = m == Method::exact_naive || m == Method::exact || m == Method::exact_ieee;
      int failures = 0;
      for (std::size_t k = 1; k < runs.size(); ++k) {
        const std::vector<Shaded> pair = shade_runs(shader, s.tri, {runs[0], runs[k]}, label);
        expect_same_bits(label + " (with the first span)", runs[k], all[k], pair[1], &failures);
        const std::vector<Shaded> one = shade_runs(shader, s.tri, {runs[k]}, label);
        for (std::size_t i = 0; i < one[0].intensity.size(); ++i) {
          const double diff = std::fabs(double(one[0].intensity[i]) - all[k].intensity[i]);
          if (((exact && diff > 1e-5) || rgba_distance(one[0].rgba[i], all[k].rgba[i]) > 1) && failures++ < 3) {
            ADD_FAILURE() << label << ", " << run_label(runs[k]) << ", pixel " << i << ": alone " << one[0].intensity[i]
                          << " vs in the batch " << all[k].intensity[i];
          }
        }
      }
    }
  }
}

// The stronger form of 7: bit-identical to a call of the span alone. The planes are anchored at the triangle's
// centroid pixel, whatever spans come with it, so no span of a call changes another's bits.
TEST_P(Triangles, ManySpansBitIdenticalToSingleCalls) {
  std::mt19937 rng(7011);
  const TriangleCase tc = tall_triangle(rng, 40);
  const std::vector<PixelRun> runs = with_outside_spans(rng, tc);
  const Scene s = make_scene(tc.tri, runs, triangle_setup(rng, tc.axis, 32.0, Method::exact, isa()), tc.label);
  for (Method m : kAllMethods) {
    const Shader shader = prepared(s, m, isa());
    const std::string label = label_of(isa(), m, s.label);
    const std::vector<Shaded> all = shade_runs(shader, s.tri, runs, label);
    int failures = 0;
    for (std::size_t k = 0; k < runs.size(); ++k) {
      expect_same_bits(label, runs[k], all[k], shade_runs(shader, s.tri, {runs[k]}, label)[0], &failures);
    }
  }
}

// A first span far from the triangle (count 0, so skipped, or one pixel outside it) must not cost the other
// spans their accuracy: exact family within its contract on the rasterized spans (planes anchored at a far first
// span and evaluated back from there in float would lose it; they are anchored at the centroid).
TEST_P(Triangles, FarAwayFirstSpanKeepsTheOthersAccurate) {
  std::mt19937 rng(7012);
  Tally tally;
  for (int t = 0; t < scaled(12); ++t) {
    const TriangleCase tc = random_triangle(rng);
    const std::vector<PixelRun> inside = rasterize(tc.tri);
    const int far = t % 2 == 0 ? 1 << 12 : 1 << 20;
    std::vector<PixelRun> runs = inside;
    runs.insert(runs.begin(), PixelRun{inside[0].x + far, inside[0].y - far, t % 3 == 0 ? 1 : 0});
    const Scene s = make_scene(tc.tri, runs, triangle_setup(rng, tc.axis, 32.0, Method::exact, isa()),
                               tc.label + ", first span " + run_label(runs[0]));
    std::vector<bool> only(runs.size(), true);
    only[0] = false;
    for (Method m : kExactFamily) {
      const std::string label = label_of(isa(), m, s.label);
      check_scene(
          label, s, shade_scene(s, prepared(s, m, isa()), label),
          [&](std::size_t, int) { return exact_contract(32.0); }, tally,
          std::string(method_name(m)) + " far first span", &only);
    }
  }
  tally.print(isa());
}

// adaptive's tier 1 from the planes with a light almost normal to the plane every vertex normal lies in (the
// spans' arcs all lie in it): N.L = R cos(phi - phi0), R ~ 1e-4..5e-3, as small as the rounding of
// 1 - (L.w)^2 allows. At a large kd every pixel within the tolerance plus exact's bound.
TEST_P(Triangles, AdaptiveLightNearlyNormalToTheNormalsPlane) {
  constexpr float kd = 100.0f, tol = 0.5f;
  std::mt19937 rng(18007);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  double worst = 0.0;
  std::string worst_at;
  for (int t = 0; t < scaled(60); ++t) {
    const glm::dvec3 w = random_unit(rng);
    const glm::dvec3 e1 = glm::normalize(glm::cross(w, random_unit(rng))), e2 = glm::cross(w, e1);
    const double sweep = (100.0 + 50.0 * u(rng)) * M_PI / 180.0, shift = 0.3 * (u(rng) - 0.5);
    const double x0 = std::tan(shift - 0.5 * sweep), x1 = std::tan(shift + 0.5 * sweep);
    Triangle tri;
    const float width = static_cast<float>(40 + static_cast<int>(200.0 * u(rng)));
    const float xs[3] = {0.0f, width, 0.3f * width}, ys[3] = {0.0f, 3.0f, 40.0f};
    const double along[3] = {x0, x1, x0 + 0.4 * (x1 - x0)};
    for (int v = 0; v < 3; ++v) {
      tri.x[v] = xs[v];
      tri.y[v] = ys[v];
      for (int c = 0; c < 3; ++c) tri.normal[v][c] = static_cast<float>(e1[c] + along[v] * e2[c]);
    }
    const double r = std::pow(10.0, -4.0 + 1.7 * u(rng)), phi = 2.0 * M_PI * u(rng);
    const glm::dvec3 light = std::sqrt(1.0 - r * r) * w + r * (std::cos(phi) * e1 + std::sin(phi) * e2);
    ShadingSetup setup;
    setup.method = Method::adaptive;
    setup.isa = isa();
    setup.tolerance_lsb = tol;
    setup.material.ambient = 0.3f;
    setup.material.diffuse = kd;
    setup.material.specular = 0.0f;
    for (int c = 0; c < 3; ++c) setup.lights[0].direction[c] = static_cast<float>(light[c]);
    const std::vector<PixelRun> runs = rasterize(tri);
    const std::vector<Shaded> out = shade_runs(must_prepare(setup), tri, runs, label_of(isa(), setup.method));
    const reference::Lighting lit = reference::lighting_from(setup);
    const Field f(tri);
    for (std::size_t k = 0; k < runs.size(); ++k) {
      for (int i = 0; i < runs[k].count; ++i) {
        const double err = std::fabs(out[k].intensity[std::size_t(i)] - reference_pixel(lit, f, runs[k], i));
        if (err > worst) {
          worst = err;
          worst_at = "triangle " + std::to_string(t) + ", " + run_label(runs[k]);
        }
      }
    }
  }
  // exact's float bound (spanshade.h): (Sum kd) 4e-5 + 1e-6.
  EXPECT_LE(worst, tol / 255.0 + kd * 4e-5 + 1e-6)
      << label_of(isa(), Method::adaptive, worst_at) << ": " << worst * 255.0 << " LSB";
}

INSTANTIATE_TEST_SUITE_P(AllIsas, Triangles, ::testing::ValuesIn(kAllIsas), IsaParamName{});

}  // namespace
}  // namespace spanshade::test
