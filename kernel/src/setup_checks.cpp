// The checks prepare() applies to the numbers and vectors of a ShadingSetup.
#include "setup_checks.hpp"

#include <cmath>
#include <cstdint>
#include <cstring>

namespace spanshade::detail {

// Decided on the bits, so the caller's DAZ (which would read a denormal as 0 in arithmetic only) cannot make
// prepare() accept or refuse a value differently.
double normal_or_zero(float x) noexcept {
  std::uint32_t bits;
  std::memcpy(&bits, &x, sizeof bits);
  return (bits & 0x7F800000u) == 0 ? 0.0 : double{x};
}

bool finite_nonneg(float x) noexcept { return std::isfinite(x) && normal_or_zero(x) >= 0.0; }

// Values below the normal float range count as 0: they cannot change an 8-bit output, and flushing them here
// (not by the caller's FTZ/DAZ, which would act on some operations only) keeps results the same either way.
float flush_tiny(double x) noexcept { return std::fabs(x) < 0x1p-126 ? 0.0f : static_cast<float>(x); }

bool finite3(const float* v) noexcept { return std::isfinite(v[0]) && std::isfinite(v[1]) && std::isfinite(v[2]); }

// Denormal components count as 0.
bool unit3(const float* v, double* out) noexcept {
  double d[3];
  for (int k = 0; k < 3; ++k) {
    if (!std::isfinite(v[k])) return false;
    d[k] = normal_or_zero(v[k]);
  }
  const double len = std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
  if (!(len > 0.0) || !std::isfinite(len)) return false;
  for (int k = 0; k < 3; ++k) out[k] = d[k] / len;
  return true;
}

bool colour_ok(const float* rgb) noexcept {
  return finite_nonneg(rgb[0]) && finite_nonneg(rgb[1]) && finite_nonneg(rgb[2]) && rgb[0] <= 1.0f && rgb[1] <= 1.0f &&
         rgb[2] <= 1.0f;
}

bool ambient_is_diffuse(const Material& m) noexcept {
  return m.ambient_colour[0] < 0.0f && m.ambient_colour[1] < 0.0f && m.ambient_colour[2] < 0.0f;
}

}  // namespace spanshade::detail
