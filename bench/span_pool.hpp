// Synthetic spans for the micro-benchmarks: a seeded pool of spans of one length whose end normals are
// a fixed angle psi apart, with non-unit ends as edge interpolation of vertex normals produces them.
#pragma once

#include <spanshade/spanshade.h>

#include <cstdint>
#include <vector>

namespace spanshade::bench {

// `spans` spans of `length` pixels. Each first-pixel normal points into the viewer's hemisphere
// (z >= 0.2, as on a front-facing surface); the last-pixel normal is it rotated by psi_deg about a random
// perpendicular axis. Both ends are then scaled by independent factors in [0.75, 1.25]. Same seed, same pool.
std::vector<Span> make_span_pool(int length, double psi_deg, int spans, std::uint32_t seed);

// The spans of the lean comparison (bench_lean.cpp): unit end normals psi_deg apart whose bisector lies within 40 deg
// of +z, n0 = the first end, dn = (second end - first end) / count; lengths uniform in [min_length, max_length], spans
// added until they hold at least `pixels` pixels. Same seed, same pool.
std::vector<Span> make_unit_end_pool(int min_length, int max_length, double psi_deg, int pixels, std::uint32_t seed);

}  // namespace spanshade::bench
