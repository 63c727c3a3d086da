// adaptive's cost model on the ISAs that keep its own kernels (scalar, NEON): its per-span decision (the
// tiers of classify_lanes, the positional fit of pos_classify_lanes) costs as much as several exact pixels and
// pays only on spans long enough to save that; shorter ones go to exact's kernel, whose every entry is at
// least as fast (its single-span path included). The choice depends on the span's length alone, and
// consecutive spans keep their order (outputs may overlap: a painter's host), so shade_spans() ==
// shade_span() still holds. shade_triangle() decides by the triangle's longest row (shorter than the span rule's
// length: none of its spans can pay), so its spans shade alike in one call or in several. The x86 SIMD
// ISAs shade adaptive with exact's kernels altogether (kernels.hpp).
// Included inside namespace spanshade::SPANSHADE_ISA_NS by kernels.hpp.

// Break-even lengths on scalar, Zen 5 (docs/EXPERIMENTS.md 20: single calls and batches of smooth spans,
// psi 10 deg): directional tiers from about 48 px, the positional fit from about 16-32 px. NEON, with no
// hardware here to time it on, takes the same.
inline constexpr std::int32_t kDirectionalFitMinPixels = 48;
inline constexpr std::int32_t kPositionalFitMinPixels = 24;
// shade_triangle(), by the triangle's longest row. On scalar frames (docs/EXPERIMENTS.md 20) 48 px kept spider
// (short rows) at 1.01x exact [0.95-1.08] and teapot at 1.13x; 24 px gained teapot 1.17x but let a spider
// frame fall to 0.87x.
inline constexpr std::int32_t kTriangleFitMinRow = 48;

// Spans [0, n): each run of consecutive spans on one side of MinPixels to its kernel.
template <detail::SpanFn Exact, detail::SpanFn Fitting, std::int32_t MinPixels>
void by_length(const Prepared& p, const SpanJob* jobs, std::int32_t n) noexcept {
  std::int32_t first = 0;
  while (first < n) {
    const bool fits = jobs[first].span.count >= MinPixels;
    std::int32_t end = first + 1;
    while (end < n && (jobs[end].span.count >= MinPixels) == fits) ++end;
    (fits ? Fitting : Exact)(p, jobs + first, end - first);
    first = end;
  }
}

// A triangle whose longest row is shorter than MinPixels to Exact, a longer one to Fitting. The longest
// horizontal chord of a triangle is 2 area / height (through its middle vertex): a long thin sliver has short
// rows whatever its width. NaN coordinates: Exact, which checks its input as it always does.
template <detail::TriangleFn Exact, detail::TriangleFn Fitting, std::int32_t MinPixels>
void by_longest_row(const Prepared& p, const Triangle& tri, const TriangleSpan* spans, std::int32_t n) noexcept {
  const float ex1 = tri.x[1] - tri.x[0], ey1 = tri.y[1] - tri.y[0];
  const float ex2 = tri.x[2] - tri.x[0], ey2 = tri.y[2] - tri.y[0];
  const float height =
      std::fmax(tri.y[0], std::fmax(tri.y[1], tri.y[2])) - std::fmin(tri.y[0], std::fmin(tri.y[1], tri.y[2]));
  const float longest_row = std::fabs(ex1 * ey2 - ex2 * ey1) / height;  // 0 / 0 = NaN for a flat one: Exact
  (longest_row >= static_cast<float>(MinPixels) ? Fitting : Exact)(p, tri, spans, n);
}
