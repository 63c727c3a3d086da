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

namespace spanshade::SPANSHADE_ISA_NS {
using detail::Variant;

#include "span_setup.hpp"
#include "shade_tail.hpp"
#include "method_direct.hpp"
#include "method_gouraud.hpp"
#include "method_slerp.hpp"
#include "method_adaptive.hpp"

// Method M, specialized for variant V, on one span whose setup is lane s.k of a batch.
template <class Arch, Method M, Variant V>
inline void shade_one(const Prepared& p, const SpanArgs& args, const SpanSetup& s) noexcept {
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

// One entry of the kernel table: spans [0, n), kBatch at a time: the setup in SIMD lanes across spans,
// then each span's pixels. Counts were validated by the caller (shade_span / shade_spans).
template <class Arch, Method M, Variant V>
void span_kernel(const Prepared& p, const SpanJob* jobs, std::int32_t n) noexcept {
  SpanBatch batch;
  for (std::int32_t first = 0; first < n; first += kBatch) {
    const int in_batch = n - first < kBatch ? static_cast<int>(n - first) : kBatch;
    if constexpr (M == Method::adaptive) {
      setup_batch<Arch>(p, jobs + first, in_batch, batch, [&](SpanBatch& b, int v) { classify_lanes<Arch, V>(p, b, v); });
    } else {
      setup_batch<Arch>(p, jobs + first, in_batch, batch, [](SpanBatch&, int) {});
    }
    for (int k = 0; k < in_batch; ++k) {
      const SpanJob& job = jobs[first + k];
      if (job.span.count <= 0) continue;
      const SpanArgs args{job.span.count, job.span.n0, job.span.dn, job.intensity, job.rgba};
      if (batch.state[k] == kSpanAmbient) {
        shade_ambient<Arch>(p, args);
        continue;
      }
      const SpanSetup s{batch, k, job.span.count, job.span.count - 1};
      shade_one<Arch, M, V>(p, args, s);
    }
  }
}

template <class Arch, Method M>
constexpr detail::SpanFn kernel_for(Variant v) noexcept {
  return v == Variant::diffuse        ? &span_kernel<Arch, M, Variant::diffuse>
         : v == Variant::specular_int ? &span_kernel<Arch, M, Variant::specular_int>
                                      : &span_kernel<Arch, M, Variant::specular_general>;
}

template <class Arch, Method M>
constexpr void fill_row(detail::SpanFn (&row)[detail::kVariantCount]) noexcept {
  row[0] = kernel_for<Arch, M>(Variant::diffuse);
  row[1] = kernel_for<Arch, M>(Variant::specular_int);
  row[2] = kernel_for<Arch, M>(Variant::specular_general);
}

// The table for one ISA, in Method order.
template <class Arch>
constexpr detail::KernelTable make_table(Isa isa, const char* name) noexcept {
  detail::KernelTable t{isa, name, {}};
  fill_row<Arch, Method::exact_naive>(t.fns[static_cast<int>(Method::exact_naive)]);
  fill_row<Arch, Method::exact>(t.fns[static_cast<int>(Method::exact)]);
  fill_row<Arch, Method::exact_ieee>(t.fns[static_cast<int>(Method::exact_ieee)]);
  fill_row<Arch, Method::gouraud>(t.fns[static_cast<int>(Method::gouraud)]);
  fill_row<Arch, Method::lyon>(t.fns[static_cast<int>(Method::lyon)]);
  fill_row<Arch, Method::angular>(t.fns[static_cast<int>(Method::angular)]);
  fill_row<Arch, Method::bisection>(t.fns[static_cast<int>(Method::bisection)]);
  fill_row<Arch, Method::adaptive>(t.fns[static_cast<int>(Method::adaptive)]);
  fill_row<Arch, Method::floor>(t.fns[static_cast<int>(Method::floor)]);
  return t;
}

}  // namespace spanshade::SPANSHADE_ISA_NS
