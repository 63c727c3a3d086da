#include "drift.hpp"

#include <algorithm>
#include <cmath>
#include <random>

#include <glm/geometric.hpp>
#include <glm/vec3.hpp>

namespace spanshade::stability {
// The kernel's recurrences, the very source the kernels compile (exported by spanshade_internal); a fragment
// included inside the includer's namespace, so this copy is compiled with the tools' flags and the kernel's
// own once per ISA, and no two of them are one symbol.
namespace rec {
#include <chebyshev.inl>
}  // namespace rec

namespace {

constexpr double kPi = 3.14159265358979323846;

// A random orthonormal pair (a, u): the arc plane of one trial.
void random_plane(std::mt19937& rng, glm::dvec3* a, glm::dvec3* u) {
  std::normal_distribution<double> g;
  *a = glm::normalize(glm::dvec3(g(rng), g(rng), g(rng)));
  glm::dvec3 w;
  do {
    w = glm::dvec3(g(rng), g(rng), g(rng));
    w -= glm::dot(w, *a) * *a;
  } while (glm::length(w) < 1e-3);
  *u = glm::normalize(w);
}

struct Float3 {
  float v[3];
};
Float3 to_float(const glm::dvec3& d) { return {{float(d.x), float(d.y), float(d.z)}}; }

// Angle (atan2 form: accurate near 0) and length error of the float normal c a + s u against `want` (unit).
void compare(float c, float s, const Float3& a, const Float3& u, const glm::dvec3& want, double* angle, double* len) {
  glm::dvec3 n;
  for (int k = 0; k < 3; ++k) n[k] = double(c * a.v[k] + s * u.v[k]);  // float arithmetic, as a kernel would
  const double l = glm::length(n);
  *angle = std::max(*angle, std::atan2(glm::length(glm::cross(n, want)), glm::dot(n, want)));
  *len = std::max(*len, std::abs(l - 1.0));
}

}  // namespace

RecurrenceDrift recurrence_drift(int l, double psi_deg, int trials) {
  RecurrenceDrift out;
  std::mt19937 rng(7000 + l);
  const double psi = psi_deg * kPi / 180.0, phi = psi / l;
  for (int t = 0; t < trials; ++t) {
    glm::dvec3 a, u;
    random_plane(rng, &a, &u);
    const Float3 af = to_float(a), uf = to_float(u);
    rec::ChebyshevNaive naive;
    naive.start(phi);  // its state is p = 1, with N(0) kept as the previous value
    compare(naive.pc, naive.ps, af, uf, a, &out.naive_angle_rad, &out.naive_length_err);
    rec::ChebyshevStable stable;
    stable.start(phi);
    for (int p = 0; p <= l; ++p) {
      const glm::dvec3 want = std::cos(p * phi) * a + std::sin(p * phi) * u;  // float64 slerp at t = p / l
      compare(stable.c, stable.s, af, uf, want, &out.stable_angle_rad, &out.stable_length_err);
      stable.next();
      if (p >= 1) {
        compare(naive.c, naive.s, af, uf, want, &out.naive_angle_rad, &out.naive_length_err);
        naive.next();
      }
    }
  }
  return out;
}

LinearDrift linear_drift(int l, double psi_deg, int trials) {
  LinearDrift out;
  std::mt19937 rng(8000 + l);
  const double psi = psi_deg * kPi / 180.0;
  for (int t = 0; t < trials; ++t) {
    glm::dvec3 a, u;
    random_plane(rng, &a, &u);
    const Float3 na = to_float(a), nb = to_float(std::cos(psi) * a + std::sin(psi) * u);
    float dn[3], acc[3];
    for (int k = 0; k < 3; ++k) {
      dn[k] = (nb.v[k] - na.v[k]) / static_cast<float>(l);
      acc[k] = na.v[k];
    }
    for (int i = 0; i <= l; ++i) {
      for (int k = 0; k < 3; ++k) {
        const double want = double(na.v[k]) + double(i) * double(dn[k]);  // float64 lerp of the float inputs
        const float direct = na.v[k] + static_cast<float>(i) * dn[k];
        out.direct_err = std::max(out.direct_err, std::abs(double(direct) - want));
        out.accumulate_err = std::max(out.accumulate_err, std::abs(double(acc[k]) - want));
        acc[k] += dn[k];
      }
    }
  }
  return out;
}

}  // namespace spanshade::stability
