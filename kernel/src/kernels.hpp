// Every span kernel, written once over a lane type and compiled once per ISA by isa_<name>.cpp, which
// defines SPANSHADE_ISA_NS (the namespace that keeps each ISA's code apart) and SPANSHADE_ISA_SIMD.
#pragma once

#ifndef SPANSHADE_ISA_NS
#error "kernels.hpp is included only from isa_*.cpp"
#endif

#include <cmath>
#include <cstdint>

#include "kernel_table.hpp"
#include "ops.hpp"
#include "triangle_state.hpp"

namespace spanshade::SPANSHADE_ISA_NS {
using detail::Variant;
using detail::kIntExponent;
using detail::kOneLight;
using detail::kSpecular;

#include "span_setup.hpp"
#include "shade_tail.hpp"
#include "method_careful.hpp"
#include "method_direct.hpp"
#include "method_gouraud.hpp"
#include "method_slerp.hpp"
#include "method_adaptive.hpp"
#include "method_positional.hpp"

// Method M, specialized for variant V, on one span whose setup is lane s.k of a batch.
template <class Arch, Method M, Variant V>
SPANSHADE_INLINE void shade_one(const Prepared& p, const SpanArgs& args, const SpanSetup& s) noexcept {
  if constexpr (M == Method::exact) {
    shade_exact<Arch, V, false>(p, args, s);
  } else if constexpr (M == Method::exact_ieee) {
    shade_exact<Arch, V, true>(p, args, s);
  } else if constexpr (M == Method::exact_naive) {
    shade_exact_naive<Arch, V>(p, args, s);
  } else if constexpr (M == Method::floor) {
    shade_floor<Arch, V>(p, args, s);
  } else if constexpr (M == Method::lyon) {
    shade_lyon<Arch, V>(p, args, s);
  } else if constexpr (M == Method::gouraud) {
    shade_gouraud<Arch, V>(p, args, s);
  } else {
    bool done = false;
    if constexpr (M == Method::angular) done = shade_angular<Arch, V>(p, args, s);
    if constexpr (M == Method::bisection) done = shade_bisection<Arch, V>(p, args, s);
    if constexpr (M == Method::adaptive) done = shade_adaptive<Arch, V>(p, args, s);
    if (!done) shade_exact<Arch, V, false>(p, args, s);  // the method's own fallback: exact per pixel
  }
}

// Shades the spans in slots [0, n) of a setup batch; job(k) gives slot k's count and outputs.
template <class Arch, Method M, Variant V, class Job>
SPANSHADE_INLINE void shade_batch(const Prepared& p, const SpanBatch& batch, int n, Job&& job) noexcept {
  for (int k = 0; k < n; ++k) {
    const SpanArgs args = job(k);
    if (args.count <= 0) continue;
    if (batch.state[k] == kSpanAmbient) {
      shade_ambient<Arch>(p, args);
      continue;
    }
    const SpanSetup s{batch, k, args.count, args.count - 1};
    shade_one<Arch, M, V>(p, args, s);
  }
}

// adaptive: when every span of the batch is tier 0 (their constants already folded into the dot products),
// run the loop with r = 1 for all of them: one predictable branch per batch (smooth regions give whole
// batches of tier 0) instead of an unpredictable one per span. Bit-identical to the mixed-batch loop.
template <class Arch, Variant V, class Job>
SPANSHADE_INLINE bool shade_batch_if_flat(const Prepared& p, const SpanBatch& batch, int n, Job&& job) noexcept {
  for (int k = 0; k < n; ++k) {
    if (batch.tier[k] != 0) return false;
  }
  for (int k = 0; k < n; ++k) {
    const SpanArgs args = job(k);
    if (args.count <= 0) continue;
    const SpanSetup s{batch, k, args.count, args.count - 1};
    dot_form_loop<Arch, V, RFrom::unit>(p, args, s);
  }
  return true;
}

// One entry of the kernel table: spans [0, n), kBatch at a time: the setup in SIMD lanes across spans,
// then each span's pixels. Counts were validated by the caller (shade_span / shade_spans).
template <class Arch, Method M, Variant V>
void span_kernel(const Prepared& p, const SpanJob* jobs, std::int32_t n) noexcept {
  SpanBatch batch;
  for (std::int32_t first = 0; first < n; first += kBatch) {
    const int in_batch = n - first < kBatch ? static_cast<int>(n - first) : kBatch;
    const auto job = [&](int k) {
      const SpanJob& j = jobs[first + k];
      return SpanArgs{j.span.count, j.span.n0, j.span.dn, j.intensity, j.rgba};
    };
    if constexpr (M == Method::adaptive) {
      setup_batch<Arch>(p, jobs + first, in_batch, batch, [&](SpanBatch& b, int v) { classify_lanes<Arch, V>(p, b, v); });
      if (shade_batch_if_flat<Arch, V>(p, batch, in_batch, job)) continue;
    } else if (in_batch == 1) {
      // A single span (shade_span): the setup in one scalar lane, the same IEEE operations as a vector lane,
      // instead of a whole vector of lanes for one span (measured 3x the instructions of the span's setup).
      setup_batch<ScalarArch>(p, jobs + first, 1, batch, [](SpanBatch&, int) {});
    } else {
      setup_batch<Arch>(p, jobs + first, in_batch, batch, [](SpanBatch&, int) {});
    }
    shade_batch<Arch, M, V>(p, batch, in_batch, job);
  }
}

#include "triangle_kernel.hpp"

template <class Arch, Method M>
constexpr void fill_row(detail::KernelTable& t) noexcept {
  const int m = static_cast<int>(M);
  t.fns[m][0] = &span_kernel<Arch, M, Variant::diffuse>;
  t.fns[m][1] = &span_kernel<Arch, M, Variant::specular_int>;
  t.fns[m][2] = &span_kernel<Arch, M, Variant::specular_general>;
  t.fns[m][3] = &span_kernel<Arch, M, Variant::diffuse_one_light>;
  t.fns[m][4] = &span_kernel<Arch, M, Variant::specular_int_one_light>;
  t.fns[m][5] = &span_kernel<Arch, M, Variant::specular_general_one_light>;
  t.triangle_fns[m][0] = &triangle_kernel<Arch, M, Variant::diffuse>;
  t.triangle_fns[m][1] = &triangle_kernel<Arch, M, Variant::specular_int>;
  t.triangle_fns[m][2] = &triangle_kernel<Arch, M, Variant::specular_general>;
  t.triangle_fns[m][3] = &triangle_kernel<Arch, M, Variant::diffuse_one_light>;
  t.triangle_fns[m][4] = &triangle_kernel<Arch, M, Variant::specular_int_one_light>;
  t.triangle_fns[m][5] = &triangle_kernel<Arch, M, Variant::specular_general_one_light>;
}

// The positional kernels of one method row (kernel_table.hpp), for each material and scene.
template <class Arch, Method M, Variant V>
constexpr void fill_positional_cell(detail::KernelTable& t, int row) noexcept {
  const int v = static_cast<int>(V);
  t.positional_fns[row][v][detail::positional_scene(false, false)] = &positional_span_kernel<Arch, M, V, false, false>;
  t.positional_fns[row][v][detail::positional_scene(true, false)] = &positional_span_kernel<Arch, M, V, true, false>;
  t.positional_fns[row][v][detail::positional_scene(false, true)] = &positional_span_kernel<Arch, M, V, false, true>;
  t.positional_fns[row][v][detail::positional_scene(true, true)] = &positional_span_kernel<Arch, M, V, true, true>;
  t.positional_triangle_fns[row][v][detail::positional_scene(false, false)] = &positional_triangle_kernel<Arch, M, V, false, false>;
  t.positional_triangle_fns[row][v][detail::positional_scene(true, false)] = &positional_triangle_kernel<Arch, M, V, true, false>;
  t.positional_triangle_fns[row][v][detail::positional_scene(false, true)] = &positional_triangle_kernel<Arch, M, V, false, true>;
  t.positional_triangle_fns[row][v][detail::positional_scene(true, true)] = &positional_triangle_kernel<Arch, M, V, true, true>;
}
template <class Arch, Method M>
constexpr void fill_positional_row(detail::KernelTable& t) noexcept {
  const int row = detail::positional_row(M);
  fill_positional_cell<Arch, M, Variant::diffuse>(t, row);
  fill_positional_cell<Arch, M, Variant::specular_int>(t, row);
  fill_positional_cell<Arch, M, Variant::specular_general>(t, row);
}

// The table for one ISA, in Method order.
template <class Arch>
constexpr detail::KernelTable make_table(Isa isa, const char* name) noexcept {
  detail::KernelTable t{isa, name, {}, {}, {}, {}};
  fill_row<Arch, Method::exact_naive>(t);
  fill_row<Arch, Method::exact>(t);
  fill_row<Arch, Method::exact_ieee>(t);
  fill_row<Arch, Method::gouraud>(t);
  fill_row<Arch, Method::lyon>(t);
  fill_row<Arch, Method::angular>(t);
  fill_row<Arch, Method::bisection>(t);
  fill_row<Arch, Method::adaptive>(t);
  fill_row<Arch, Method::floor>(t);
  fill_positional_row<Arch, Method::floor>(t);
  fill_positional_row<Arch, Method::exact_naive>(t);
  fill_positional_row<Arch, Method::exact>(t);
  fill_positional_row<Arch, Method::exact_ieee>(t);
  fill_positional_row<Arch, Method::adaptive>(t);
  return t;
}

}  // namespace spanshade::SPANSHADE_ISA_NS
