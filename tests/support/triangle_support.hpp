// Helpers of the shade_triangle() tests: a triangle's normal field in double (the float64 reference of its
// pixels), a pixel-centre scan that cuts the triangle into spans, seeded random triangles, and a guarded run
// of shade_triangle() that checks status and canaries.
#pragma once

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "support.hpp"

namespace spanshade::test {

// The affine normal field of a triangle, in double from its float vertex data (spanshade.h "triangles"):
// N(x, y) = sum_v lambda_v(x, y) n_v with screen-space barycentrics lambda_v.
class Field {
 public:
  explicit Field(const Triangle& t) {
    x0_ = t.x[0];
    y0_ = t.y[0];
    ex1_ = double(t.x[1]) - x0_;
    ey1_ = double(t.y[1]) - y0_;
    ex2_ = double(t.x[2]) - x0_;
    ey2_ = double(t.y[2]) - y0_;
    det_ = ex1_ * ey2_ - ex2_ * ey1_;
    for (int v = 0; v < 3; ++v) n_[v] = to_d(t.normal[v]);
  }
  bool has_area() const { return det_ != 0.0 && std::isfinite(det_); }
  // Barycentric v at (x, y).
  double lambda(int v, double x, double y) const {
    const double X = x - x0_, Y = y - y0_;
    const double l1 = (X * ey2_ - Y * ex2_) / det_, l2 = (Y * ex1_ - X * ey1_) / det_;
    return v == 0 ? 1.0 - l1 - l2 : v == 1 ? l1 : l2;
  }
  // Pixel centres on the edges count as inside (spanshade.h).
  bool inside(double x, double y) const {
    return lambda(0, x, y) >= 0.0 && lambda(1, x, y) >= 0.0 && lambda(2, x, y) >= 0.0;
  }
  glm::dvec3 normal(double x, double y) const {
    return lambda(0, x, y) * n_[0] + lambda(1, x, y) * n_[1] + lambda(2, x, y) * n_[2];
  }
  glm::dvec3 gx() const { return ((n_[1] - n_[0]) * ey2_ - (n_[2] - n_[0]) * ey1_) / det_; }
  glm::dvec3 gy() const { return ((n_[2] - n_[0]) * ex1_ - (n_[1] - n_[0]) * ex2_) / det_; }

