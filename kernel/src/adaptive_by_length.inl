// adaptive's cost model on the ISAs that keep its own kernels (scalar, NEON): its per-span decision (the
// tiers of classify_lanes, the positional fit of pos_classify_lanes) costs as much as several exact pixels and
// pays only on spans long enough to save that; shorter ones go to exact's kernel, whose every entry is at
// least as fast (its single-span path included). The choice depends on the span's length alone, and
// consecutive spans keep their order (outputs may overlap: a painter's host), so shade_spans() ==
// shade_span() still holds. The x86 SIMD ISAs shade adaptive with exact's kernels altogether (kernels.hpp).
// Included inside namespace spanshade::SPANSHADE_ISA_NS by kernels.hpp.

// Break-even lengths on scalar, Zen 4 (docs/EXPERIMENTS.md 20: single calls and batches of smooth spans,
// psi 10 deg): directional tiers from about 48 px, the positional fit from about 16-32 px. NEON, with no
// hardware here to time it on, takes the same.
inline constexpr std::int32_t kDirectionalFitMinPixels = 48;
inline constexpr std::int32_t kPositionalFitMinPixels = 24;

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
