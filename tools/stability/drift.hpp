// Float32 drift against span length, for `spanshade stability` (docs/MATH.md §7.3, §7.4):
//   the sphere-angle recurrence (kernel/src/chebyshev.inl, compiled here with the CLI's flags) in its naive
//   and stable forms, against float64 slerp; the linear normal by repeated N += dN and by direct
//   N0 + i dN, against the float64 lerp of the same float32 inputs.
#pragma once

namespace spanshade::stability {

// Pixels p = 0..l with phi = psi / l (docs/MATH.md §5.7's indexing), max over `trials` random arc planes.
struct RecurrenceDrift {
  double naive_angle_rad = 0.0, stable_angle_rad = 0.0;    // max angle to the float64 slerp normal
  double naive_length_err = 0.0, stable_length_err = 0.0;  // max ||N| - 1|
};
RecurrenceDrift recurrence_drift(int l, double psi_deg, int trials);

// Unit ends psi apart, dN = (Nb - Na) / l in float32, pixels i = 0..l.
struct LinearDrift {
  double accumulate_err = 0.0;  // max component error of repeated N += dN
  double direct_err = 0.0;      // max component error of N0 + i dN
};
LinearDrift linear_drift(int l, double psi_deg, int trials);

}  // namespace spanshade::stability