 private:
  double x0_ = 0.0, y0_ = 0.0, ex1_ = 0.0, ey1_ = 0.0, ex2_ = 0.0, ey2_ = 0.0, det_ = 0.0;
  glm::dvec3 n_[3];
};

// A span of a triangle without its outputs (those live in a TriangleRun).
struct PixelRun {
  std::int32_t x = 0, y = 0, count = 0;
};

// Float64 standard Phong of the field at the centre of pixel i of the run (zero normal: ambient only).
inline double reference_pixel(const reference::Lighting& lit, const Field& f, const PixelRun& r, int i) {
  const glm::dvec3 n = f.normal(double(r.x) + i + 0.5, double(r.y) + 0.5);
  const double len = glm::length(n);
  return reference::shade_unit(lit, len > 0.0 ? n / len : glm::dvec3(0.0));
}

// The Span shade_span() would take for the run: n0 = N at its first pixel centre, dn = dN/dx (float-rounded).
inline Span equivalent_span(const Field& f, const PixelRun& r) {
  const glm::dvec3 n0 = f.normal(double(r.x) + 0.5, double(r.y) + 0.5), dn = f.gx();
  Span s;
  s.count = r.count;
  for (int c = 0; c < 3; ++c) {
    s.n0[c] = float(n0[c]);
    s.dn[c] = float(dn[c]);
  }
  return s;
}

// Maximal runs of pixel centres inside the triangle, row by row from the top (the rasterizer's order).
inline std::vector<PixelRun> rasterize(const Triangle& t) {
  const Field f(t);
  std::vector<PixelRun> runs;
  if (!f.has_area()) return runs;
  const auto lo = [](const float* v) { return int(std::floor(std::min({v[0], v[1], v[2]}))) - 1; };
  const auto hi = [](const float* v) { return int(std::ceil(std::max({v[0], v[1], v[2]}))) + 1; };
  for (int y = lo(t.y); y <= hi(t.y); ++y) {
    PixelRun run{0, y, 0};
    for (int x = lo(t.x); x <= hi(t.x) + 1; ++x) {
      const bool in = x <= hi(t.x) && f.inside(x + 0.5, y + 0.5);
      if (in && run.count == 0) run.x = x;
      if (in) ++run.count;
      if (!in && run.count > 0) {
        runs.push_back(run);
        run.count = 0;
      }
    }
  }
  return runs;
}

// A unit vector within `angle` (rad) of the unit axis a, uniform in the angle.
inline glm::dvec3 within_cap(std::mt19937& rng, const glm::dvec3& a, double angle) {
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  const double t = angle * u01(rng);
  return std::cos(t) * a + std::sin(t) * random_perpendicular(rng, a);
}

// Random triangles as a mesh gives them: unit vertex normals within a cap of 2..40 deg around `axis`, screen size
// 3..300 px (log-uniform), placed near the origin, around x ~ 5000 or at negative coordinates, of any
// orientation and shape down to slivers (at least one pixel centre inside).
struct TriangleCase {
  Triangle tri;
  glm::dvec3 axis;
  double size = 0.0, cap_deg = 0.0;
  std::string label;
};
inline TriangleCase random_triangle(std::mt19937& rng) {
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  TriangleCase c;
  c.axis = random_unit(rng);
  c.cap_deg = 2.0 + 38.0 * u01(rng);
  c.size = 3.0 * std::pow(100.0, u01(rng));
  const double place = u01(rng);
  const double cx = place < 0.4 ? 400.0 * u01(rng) : place < 0.8 ? 5000.0 + 100.0 * u01(rng) : -3000.0 * u01(rng);
  const double cy = place < 0.4 ? 400.0 * u01(rng) : place < 0.8 ? 3000.0 * u01(rng) : -5000.0 + 100.0 * u01(rng);
  for (;;) {
    for (int v = 0; v < 3; ++v) {
      c.tri.x[v] = float(cx + c.size * (u01(rng) - 0.5));
      c.tri.y[v] = float(cy + c.size * (u01(rng) - 0.5));
      const glm::dvec3 n = within_cap(rng, c.axis, c.cap_deg * M_PI / 180.0);
      for (int k = 0; k < 3; ++k) c.tri.normal[v][k] = float(n[k]);
    }
    const double ax = double(c.tri.x[1]) - c.tri.x[0], ay = double(c.tri.y[1]) - c.tri.y[0];
    const double bx = double(c.tri.x[2]) - c.tri.x[0], by = double(c.tri.y[2]) - c.tri.y[0];
    if (std::fabs(ax * by - bx * ay) > 0.02 * c.size * c.size && !rasterize(c.tri).empty()) break;
  }
  char buf[200];
  std::snprintf(buf, sizeof buf, "triangle (%.6g, %.6g) (%.6g, %.6g) (%.6g, %.6g), size %.3g px, cap %.3g deg",
                double(c.tri.x[0]), double(c.tri.y[0]), double(c.tri.x[1]), double(c.tri.y[1]), double(c.tri.x[2]),
                double(c.tri.y[2]), c.size, c.cap_deg);
  c.label = buf;
  return c;
}

// Lighting near the triangle's normals (support.hpp random_setup, centred on the cap's axis).
inline ShadingSetup triangle_setup(std::mt19937& rng, const glm::dvec3& axis, double exponent, Method m, Isa isa) {
  Span centre;
  centre.count = 1;
  for (int c = 0; c < 3; ++c) centre.n0[c] = float(axis[c]);
  return random_setup(rng, centre, exponent, m, isa);
}

// One guarded shade_triangle() call: every run gets its own canaried outputs (start offsets vary).
class TriangleRun {
 public:
  explicit TriangleRun(const std::vector<PixelRun>& runs) : runs_(runs) {
    out_.reserve(runs.size());
    for (std::size_t k = 0; k < runs.size(); ++k) out_.emplace_back(std::max(runs[k].count, 0), int(k % 16));
    for (std::size_t k = 0; k < runs.size(); ++k) {
      spans_.push_back(TriangleSpan{runs[k].x, runs[k].y, runs[k].count, out_[k].intensity(), out_[k].rgba()});
    }
  }
  Status shade(const Shader& shader, const Triangle& tri) {
    return shade_triangle(shader, tri, spans_.data(), std::int32_t(spans_.size()));
  }
  // Shades, expects ok and intact canaries; returns the outputs of every run.
  std::vector<Shaded> shade_checked(const Shader& shader, const Triangle& tri, const std::string& label) {
    const Status st = shade(shader, tri);
    EXPECT_EQ(st, Status::ok) << label << ": " << status_message(st);
    return collect(label);
  }
  // The outputs of the last shade(), after checking every canary.
  std::vector<Shaded> collect(const std::string& label) const {
    std::vector<Shaded> result(runs_.size());
    for (std::size_t k = 0; k < runs_.size(); ++k) {
      std::string where;
      EXPECT_TRUE(out_[k].intact(&where)) << label << ", span " << k << ": wrote outside the output at " << where;
      const int count = std::max(runs_[k].count, 0);
      result[k].intensity.assign(out_[k].intensity(), out_[k].intensity() + count);
      result[k].rgba.assign(out_[k].rgba(), out_[k].rgba() + count);
    }
    return result;
  }
  bool untouched() const {
    for (const Guarded& g : out_) {
      if (!g.untouched()) return false;
    }
    return true;
  }
  bool touched(std::size_t k) const { return !out_[k].untouched(); }
  const TriangleSpan* spans() const { return spans_.data(); }

 private:
  std::vector<PixelRun> runs_;
  std::vector<Guarded> out_;
  std::vector<TriangleSpan> spans_;
};

inline std::vector<Shaded> shade_runs(const Shader& shader, const Triangle& tri, const std::vector<PixelRun>& runs,
                                      const std::string& label) {
  TriangleRun run(runs);
  return run.shade_checked(shader, tri, label);
}

inline std::string run_label(const PixelRun& r) {
  return "span x " + std::to_string(r.x) + " y " + std::to_string(r.y) + " count " + std::to_string(r.count);
}

}  // namespace spanshade::test
