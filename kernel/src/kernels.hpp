// Every span kernel, written once over a lane type and compiled once per ISA by isa_<name>.cpp, which
// defines SPANSHADE_ISA_NS (the namespace that keeps each ISA's code apart) and SPANSHADE_ISA_SIMD.
#pragma once

#ifndef SPANSHADE_ISA_NS
#error "kernels.hpp is included only from isa_*.cpp"
#endif

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <type_traits>

#include "kernel_table.hpp"
#include "method_traits.hpp"
#include "ops.hpp"
#include "triangle_state.hpp"

namespace spanshade::SPANSHADE_ISA_NS {
using detail::kIntExponent;
using detail::kOneLight;
using detail::kSpecular;
using detail::Variant;

#include "span_setup.inl"
#if defined(__SSE4_1__)
#include "span_single.inl"
#endif
#include "shading_terms.inl"
#include "output_stage.inl"
#include "method_careful.inl"
#include "method_direct.inl"
#include "method_gouraud.inl"
#include "method_slerp.inl"
#include "method_adaptive.inl"
#include "method_positional.inl"

// Method M, specialized for variant V, on one span whose setup is lane s.k of a batch, in any state but ambient
// (near_zero tested here). Tight: the pixel loops compiled per kind of output (see for_each_vector), for the
// common paths of the methods the reports time closely; the slerp methods and every rare path take the loop
// that tests the outputs per vector.
template <class Arch, Method M, Variant V, bool Tight>
SPANSHADE_INLINE void shade_one(const Shading<Arch, V>& sh, const SpanArgs& args, const SpanSetup& s) noexcept {
  constexpr bool kSlerp = M == Method::angular || M == Method::bisection;
  if constexpr (M == Method::exact) {
    shade_exact<Arch, V, kExactMode<Arch, M>, Tight>(sh, args, s);
  } else if constexpr (M == Method::exact_ieee) {
    shade_exact<Arch, V, RFrom::ieee, Tight>(sh, args, s);
  } else if constexpr (M == Method::exact_naive) {
    shade_exact_naive<Arch, V, Tight>(sh, args, s);
  } else if constexpr (M == Method::floor) {
    shade_floor<Arch, V, Tight>(sh, args, s);
  } else if constexpr (M == Method::lyon) {
    shade_lyon<Arch, V, Tight>(sh, args, s);
  } else if constexpr (M == Method::gouraud) {
    shade_gouraud<Arch, V>(sh.p, args, s);  // not timed closely: the loop that tests the outputs per vector
  } else {
    bool done = false;
    if constexpr (M == Method::angular) done = shade_angular<Arch, V>(sh.p, args, s);
    if constexpr (M == Method::bisection) done = shade_bisection<Arch, V>(sh.p, args, s);
    if constexpr (M == Method::adaptive) done = shade_adaptive<Arch, V, Tight>(sh, args, AdaptiveSpan{s});
    // The method's own fallback: exact per pixel.
    if (!done) shade_exact<Arch, V, RFrom::rsqrt_nr, Tight && !kSlerp>(sh, args, s);
  }
}

// Method M on a span in state kSpanOk: the common path, with no test of the state.
template <class Arch, Method M, Variant V, class S>
SPANSHADE_INLINE void shade_ok(const Shading<Arch, V>& sh, const SpanArgs& args, const S& s) noexcept {
  if constexpr (M == Method::exact) {
    dot_form_loop<Arch, V, kExactMode<Arch, M>>(sh, args, s);
  } else if constexpr (M == Method::exact_ieee) {
    dot_form_loop<Arch, V, RFrom::ieee>(sh, args, s);
  } else if constexpr (M == Method::floor) {
    shade_floor<Arch, V>(sh, args, s);
  } else {
    shade_one<Arch, M, V, true>(sh, args, s);
  }
}

inline SpanArgs args_of(const SpanJob& j) noexcept {
  return SpanArgs{j.span.count, j.span.n0, j.span.dn, j.intensity, j.rgba};
}

// The setup batch of method M: adaptive's keeps its tiers too.
template <Method M>
using BatchOf = std::conditional_t<M == Method::adaptive, AdaptiveBatch, SpanBatch>;

// Shades the spans in slots [0, n) of a setup batch whose every span is in state kSpanOk; job(k) gives slot
// k's count and outputs.
template <class Arch, Method M, Variant V, class Job>
SPANSHADE_INLINE void shade_batch(const Shading<Arch, V>& sh, const BatchOf<M>& batch, int n, Job&& job) noexcept {
  for (int k = 0; k < n; ++k) {
    const SpanArgs args = job(k);
    shade_ok<Arch, M, V>(sh, args, SpanSetup{batch, k, args.count, args.count - 1});
  }
}

// A batch whose common test failed (bad input, a rescale, a near-zero |P|): the careful setup, then each span
// tested. Out of line, so that the common loop stays small (and its constants in registers: none escapes).
template <class Arch, Method M, Variant V>
__attribute__((noinline)) void shade_batch_careful(const Prepared& p, const SpanJob* part, int n,
                                                   BatchOf<M>& batch) noexcept {
  if constexpr (M == Method::adaptive) {
    careful_setup<Arch, SetupNeeds<Arch, M, V>>(
        p, part, n, batch, [&](AdaptiveBatch& b, int v) { classify_lanes<Arch, V, true>(p, b, v); });
  } else {
    careful_setup<Arch, SetupNeeds<Arch, M, V>>(p, part, n, batch, [](SpanBatch&, int) {});
  }
  const Shading<Arch, V> sh(p);
  for (int k = 0; k < n; ++k) {
    const SpanArgs args = args_of(part[k]);
    if (args.count <= 0) continue;
    if (batch.state[k] == kSpanAmbient) {
      shade_ambient<Arch>(p, args);
      continue;
    }
    shade_one<Arch, M, V, false>(sh, args, SpanSetup{batch, k, args.count, args.count - 1, true});
  }
}

// A single span (shade_span, a rasterizer's per-span hook): its setup in one scalar lane (the same IEEE
// operations as a vector lane, so the same bits as in a batch) instead of a vector of lanes for one span.
// Not adaptive (its decisions use estimates whose scalar and vector forms differ). A span that needs the careful
// path takes the batch's (vector lanes, one in use): it is rare, and one instance of that path per kernel
// instead of two keeps the kernel's code, and every build's compile time, smaller.
template <class Arch, Method M, Variant V>
__attribute__((noinline)) void shade_single(const Prepared& p, const SpanJob& job) noexcept {
#if defined(__SSE4_1__)
  if constexpr (M == Method::exact || M == Method::exact_ieee || M == Method::floor) {
    SingleSetup s;
    if (__builtin_expect(setup_single<SetupNeeds<Arch, M, V>>(p, job, s), 1)) {
      const Shading<Arch, V> sh(p);
      shade_ok<Arch, M, V>(sh, args_of(job), s);
      return;
    }
    SpanBatch batch;
    shade_batch_careful<Arch, M, V>(p, &job, 1, batch);
    return;
  }
#endif
  SpanBatch batch;
  if (__builtin_expect(!setup_batch<ScalarArch, SetupNeeds<Arch, M, V>>(p, &job, 1, batch, [](SpanBatch&, int) {}),
                       0)) {
    shade_batch_careful<Arch, M, V>(p, &job, 1, batch);
    return;
  }
  const Shading<Arch, V> sh(p);
  const SpanArgs args = args_of(job);
  shade_ok<Arch, M, V>(sh, args, SpanSetup{batch, 0, args.count, args.count - 1});
}

// Spans [0, n), kBatch at a time: the setup in SIMD lanes across spans, then each span's pixels.
template <class Arch, Method M, Variant V>
__attribute__((noinline)) void shade_batches(const Prepared& p, const SpanJob* jobs, std::int32_t n) noexcept {
  using Needs = SetupNeeds<Arch, M, V>;
  const Shading<Arch, V> sh(p);
  BatchOf<M> batch;
  for (std::int32_t first = 0; first < n; first += kBatch) {
    const int in_batch = n - first < kBatch ? static_cast<int>(n - first) : kBatch;
    const SpanJob* part = jobs + first;
    const auto job = [part](int k) SPANSHADE_LAMBDA_INLINE { return args_of(part[k]); };
    bool common;
    if constexpr (M == Method::adaptive) {
      common = setup_batch<Arch, Needs>(p, part, in_batch, batch,
                                        [&](AdaptiveBatch& b, int v) { classify_lanes<Arch, V, false>(p, b, v); });
      if (common && shade_batch_if_flat<Arch, V>(sh, batch, in_batch, job)) continue;
    } else {
      common = setup_batch<Arch, Needs>(p, part, in_batch, batch, [](SpanBatch&, int) {});
    }
    if (__builtin_expect(common, 1)) {
      shade_batch<Arch, M, V>(sh, batch, in_batch, job);
    } else {
      shade_batch_careful<Arch, M, V>(p, part, in_batch, batch);
    }
  }
}

// One entry of the kernel table. Counts were validated by the caller (shade_span / shade_spans). Only a branch
// here: each path keeps its own stack frame and registers.
template <class Arch, Method M, Variant V>
void span_kernel(const Prepared& p, const SpanJob* jobs, std::int32_t n) noexcept {
  if (__builtin_expect(p.generic_output, 0)) {  // a pass of the colour model: the careful path's loops (emit)
    BatchOf<M> batch;
    for (std::int32_t first = 0; first < n; first += kBatch) {
      shade_batch_careful<Arch, M, V>(p, jobs + first, n - first < kBatch ? int(n - first) : kBatch, batch);
    }
    return;
  }
  if constexpr (M != Method::adaptive) {
    if (n == 1) return shade_single<Arch, M, V>(p, jobs[0]);
  }
  shade_batches<Arch, M, V>(p, jobs, n);
}

#include "triangle_kernel.inl"
#include "adaptive_by_length.inl"

// Method M's row of the table, shaded by method K's kernels.
template <class Arch, Method M, Method K = M>
constexpr void fill_row(detail::KernelTable& t) noexcept {
  const int m = static_cast<int>(M);
  t.fns[m][0] = &span_kernel<Arch, K, Variant::diffuse>;
  t.fns[m][1] = &span_kernel<Arch, K, Variant::specular_int>;
  t.fns[m][2] = &span_kernel<Arch, K, Variant::specular_general>;
  t.fns[m][3] = &span_kernel<Arch, K, Variant::diffuse_one_light>;
  t.fns[m][4] = &span_kernel<Arch, K, Variant::specular_int_one_light>;
  t.fns[m][5] = &span_kernel<Arch, K, Variant::specular_general_one_light>;
  t.triangle_fns[m][0] = &triangle_kernel<Arch, K, Variant::diffuse>;
  t.triangle_fns[m][1] = &triangle_kernel<Arch, K, Variant::specular_int>;
  t.triangle_fns[m][2] = &triangle_kernel<Arch, K, Variant::specular_general>;
  t.triangle_fns[m][3] = &triangle_kernel<Arch, K, Variant::diffuse_one_light>;
  t.triangle_fns[m][4] = &triangle_kernel<Arch, K, Variant::specular_int_one_light>;
  t.triangle_fns[m][5] = &triangle_kernel<Arch, K, Variant::specular_general_one_light>;
}

// The positional kernels of one method row (kernel_table.hpp), for each material and scene.
template <class Arch, Method M, Variant V>
constexpr void fill_positional_cell(detail::KernelTable& t, int row) noexcept {
  const int v = static_cast<int>(V);
  t.positional_fns[row][v][detail::positional_scene(false, false)] = &positional_span_kernel<Arch, M, V, false, false>;
  t.positional_fns[row][v][detail::positional_scene(true, false)] = &positional_span_kernel<Arch, M, V, true, false>;
  t.positional_fns[row][v][detail::positional_scene(false, true)] = &positional_span_kernel<Arch, M, V, false, true>;
  t.positional_fns[row][v][detail::positional_scene(true, true)] = &positional_span_kernel<Arch, M, V, true, true>;
  t.positional_triangle_fns[row][v][detail::positional_scene(false, false)] =
      &positional_triangle_kernel<Arch, M, V, false, false>;
  t.positional_triangle_fns[row][v][detail::positional_scene(true, false)] =
      &positional_triangle_kernel<Arch, M, V, true, false>;
  t.positional_triangle_fns[row][v][detail::positional_scene(false, true)] =
      &positional_triangle_kernel<Arch, M, V, false, true>;
  t.positional_triangle_fns[row][v][detail::positional_scene(true, true)] =
      &positional_triangle_kernel<Arch, M, V, true, true>;
}
// Method M's positional row, shaded by method K's kernels.
template <class Arch, Method M, Method K = M>
constexpr void fill_positional_row(detail::KernelTable& t) noexcept {
  const int row = detail::positional_row(M);
  fill_positional_cell<Arch, K, Variant::diffuse>(t, row);
  fill_positional_cell<Arch, K, Variant::specular_int>(t, row);
  fill_positional_cell<Arch, K, Variant::specular_general>(t, row);
}

// adaptive's span entries by length and its triangle entries by longest row (adaptive_by_length.inl).
template <class Arch, Variant V>
constexpr void route_adaptive_by_length(detail::KernelTable& t) noexcept {
  const int m = static_cast<int>(Method::adaptive), v = static_cast<int>(V);
  t.fns[m][v] = &by_length<&span_kernel<Arch, Method::exact, V>, &span_kernel<Arch, Method::adaptive, V>,
                           kDirectionalFitMinPixels>;
  t.triangle_fns[m][v] = &by_longest_row<&triangle_kernel<Arch, Method::exact, V>,
                                         &triangle_kernel<Arch, Method::adaptive, V>, kTriangleFitMinRow>;
}
template <class Arch, Variant V, bool Local, bool Factors>
constexpr void route_positional_adaptive_by_length(detail::KernelTable& t) noexcept {
  const int row = detail::positional_row(Method::adaptive), v = static_cast<int>(V);
  const int scene = detail::positional_scene(Local, Factors);
  t.positional_fns[row][v][scene] =
      &by_length<&positional_span_kernel<Arch, Method::exact, V, Local, Factors>,
                 &positional_span_kernel<Arch, Method::adaptive, V, Local, Factors>, kPositionalFitMinPixels>;
  t.positional_triangle_fns[row][v][scene] =
      &by_longest_row<&positional_triangle_kernel<Arch, Method::exact, V, Local, Factors>,
                      &positional_triangle_kernel<Arch, Method::adaptive, V, Local, Factors>, kTriangleFitMinRow>;
}
template <class Arch, Variant V>
constexpr void route_positional_cell_by_length(detail::KernelTable& t) noexcept {
  route_positional_adaptive_by_length<Arch, V, false, false>(t);
  route_positional_adaptive_by_length<Arch, V, true, false>(t);
  route_positional_adaptive_by_length<Arch, V, false, true>(t);
  route_positional_adaptive_by_length<Arch, V, true, true>(t);
}
template <class Arch>
constexpr void fill_adaptive_rows_by_length(detail::KernelTable& t) noexcept {
  fill_row<Arch, Method::adaptive>(t);
  fill_positional_row<Arch, Method::adaptive>(t);
  route_adaptive_by_length<Arch, Variant::diffuse>(t);
  route_adaptive_by_length<Arch, Variant::specular_int>(t);
  route_adaptive_by_length<Arch, Variant::specular_general>(t);
  route_adaptive_by_length<Arch, Variant::diffuse_one_light>(t);
  route_adaptive_by_length<Arch, Variant::specular_int_one_light>(t);
  route_adaptive_by_length<Arch, Variant::specular_general_one_light>(t);
  route_positional_cell_by_length<Arch, Variant::diffuse>(t);
  route_positional_cell_by_length<Arch, Variant::specular_int>(t);
  route_positional_cell_by_length<Arch, Variant::specular_general>(t);
}

// The table for one ISA, in Method order.
template <class Arch>
constexpr detail::KernelTable make_table(Isa isa, const char* name) noexcept {
  detail::KernelTable t{isa, name, {}, {}, {}, {}, {0, 0}};
  fill_row<Arch, Method::exact_naive>(t);
  fill_row<Arch, Method::exact>(t);
  fill_row<Arch, Method::exact_ieee>(t);
  fill_row<Arch, Method::gouraud>(t);
  fill_row<Arch, Method::lyon>(t);
  fill_row<Arch, Method::angular>(t);
  fill_row<Arch, Method::bisection>(t);
  fill_row<Arch, Method::floor>(t);
  fill_positional_row<Arch, Method::floor>(t);
  fill_positional_row<Arch, Method::exact_naive>(t);
  fill_positional_row<Arch, Method::exact>(t);
  fill_positional_row<Arch, Method::exact_ieee>(t);
  // On the x86 SIMD ISAs adaptive's decisions cost more than they save, so it shades with exact's kernels there:
  // never slower than exact, and exact's output bit for bit. Directional scenes (Zen 5, docs/EXPERIMENTS.md 18):
  // single calls 0.16-0.82x exact at 2-512 px on avx2, frame geometric means 0.64-0.94x through both entries.
  // Positional ones (Zen 5, docs/EXPERIMENTS.md 20): single shade_span() calls 0.36-0.97x exact at 4-2048 px on
  // avx2 and avx512 (the fit's decision costs a span ~600 instructions there, and shade_spans() must give the
  // same bits, so a batch cannot decide otherwise), for batch gains of 1.02-1.05x on frames. Scalar and NEON
  // keep adaptive's own kernels on spans long enough for them to pay (adaptive_by_length.inl).
#if SPANSHADE_ISA_SIMD && !defined(__aarch64__)
  fill_row<Arch, Method::adaptive, Method::exact>(t);
  fill_positional_row<Arch, Method::adaptive, Method::exact>(t);
#else
  fill_adaptive_rows_by_length<Arch>(t);
  t.adaptive_exact_below[0] = kDirectionalFitMinPixels;
  t.adaptive_exact_below[1] = kPositionalFitMinPixels;
#endif
  return t;
}

}  // namespace spanshade::SPANSHADE_ISA_NS
