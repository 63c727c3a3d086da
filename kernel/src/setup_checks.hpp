// The checks prepare() applies to each number and vector of a ShadingSetup (setup_checks.cpp). Denormals count
// as 0, decided on their bits, so that the caller's FTZ/DAZ cannot change what prepare() accepts.
#pragma once

#include <spanshade/spanshade.h>

namespace spanshade::detail {

double normal_or_zero(float x) noexcept;              // x, or 0 if x is a denormal
bool finite_nonneg(float x) noexcept;                 // finite and >= 0 (a negative denormal counts as 0)
float flush_tiny(double x) noexcept;                  // x as a float, 0 below the normal float range
bool finite3(const float* v) noexcept;                // three finite components
bool unit3(const float* v, double* out) noexcept;     // v / |v| in double; false for zero, NaN or Inf
bool colour_ok(const float* rgb) noexcept;            // three channels in [0, 1]
bool ambient_is_diffuse(const Material& m) noexcept;  // ambient_colour all negative: A = D (spanshade.h)

}  // namespace spanshade::detail
