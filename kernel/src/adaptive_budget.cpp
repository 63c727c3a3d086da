// adaptive's budget split, once per draw call: half of the tolerance for the bisection residual d (and the stop
// level thresholds it gives), half for the direction gap between its arc and standard Phong; 2 % is kept back
// for float32 rounding (docs/MATH.md §4.3, §5.9).
#include <cmath>

#include "prepare_steps.hpp"

namespace spanshade::detail {
namespace {

// Largest slope of cos^n over the angle: M_n = sqrt(n) ((n-1)/n)^((n-1)/2) (docs/MATH.md §3.4); infinite for 0 < n < 1.
double specular_slope(double n) noexcept {
  if (n == 0.0) return 0.0;
  if (n < 1.0) return INFINITY;
  return std::sqrt(n) * std::pow((n - 1.0) / n, 0.5 * (n - 1.0));
}

// The largest residual d with kd d + ks (1 - (1-d)^n) <= budget (docs/MATH.md §4.3), by bisection.
double residual_budget(double kd, double ks, double n, double budget) noexcept {
  auto error = [&](double d) { return kd * d + ks * (n > 0.0 ? -std::expm1(n * std::log1p(-d)) : 0.0); };
  if (error(1.0) <= budget) return 1.0;
  double lo = 0.0, hi = 1.0;
  for (int it = 0; it < 200; ++it) {
    const double mid = 0.5 * (lo + hi);
    (error(mid) <= budget ? lo : hi) = mid;
  }
  return lo;
}

}  // namespace

void prepare_adaptive(Method method, Prepared& p) noexcept {
  p.d_max = 0.0f;
  p.gap_max = 0.0f;
  p.budget = 0.0f;
  for (float& e : p.stop_e0) e = -1.0f;  // never stop: exact
  const double budget = 0.98 * p.tolerance_lsb / 255.0;
  if (method != Method::adaptive || !(budget > 0.0)) return;
  p.budget = static_cast<float>(budget);
  double kd = 0.0, ks = 0.0;
  for (int l = 0; l < p.light_count; ++l) {
    kd += p.lights[l].kd;
    ks += p.specular ? p.lights[l].ks : 0.0;
  }
  const double n = p.specular ? p.exponent : 0.0;
  const double d_max = residual_budget(kd, ks, n, 0.5 * budget);
  p.d_max = static_cast<float>(d_max);
  // Stopping at level j costs d_(j+1) = 1 - cos(psi / 2^(j+1)) <= d_max  <=>  psi <= 2^(j+1) acos(1 - d_max),
  // i.e. 1 - cos psi <= 1 - cos(min(pi, 2^(j+1) acos(1 - d_max))) = 2 sin^2(.../2).
  const double chi = std::acos(1.0 - d_max);
  for (int j = 0; j < 16; ++j) {
    const double psi = std::fmin(M_PI, std::ldexp(chi, j + 1));
    const double half = std::sin(0.5 * psi);
    // Round down so float comparisons never admit a span the double bound rejects.
    p.stop_e0[j] = std::nextafter(static_cast<float>(2.0 * half * half), 0.0f);
  }
  const double gain = kd + (ks > 0.0 ? ks * specular_slope(n) : 0.0);
  p.gap_max = gain > 0.0 && std::isfinite(gain) ? static_cast<float>(0.5 * budget / gain) : 0.0f;
  if (gain == 0.0) p.gap_max = 1.0f;  // nothing lit: any arc is exact
}

}  // namespace spanshade::detail
