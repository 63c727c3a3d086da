// The steps of prepare() (prepare.cpp), one file each: which ISA, each light's constants, adaptive's budget,
// the kernels for the prepared setup, and the passes of the colour model.
#pragma once

#include "shader_state.hpp"

namespace spanshade::detail {

// The ISA a setup asks for (Isa::best: the process default), or why it cannot have it (isa_resolution.cpp).
Status resolve_isa(Isa requested, Isa* out) noexcept;

// Light l of the setup into pl, with the viewer's unit direction `view` (infinite viewer); the status of the
// first thing wrong with it (prepare_lights.cpp).
Status prepare_light(const ShadingSetup& setup, int l, const double view[3], PreparedLight& pl) noexcept;

// adaptive's budget, stop thresholds and gap from p's tolerance and lights (every method: zeroed unless
// adaptive) (adaptive_budget.cpp).
void prepare_adaptive(Method method, Prepared& p) noexcept;

// The span and triangle kernels for the constants p (kernel_select.cpp).
void select_kernels(Method method, const Prepared& p, SpanFn* fn, TriangleFn* triangle_fn) noexcept;
// Where adaptive sends short spans to exact's kernel (adaptive_by_length.inl): that kernel and the length below
// which it does, for shade_span() to call directly; *below = 0 for every other setup.
void select_short_span_kernel(Method method, const Prepared& p, SpanFn* fn, std::int32_t* below) noexcept;

// The colour factors of state.prepared, or the passes a setup needs that one kernel call cannot shade: colour
// channels that are not proportional, two_terms (prepare_passes.cpp). Last: it copies the prepared constants.
void prepare_passes(const ShadingSetup& setup, ShaderState& state) noexcept;

}  // namespace spanshade::detail
