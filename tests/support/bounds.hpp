// Error bounds the tests assert, each computed from the span in double (docs/MATH.md sections cited; the table of §6).
// Two kinds of term:
//   model terms: the method's own approximation in exact arithmetic (Gouraud, Lyon, the slerp/Phong gap,
//     the bisection residual d);
//   float terms: float32 rounding, derived with the standard model fl(x op y) = (x op y)(1 + e), |e| <= u.
// Notation: u = 2^-24; S_i = |n0| + i |dn| bounds every partial sum that forms P(i) = n0 + i dn, so
// kappa_i = S_i / |P(i)| is the condition number of pixel i (1 for constant normals, about 1/cos(psi/2)
// mid-span for unit ends psi apart: float rounding of the inputs' combination is amplified by it).
#pragma once

#include <reference.hpp>
#include <spanshade/spanshade.h>

#include <glm/geometric.hpp>
#include <glm/vec3.hpp>

#include <algorithm>
#include <cmath>

namespace spanshade::test {

inline constexpr double kU = 0x1p-24;
// Documented max relative error of rcpps/rsqrtps (Intel SDM: 1.5 * 2^-12); AVX-512 rsqrt14ps is 2^-14.
inline constexpr double kRsqrtEstimate = 1.5 * 0x1p-12;
// One Newton step r (3 - q r^2)/2 leaves 1.5 e0^2 of a relative estimate error e0, plus ~4 roundings.
inline constexpr double kRsqrtNewton = 1.5 * kRsqrtEstimate * kRsqrtEstimate + 4.0 * kU;

// Sums over the lights of the shading coefficients, and the exponent (0 terms when diffuse only).
struct Terms {
  double kd = 0.0, ks = 0.0, n = 0.0;
  int lights = 1;
};
inline Terms terms_of(const reference::Lighting& lit) {
  Terms t;
  t.lights = lit.light_count;
  for (int l = 0; l < lit.light_count; ++l) {
    t.kd += lit.kd[l];
    t.ks += lit.ks[l];
  }
  t.n = lit.exponent;
  return t;
}

// Intensity error caused by an error e in every unit-normal dot product (L.N and H.N, |L| = |H| = 1):
//   diffuse kd e (max(.,0) is 1-Lipschitz); specular |x'^n - x^n| <= n e on [0, 1] (clamped), plus the
//   roundings of pow by squaring (each of its <= 2 log2 n products has relative error u and is amplified by
//   the squarings after it: sum_k 2^k u <= 2 n u); then (4 + 2 lights) roundings of the sum, ambient, clamp.
inline double intensity_error(const Terms& t, double e) {
  const double spec = t.ks > 0.0 ? t.ks * std::min(1.0, t.n * e + (2.0 * t.n + 2.0) * kU) : 0.0;
  return t.kd * e + spec + (4.0 + 2.0 * t.lights) * kU;
}

inline double kappa(const Span& s, int i) {
  const glm::dvec3 n0{s.n0[0], s.n0[1], s.n0[2]}, dn{s.dn[0], s.dn[1], s.dn[2]};
  const double len = glm::length(n0 + double(i) * dn);
  const double sum = glm::length(n0) + double(i) * glm::length(dn);
  return len > 0.0 ? std::max(1.0, sum / len) : INFINITY;
}

// Float error of the dot-product error e for the methods that evaluate pixel i directly.
//   exact, exact-ieee (dot form, docs/MATH.md §5.3): a + i b, e + i f carry the dot3 roundings of their coefficients
//     (3u S each, +u for kd) and <= 2 roundings of the affine step: 6u S, i.e. 6u kappa after the division by
//     |P|, plus (lights-1) u kappa for summing the lights before the multiply by r. |P|^2 = q0 + i(q1 + i q2):
//     3u S^2 from the coefficients, <= 4u S^2 from Horner without FMA, so r = q^-1/2 has relative error
//     3.5u kappa^2 + (IEEE sqrt and division: 2u | rsqrt + Newton: kRsqrtNewton). The float-rounded L and H
//     (vs. the reference's double ones) add u and 2.5u, kd's rounding u.
//   exact-naive: P(i) by a multiply and an add per component (|dP| <= 2u S: 2u kappa in direction and
//     length), |P| by 3 products, 2 sums and a sqrt (2.5u), 3 divisions (u), a dot3 with L or H (3u): 2u kappa +
//     6.5u, plus the rounded L/H (2.5u) and kd (u).
//   lyon: the same dot form as exact, with r from the series: s = c^2 q (relative 7u kappa^2 + 3u from c^2 and
//     its products), r ~ s^-1/2 halves it, the series (4 roundings) and c (2u) add 6u.
inline double direct_float_error(Method m, const Terms& t, double k) {
  const double dots = (6.0 + (t.lights - 1)) * kU * k + 4.5 * kU;
  switch (m) {
    case Method::exact: return dots + 3.5 * kU * k * k + kRsqrtNewton;
    case Method::exact_ieee: return dots + 3.5 * kU * k * k + 2.0 * kU;
    case Method::lyon: return dots + 3.5 * kU * k * k + 7.5 * kU;
    case Method::exact_naive: return 2.0 * kU * k + 10.0 * kU;
    default: return INFINITY;
  }
}

// The conditioning the exact methods' rounding sees. Their dot form runs only on spans whose |P|^2 stays above
// 1/16 of the larger end's, where kappa_i <= (2 |n0| + |P(m)|) / min |P| <= 12; every other span takes the
// careful path (kernel/src/method_careful.inl), recentred on its shortest pixel, whose components carry ~5u |P|
// whatever the span's kappa (as the naive form at kappa 1.5). So kappa enters the exact bound capped at 12.
inline constexpr double kKappaCap = 12.0;

// True if the kernels may shade the span on the careful path: |P|^2 over the span dips below 1/16 of its larger
// end (with a margin to 1/12 for float rounding of that test).
inline bool may_take_careful_path(const Span& s) {
  const auto q = [&](double i) {
    double sum = 0.0;
    for (int c = 0; c < 3; ++c) sum += (double(s.n0[c]) + i * s.dn[c]) * (double(s.n0[c]) + i * s.dn[c]);
    return sum;
  };
  const int m = s.count > 0 ? s.count - 1 : 0;
  double lo = std::min(q(0), q(m));
  const double hi = std::max(q(0), q(m));
  for (int i = 0; i <= m; ++i) lo = std::min(lo, q(i));
  return lo < hi / 12.0;
}

// exact-naive, exact, exact-ieee at pixel i against float64 standard Phong: float rounding only.
inline double exact_bound(Method m, const Terms& t, const Span& s, int i) {
  return intensity_error(t, direct_float_error(m, t, std::min(kappa(s, i), kKappaCap)));
}

// lyon at pixel i (docs/MATH.md §5.6): the direction is standard Phong's, the length is g(s) = sqrt(s)(15 - 10s +
// 3s^2)/8 with s = |P(i)|^2 / (|P(0)| |P(m)|) (the kernel scales the span so its end lengths are reciprocal). For unit
// ends |g - 1| ~= 5 e^3/16, e = 1 - s <= sin^2(psi/2). Diffuse error kd |g - 1|; specular |min(xg, 1)^n - x^n| <= |g^n
// - 1|.
inline double lyon_bound(const Terms& t, const Span& s, int i) {
  const glm::dvec3 n0{s.n0[0], s.n0[1], s.n0[2]}, dn{s.dn[0], s.dn[1], s.dn[2]};
  const double l0 = glm::length(n0), lm = glm::length(n0 + double(s.count - 1) * dn);
  const double li = glm::length(n0 + double(i) * dn);
  const double sq = li * li / (l0 * lm);
  const double g = std::sqrt(sq) * (15.0 - 10.0 * sq + 3.0 * sq * sq) / 8.0;
  const double model = t.kd * std::fabs(g - 1.0) + (t.ks > 0.0 ? t.ks * std::fabs(std::pow(g, t.n) - 1.0) : 0.0);
  // The float term is applied to the scaled dot products (<= g), so g multiplies it.
  return model + intensity_error(t, std::max(1.0, g) * direct_float_error(Method::lyon, t, kappa(s, i)));
}

// The span's unit ends (double, from the float inputs), psi and the end condition kappa_m.
struct Arc {
  glm::dvec3 a, b;
  double psi = 0.0;        // 2 atan2(|b - a|, |b + a|)
  double rho = 1.0;        // |P(m)| / |P(0)|
  double kappa_end = 1.0;  // (|n0| + m |dn|) / |P(m)|: rounding of the kernel's n0 + m dn
  int m = 0;
};
inline Arc arc_of(const Span& s) {
  Arc r;
  r.m = s.count - 1;
  const glm::dvec3 n0{s.n0[0], s.n0[1], s.n0[2]}, dn{s.dn[0], s.dn[1], s.dn[2]};
  const glm::dvec3 nm = n0 + double(r.m) * dn;
  r.a = glm::normalize(n0);
  r.b = glm::normalize(nm);
  r.psi = 2.0 * std::atan2(glm::length(r.b - r.a), glm::length(r.b + r.a));
  r.rho = glm::length(nm) / glm::length(n0);
  r.kappa_end = r.m > 0 ? kappa(s, r.m) : 1.0;
  return r;
}

inline int ceil_log2(int m) {
  int j = 0;
  while ((1L << j) < m) ++j;
  return j;
}

// Float error of a slerp-family method against float64 slerp between the unit ends, as a dot-product error.
//   Ends: n0 + m dn rounded (2u kappa_m), normalized (4u). Their error moves the arc's interior points by up to
//   1/(2 cos(psi/2)) times as much (the midpoint direction's conditioning, docs/MATH.md §7.5).
//   bisection (and adaptive down to `levels`): z_1 = |Na + Nb| has absolute error ~8u, i.e. relative 4u/cos(psi/2);
//     each level adds 3u (sum, product, 1/z) and scales inherited errors by 2/z_j = 1/cos(psi/2^j), whose product
//     over all levels is (psi/2)/sin(psi/2) <= pi/2 (docs/MATH.md §7.1: z's error contracts, nothing accumulates);
//     the one-FMA interpolation inside a segment adds 4u (8u for adaptive's B + p G form, |B| <= 2).
//   angular: psi, U and the seed are double-evaluated and rounded once (4u, and U = unit(Nb - cos(psi) Na) has the
//     ends' error over sin(psi), multiplied by sin(p phi) <= sin(psi) near the ends: <= 2 + 1/cos(psi/2) times the
//     ends' error); between re-seeds (every 256 pixels, chebyshev.inl) N += D rounds each of (c, s) by <= u/2 per
//     step: <= 255 * u / sqrt(2) in the vector (docs/MATH.md §5.7).
inline double slerp_float_error(Method m, const Arc& arc, int levels) {
  const double c = std::max(std::cos(0.5 * arc.psi), 1e-6);
  const double ends = (2.0 * arc.kappa_end + 4.0) * kU;
  if (m == Method::angular) return (ends + 4.0 * kU) * (2.0 + 1.0 / c) + 255.0 * kU / std::sqrt(2.0) + 6.0 * kU;
  const double tree = M_PI / 2.0 * (ends * (1.0 + 0.5 / c) + 4.0 * kU / c + 3.0 * kU * levels);
  return tree + (m == Method::adaptive ? 8.0 : 4.0) * kU;
}

inline int bisection_levels(const Arc& arc) { return std::min(13, ceil_log2(arc.m)); }

// Angle (rad) between slerp of the unit ends and standard Phong at t: both run along the same great arc, the
// nlerp of ends of lengths 1 and rho at angle atan2(t rho sin psi, 1 - t + t rho cos psi) from Na (docs/MATH.md §3.2,
// with rho != 1 it includes the end-length term of §3.3).
inline double slerp_phong_gap(const Arc& arc, double t) {
  const double nl = std::atan2(t * arc.rho * std::sin(arc.psi), 1.0 - t + t * arc.rho * std::cos(arc.psi));
  return std::fabs(nl - t * arc.psi);
}

// Largest slope of max(cos theta, 0)^n: M_n = sqrt(n) ((n-1)/n)^((n-1)/2) (docs/MATH.md §3.4), for n >= 1.
inline double specular_slope(double n) {
  if (n == 0.0) return 0.0;
  if (n <= 1.0) return 1.0;
  return std::sqrt(n) * std::pow((n - 1.0) / n, 0.5 * (n - 1.0));
}

// Intensity change when the unit normal turns by dtheta (docs/MATH.md §3.4): diffuse 2 sin(dtheta/2) (chord), specular
// M_n dtheta.
inline double turn_error(const Terms& t, double dtheta) {
  return t.kd * 2.0 * std::sin(0.5 * dtheta) + (t.ks > 0.0 ? t.ks * std::min(1.0, specular_slope(t.n) * dtheta) : 0.0);
}

// The bisection residual d's intensity error (docs/MATH.md §4.2, tight against slerp): kd d + ks (1 - (1-d)^n).
inline double residual_error(const Terms& t, double d) {
  return t.kd * d + (t.ks > 0.0 ? t.ks * -std::expm1(t.n * std::log1p(-d)) : 0.0);
}

// Gouraud against standard Phong at t for unit ends (docs/MATH.md §5.5), per light with x = L.N at the ends:
//   where the lit sides agree the error is L.P (1/|P| - 1) <= 1 - |P(t)| (P = lerp of the unit ends);
//   across the terminator Gouraud exceeds max(L.P, 0) by min((1-t) x_a, t |x_b|) <= t(1-t)(x_a - x_b)
//   <= 2 t (1-t) sin(psi/2) (sin(psi/2)/2 at t = 1/2, the printed worst case), and falls below it by at most
//   1 - |P(t)|. So |error| <= kd max(2 t (1-t) sin(psi/2), 1 - |P(t)|) (the second term wins only for psi > 106 deg).
inline double gouraud_model_bound(const Terms& t, const Arc& arc, double tt) {
  const double len = glm::length((1.0 - tt) * arc.a + tt * arc.b);
  return t.kd * std::max(2.0 * tt * (1.0 - tt) * std::sin(0.5 * arc.psi), 1.0 - len);
}

}  // namespace spanshade::test
