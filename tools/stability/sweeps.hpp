// The magnitude and conditioning sweeps of `spanshade stability`: every shading method's max error
// against float64 standard Phong, by the decade of the span's normal magnitude (1e-45 .. 1e38) and by the
// pixel's condition number kappa_i = (|n0| + i |dn|) / |P_i| (decades 1 .. 1e7 and beyond).
#pragma once

#include <spanshade/spanshade.h>

#include <vector>

namespace spanshade::stability {

struct SweepCell {
  double max_lsb = 0.0;
  long long pixels = 0;
  long long bad = 0;  // NaN, outside [0, 1], or a refused setup/span
};

// One row: a decade (10^decade) and one cell per shading method, in Method order.
struct SweepRow {
  int decade;
  std::vector<SweepCell> cells;
};

// Spans of every magnitude: benign random spans (psi up to 60 deg, 1-300 px) scaled so that their largest
// component lies in [10^d, 10^(d+1)), d = -45 .. 38; each pixel counts in its span's decade.
std::vector<SweepRow> magnitude_sweep(Isa isa, bool quick);

// Pixels by conditioning: spans that end near zero (|P_m| = eps |P_0|, eps 1e-1 .. 1e-8), pass near zero, or
// run between nearly antipodal ends, plus benign random ones; each pixel counts in the decade of its kappa_i
// (the last row holds kappa >= 1e7).
std::vector<SweepRow> conditioning_sweep(Isa isa, bool quick);

inline constexpr int kMagnitudeLow = -45, kMagnitudeHigh = 38;
inline constexpr int kKappaDecades = 8;  // rows 1e0 .. 1e7 (the last: >= 1e7)

}  // namespace spanshade::stability
