// The shading entry points, one rule for all (spanshade.h): check the Shader and every count first, then shade
// (in one kernel call, or in the passes of the colour model); a bad argument shades nothing. And span_between, which
// makes the Span they take from its two end normals.
#include <cmath>

#include "shade_passes.hpp"

namespace spanshade {

Span span_between(std::int32_t count, const float na[3], const float nb[3]) noexcept {
  Span s;
  s.count = count;
  // In double: nb - na of floats near FLT_MAX overflows float (dn.x = -inf), and one rounding of the step is
  // more accurate than three. If the step itself is beyond float range (count 2, ends of opposite sign near
  // FLT_MAX), both normals are halved: the same directions, which is all that shading uses.
  const double steps = count > 1 ? double(count - 1) : 0.0;
  double dn[3];
  int halve = 0;
  for (int k = 0; k < 3; ++k) {
    dn[k] = steps > 0.0 ? (double(nb[k]) - double(na[k])) / steps : 0.0;
    if (std::fabs(dn[k]) > 0x1.fffffep127 && std::isfinite(dn[k])) halve = 1;
  }
  for (int k = 0; k < 3; ++k) {
    s.n0[k] = static_cast<float>(std::ldexp(double(na[k]), -halve));
    s.dn[k] = static_cast<float>(std::ldexp(dn[k], -halve));
  }
  return s;
}

Status shade_span(const Shader& shader, const Span& span, float* intensity, std::uint32_t* rgba) noexcept {
  if (!detail::is_prepared(shader)) return Status::bad_shader;
  if (span.count < 0 || span.count > kMaxSpanPixels) return Status::bad_count;
  if (span.count == 0) return Status::ok;
  const SpanJob job{span, intensity, rgba};
  const detail::ShaderState& state = detail::state_of(shader);
  if (__builtin_expect(state.pass_count != 0, 0)) {
    detail::shade_passes(state, &job, 1);
  } else {
    // adaptive's short spans straight to exact's kernel, which the row's kernel would route them to anyway.
    (span.count < state.short_below ? state.short_fn : state.fn)(state.prepared, &job, 1);
  }
  return Status::ok;
}

Status shade_spans(const Shader& shader, const SpanJob* jobs, std::int32_t n) noexcept {
  if (!detail::is_prepared(shader)) return Status::bad_shader;
  if (n <= 0) return Status::ok;
  if (jobs == nullptr) return Status::null_argument;
  // Every count first (the failure rule of every entry point: a bad job shades no job).
  for (std::int32_t k = 0; k < n; ++k) {
    if (jobs[k].span.count < 0 || jobs[k].span.count > kMaxSpanPixels) return Status::bad_count;
  }
  const detail::ShaderState& state = detail::state_of(shader);
  if (__builtin_expect(state.pass_count != 0, 0)) {
    detail::shade_passes(state, jobs, n);
  } else {
    state.fn(state.prepared, jobs, n);
  }
  return Status::ok;
}

Status shade_triangle(const Shader& shader, const Triangle& tri, const TriangleSpan* spans, std::int32_t n) noexcept {
  if (!detail::is_prepared(shader)) return Status::bad_shader;
  if (n <= 0) return Status::ok;
  if (spans == nullptr) return Status::null_argument;
  // Every count first: the triangle's setup is shared by its spans, so a bad one shades none of them.
  for (std::int32_t k = 0; k < n; ++k) {
    if (spans[k].count < 0 || spans[k].count > kMaxSpanPixels) return Status::bad_count;
  }
  const detail::ShaderState& state = detail::state_of(shader);
  if (__builtin_expect(state.pass_count != 0, 0)) {
    detail::shade_passes(state, tri, spans, n);
  } else {
    state.triangle_fn(state.prepared, tri, spans, n);
  }
  return Status::ok;
}

}  // namespace spanshade
