// Per-triangle setup of shade_triangle() (see triangle_state.hpp), in double.
//
// adaptive's per-triangle bound. Inside the triangle the interpolated normal is P = sum_v lambda_v n_v with
// lambda_v >= 0, sum 1: a point of the flat triangle spanned by the vertex normals' tips. Its direction is
// exactly standard Phong's; only its length varies, within [rmin, rmax]:
//   rmax = max_v |n_v| (the norm is convex), rmin >= min_v n_v.u for the unit mean direction u (P.u is
//   linear in the barycentrics; for unit normals this is the distance to the flat triangle when the
//   triangle is equilateral on the sphere).
// Spans are accepted as inside when their barycentrics are >= -kInsideSlack (float rounding at the edges), so
// both ends are widened by that slack. With the largest N.L and N.H the triangle reaches (linear in lambda:
// at a vertex), divided by rmin, the value-aware error of a relative length error err is that of
// classify_lanes (method_adaptive.inl); tier 0 is taken for the whole triangle when it fits the budget,
// else each span gets its own tier 1 bound (triangle_fit_batch in triangle_kernel.inl).
#include "triangle_state.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>

namespace spanshade::detail {
namespace {

// A double 3-vector for this setup only (the library itself takes no dependency on GLM).
struct dvec3 {
  double x = 0.0, y = 0.0, z = 0.0;
  dvec3() = default;
  dvec3(double a, double b, double c) : x(a), y(b), z(c) {}
  double operator[](int c) const noexcept { return c == 0 ? x : c == 1 ? y : z; }
};
dvec3 operator+(const dvec3& a, const dvec3& b) noexcept { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
dvec3 operator-(const dvec3& a, const dvec3& b) noexcept { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
dvec3 operator*(double s, const dvec3& a) noexcept { return {s * a.x, s * a.y, s * a.z}; }
dvec3 operator*(const dvec3& a, double s) noexcept { return s * a; }
dvec3 operator/(const dvec3& a, double s) noexcept { return {a.x / s, a.y / s, a.z / s}; }
double dot(const dvec3& a, const dvec3& b) noexcept { return a.x * b.x + a.y * b.y + a.z * b.z; }
double length(const dvec3& a) noexcept { return std::sqrt(dot(a, a)); }
dvec3 cross(const dvec3& a, const dvec3& b) noexcept {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}

// The float's value in double, decided on its bits: under the caller's DAZ a float-to-double conversion reads
// a denormal as 0, and a triangle whose vertex normals are all denormal (scaled by 2^-149, say) would shade
// ambient only instead of the same as at scale 1.
double exact_double(float x) noexcept {
  std::uint32_t bits;
  std::memcpy(&bits, &x, sizeof bits);
  if ((bits & 0x7F800000u) != 0) return double(x);
  const double magnitude = double(std::int32_t(bits & 0x007FFFFFu)) * 0x1p-149;  // integer conversion: no DAZ
  return (bits >> 31) ? -magnitude : magnitude;
}

bool finite(const Triangle& t) noexcept {
  double probe = 0.0;
  for (int v = 0; v < 3; ++v) {
    probe += double(t.x[v]) - double(t.x[v]) + double(t.y[v]) - double(t.y[v]);
    for (int c = 0; c < 3; ++c) probe += double(t.normal[v][c]) - double(t.normal[v][c]);
  }
  return probe == 0.0;
}

// A lower bound on |P| over the flat triangle with corners n[0..2]: |P| >= P.u >= min_v n_v.u for the unit
// mean direction u (P.u is linear in the barycentrics). For unit normals it is the exact minimum when the
// triangle is equilateral on the sphere (the exact distance to the flat triangle needs three more square
// roots per triangle).
double hull_min_bound(const dvec3 n[3]) noexcept {
  const dvec3 mean = n[0] + n[1] + n[2];
  const double len = length(mean);
  if (!(len > 0.0)) return 0.0;
  const dvec3 u = mean / len;
  return std::min({dot(n[0], u), dot(n[1], u), dot(n[2], u)});
}

// x^n for the specular bound: repeated squaring when n is an integer (std::pow costs more than the rest of
// this setup for a small triangle).
double power(double x, const Prepared& p) noexcept {
  if (p.int_exponent < 0) return std::pow(x, double(p.exponent));
  double result = 1.0;
  for (std::int32_t n = p.int_exponent; n > 0; n >>= 1, x *= x) {
    if (n & 1) result *= x;
  }
  return result;
}

void plane_of(double at_base, double gx, double gy, float out[3]) noexcept {
  out[0] = static_cast<float>(at_base);
  out[1] = static_cast<float>(gx);
  out[2] = static_cast<float>(gy);
}

// adaptive: tier 0 for the whole triangle, or 2 (decide per span). hull_min, rmax: the hull's |P| range.
void classify(const Prepared& p, const dvec3 n[3], const dvec3& gx, const dvec3& gy, const dvec3& nb, double hull_min,
              double rmax, TriangleState* out) noexcept {
  out->tier = 2;
  if (!(p.budget > 0.0f)) return;
  const double slack = 4.0 * kInsideSlack + 1e-6;  // inside slack and float planes, relative to rmax
  const double rmin = hull_min - slack * rmax;
  const double rtop = rmax * (1.0 + slack);
  if (!(rmin > 0.25 * rtop)) return;
  // Tier 0: r = s = 2 / (rmin + rmax), so s |P| - 1 lies within +-e0 = (rmax - rmin) / (rmax + rmin). The error
  // bound is classify_lanes' (method_adaptive.inl): diffuse lit e0, specular min(1, top (1 + e0))^n min(1, n e0),
  // one power so that no underflowing top^n can cancel a huge growth at large n.
  const double e0 = std::min(1.0, (rtop - rmin) / (rtop + rmin) + 1e-6);
  double error = 0.0;
  for (int l = 0; l < p.light_count; ++l) {
    const PreparedLight& L = p.lights[l];
    const dvec3 ld(L.l[0], L.l[1], L.l[2]), hd(L.h[0], L.h[1], L.h[2]);
    double top_d = 0.0, top_s = 0.0;
    for (int v = 0; v < 3; ++v) {
      top_d = std::max(top_d, dot(ld, n[v]) + slack * rmax);
      top_s = std::max(top_s, dot(hd, n[v]) + slack * rmax);
    }
    error += double(L.kd) * top_d / rmin * e0;
    if (p.specular) {
      const double reach = std::min(1.0, std::min(1.0, top_s / rmin) * (1.0 + e0));
      const double growth = std::min(1.0, double(p.exponent) * e0);
      error += double(L.ks) * (p.exponent == 0.0f ? 1.0 : power(reach, p)) * growth;
    }
  }
  if (error <= double(p.budget)) {
    out->tier = 0;
    const double s = 2.0 / (rmin + rtop);
    for (int l = 0; l < p.light_count; ++l) {
      const PreparedLight& L = p.lights[l];
      const dvec3 ld(L.l[0], L.l[1], L.l[2]), hd(L.h[0], L.h[1], L.h[2]);
      const double kd = double(L.kd) * s;
      plane_of(kd * dot(ld, nb), kd * dot(ld, gx), kd * dot(ld, gy), out->scaled_a[l]);
      plane_of(s * dot(hd, nb), s * dot(hd, gx), s * dot(hd, gy), out->scaled_e[l]);
    }
  }
}

// adaptive: the planes of each span's great-circle normal N x gx and its dot products with L and H.
void set_arc_planes(const Prepared& p, const dvec3& nb, const dvec3& gx, const dvec3& gy, TriangleState* out) noexcept {
  const dvec3 c0 = cross(nb, gx), cy = cross(gy, gx);
  for (int c = 0; c < 3; ++c) {
    out->cross0[c] = static_cast<float>(c0[c]);
    out->crossy[c] = static_cast<float>(cy[c]);
  }
  for (int l = 0; l < p.light_count; ++l) {
    const PreparedLight& L = p.lights[l];
    const dvec3 ld(L.l[0], L.l[1], L.l[2]), hd(L.h[0], L.h[1], L.h[2]);
    out->l_cross[l][0] = static_cast<float>(dot(ld, c0));
    out->l_cross[l][1] = static_cast<float>(dot(ld, cy));
    out->h_cross[l][0] = static_cast<float>(dot(hd, c0));
    out->h_cross[l][1] = static_cast<float>(dot(hd, cy));
  }
}

}  // namespace

// The pixel of the centroid, clamped to a range where pixel offsets stay exact in float.
std::int32_t anchor_pixel(const float v[3]) noexcept {
  const double c = std::floor((double(v[0]) + double(v[1]) + double(v[2])) / 3.0);
  return static_cast<std::int32_t>(std::clamp(c, -double(1 << 24), double(1 << 24)));
}

void triangle_state(const Prepared& p, const Triangle& t, TriangleState* out, bool adaptive_tiers) noexcept {
  // Only what the chosen path reads is filled (this runs once per triangle, often for few pixels).
  out->path = TrianglePath::per_span;
  out->tier = 2;
  out->bx = out->by = 0;
  if (!finite(t)) {
    for (int c = 0; c < 3; ++c) out->nd[c] = out->gxd[c] = out->gyd[c] = NAN;  // shades ambient only
    return;
  }
  const std::int32_t bx = anchor_pixel(t.x), by = anchor_pixel(t.y);
  out->bx = bx;
  out->by = by;
  dvec3 n[3];
  double big = 0.0;
  for (int v = 0; v < 3; ++v) {
    n[v] = dvec3(exact_double(t.normal[v][0]), exact_double(t.normal[v][1]), exact_double(t.normal[v][2]));
    big = std::max({big, std::fabs(n[v].x), std::fabs(n[v].y), std::fabs(n[v].z)});
  }
  // A common power of two changes no direction; it keeps float squares in range on the fast path, and the
  // fourth powers of adaptive's per-span bound (triangle_fit_batch: |N x gx|^2, q2^2) well above its floors
  // (at 2^-20 they would reach them, as classify_lanes' would for spans without its own scaling).
  if (big > 0.0 && (big < 0x1p-4 || big > 0x1p4)) {
    int e = 0;
    std::frexp(big, &e);
    for (int v = 0; v < 3; ++v) n[v] = std::ldexp(1.0, -e) * n[v];
  }
  const double x0 = t.x[0], y0 = t.y[0];
  const double ex1 = double(t.x[1]) - x0, ey1 = double(t.y[1]) - y0;
  const double ex2 = double(t.x[2]) - x0, ey2 = double(t.y[2]) - y0;
  const double det = ex1 * ey2 - ex2 * ey1;
  const double extent = std::max({std::fabs(ex1), std::fabs(ey1), std::fabs(ex2), std::fabs(ey2)});
  if (!(std::fabs(det) > 1e-9 * extent * extent)) {
    const dvec3 mean = (n[0] + n[1] + n[2]) / 3.0;  // no screen area: no gradient either
    for (int c = 0; c < 3; ++c) {
      out->nd[c] = mean[c];
      out->gxd[c] = out->gyd[c] = 0.0;
    }
    return;
  }
  const dvec3 d1 = n[1] - n[0], d2 = n[2] - n[0];
  const double inv_det = 1.0 / det;  // double: one rounding more than dividing, far below float's
  const dvec3 gx = (d1 * ey2 - d2 * ey1) * inv_det;
  const dvec3 gy = (d2 * ex1 - d1 * ex2) * inv_det;
  const double bxc = double(bx) + 0.5 - x0, byc = double(by) + 0.5 - y0;  // base point relative to vertex 0
  const dvec3 nb = n[0] + bxc * gx + byc * gy;
  for (int c = 0; c < 3; ++c) {
    out->nd[c] = nb[c];
    out->gxd[c] = gx[c];
    out->gyd[c] = gy[c];
    out->n[c] = static_cast<float>(nb[c]);
    out->gx[c] = static_cast<float>(gx[c]);
    out->gy[c] = static_cast<float>(gy[c]);
  }
  // Barycentrics: lambda1 = (X ey2 - Y ex2) / det, lambda2 = (Y ex1 - X ey1) / det, X, Y from vertex 0.
  const double l1[3] = {(bxc * ey2 - byc * ex2) * inv_det, ey2 * inv_det, -ex2 * inv_det};
  const double l2[3] = {(byc * ex1 - bxc * ey1) * inv_det, -ey1 * inv_det, ex1 * inv_det};
  for (int k = 0; k < 3; ++k) {
    out->bary[1][k] = static_cast<float>(l1[k]);
    out->bary[2][k] = static_cast<float>(l2[k]);
    out->bary[0][k] = static_cast<float>((k == 0 ? 1.0 : 0.0) - l1[k] - l2[k]);
  }
  for (int l = 0; l < p.light_count; ++l) {
    const PreparedLight& L = p.lights[l];
    const dvec3 ld(L.l[0], L.l[1], L.l[2]), hd(L.h[0], L.h[1], L.h[2]);
    const double kd = L.kd;
    plane_of(kd * dot(ld, nb), kd * dot(ld, gx), kd * dot(ld, gy), out->a[l]);
    plane_of(dot(hd, nb), dot(hd, gx), dot(hd, gy), out->e[l]);
  }
  out->q2 = static_cast<float>(dot(gx, gx));
  // The dot form |N|^2 = q0 + i (q1 + i q2) is accurate while |N| stays well away from zero over the
  // triangle (the span kernels' near-zero test, 1/16 of the largest |N|^2, taken over the whole triangle).
  double rmax = 0.0;
  for (int v = 0; v < 3; ++v) rmax = std::max(rmax, length(n[v]));
  const double hull_min = hull_min_bound(n);
  const double rmin = hull_min - (4.0 * kInsideSlack + 1e-6) * rmax;
  if (!(rmax > 0.0) || !(rmin * rmin > rmax * rmax / 16.0)) return;
  // Slivers: the planes' terms dx gx and dy gy (largest at a vertex, from the anchor) grow far beyond the
  // normals they sum to, and their float evaluation would lose to cancellation what the span kernels (N per
  // span, in double) keep. Up to 4 |N| the rounding stays below ~5e-7 of the intensity.
  double terms = 0.0;
  for (int v = 0; v < 3; ++v) {
    const double vx = std::fabs(double(t.x[v]) - (double(bx) + 0.5)),
                 vy = std::fabs(double(t.y[v]) - (double(by) + 0.5));
    terms = std::max(terms, (vx + 1.0) * length(gx) + (vy + 1.0) * length(gy));
  }
  if (!(terms <= 4.0 * rmax)) return;
  out->path = TrianglePath::planes;
  if (!adaptive_tiers) return;
  classify(p, n, gx, gy, nb, hull_min, rmax, out);
  if (p.budget > 0.0f && out->tier != 0) set_arc_planes(p, nb, gx, gy, out);  // tier 1's bound
}

void triangle_planes(const Triangle& t, TrianglePlanes* out) noexcept {
  out->x0 = t.x[0];
  out->y0 = t.y[0];
  const double ex1 = double(t.x[1]) - t.x[0], ey1 = double(t.y[1]) - t.y[0];
  const double ex2 = double(t.x[2]) - t.x[0], ey2 = double(t.y[2]) - t.y[0];
  const double det = ex1 * ey2 - ex2 * ey1;
  const double extent = std::max({std::fabs(ex1), std::fabs(ey1), std::fabs(ex2), std::fabs(ey2)});
  const bool flat = !(std::fabs(det) > 1e-9 * extent * extent);
  // One plane per component: value at vertex 0 and its gradient (the vertex mean and none without area).
  const auto plane = [&](double v0, double v1, double v2, double& at0, double& gx, double& gy) {
    if (flat) {
      at0 = (v0 + v1 + v2) / 3.0;
      gx = gy = 0.0;
      return;
    }
    const double d1 = v1 - v0, d2 = v2 - v0;
    at0 = v0;
    gx = (d1 * ey2 - d2 * ey1) / det;
    gy = (d2 * ex1 - d1 * ex2) / det;
  };
  for (int c = 0; c < 3; ++c) {
    plane(exact_double(t.normal[0][c]), exact_double(t.normal[1][c]), exact_double(t.normal[2][c]), out->n[c],
          out->ngx[c], out->ngy[c]);
  }
  for (int c = 0; c < 4; ++c) {
    plane(exact_double(t.position[0][c]), exact_double(t.position[1][c]), exact_double(t.position[2][c]), out->w[c],
          out->wgx[c], out->wgy[c]);
  }
  if (!std::isfinite(det)) {
    for (int c = 0; c < 3; ++c) out->n[c] = NAN;
  }
}

}  // namespace spanshade::detail
