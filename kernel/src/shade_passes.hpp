// The passes of the colour model over a call's jobs (shade_passes.cpp), for the entry points.
#pragma once

#include "shader_state.hpp"

namespace spanshade::detail {

void shade_passes(const ShaderState& state, const SpanJob* jobs, std::int32_t n) noexcept;
void shade_passes(const ShaderState& state, const Triangle& tri, const TriangleSpan* spans, std::int32_t n) noexcept;

}  // namespace spanshade::detail
