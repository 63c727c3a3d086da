// SpanQueue's out-of-line half (span_queue.h): the shader check and the flush through shade_spans().
#include <spanshade/span_queue.h>

namespace spanshade {

namespace {
// A zero-pixel span shades nothing and can fail only on the shader: the entry points' own shader check.
Status shader_status(const Shader& shader) noexcept {
  Span empty;
  empty.count = 0;
  return shade_span(shader, empty, nullptr, nullptr);
}
}  // namespace

SpanQueue::SpanQueue(const Shader& shader) noexcept
    : shader_(&shader),
      status_(shader_status(shader)),
      limit_(status_ == Status::ok ? static_cast<std::uint32_t>(kMaxSpanPixels) : 0u) {}

Status SpanQueue::refuse(std::int32_t count) const noexcept {
  if (status_ != Status::ok) return status_;
  return count == 0 ? Status::ok : Status::bad_count;
}

Status SpanQueue::flush() noexcept {
  if (status_ != Status::ok) return status_;
  const std::int32_t n = size();
  next_ = jobs_;
  return n > 0 ? shade_spans(*shader_, jobs_, n) : Status::ok;
}

}  // namespace spanshade
