// spanshade::SpanQueue: the batched entry point for rasterizers that call a hook once per span.
//
// Hosts whose pixel shader is a per-span hook (drawSpan(x, y, x2) with the interpolants at hand, no triangle
// begin/end, often called from several threads) cannot hand shade_spans() a batch themselves. A SpanQueue
// collects the spans one push() at a time and shades them through shade_spans() kCapacity at a time, so a
// per-span hook gets the batched kernels' per-span cost instead of shade_span()'s.
//
//   thread_local-or-per-worker:  spanshade::SpanQueue queue(shader);
//   in the hook:                 queue.push(span, intensity_row + x0, rgba_row + x0);
//   at the end of the frame:     queue.flush();   // also done by the destructor
//
// Deferred writes: a pushed span's pixels are written when the queue is flushed (when it is full, on flush(),
// on destruction), not by push(). Its output pointers must stay valid until then, and a host that reads its
// colour buffer back (blending, a later pass) must flush() first. Spans are shaded in push order, so a pixel
// covered by several pushed spans ends with the last one's value, as with immediate shade_span() calls.
// The output is bit for bit that of shade_span() on each span.
//
// Threads: a SpanQueue belongs to one thread at a time (it is not synchronized); use one per thread. The
// Shader it shades with is immutable and may be shared by every thread's queue. The Shader must outlive the
// queue and must not be prepared again while spans are queued.
//
// Errors follow the library's rule: validate first, write nothing. push() checks the span (count in
// [0, kMaxSpanPixels]) and the shader; a span it refuses is not queued and nothing is written for it (spans
// pushed before it stay queued). A queue built on a Shader that prepare() did not fill refuses every push
// with bad_shader. Because every queued span was checked, a flush cannot fail.
#ifndef SPANSHADE_SPAN_QUEUE_H
#define SPANSHADE_SPAN_QUEUE_H

#include <spanshade/spanshade.h>

#include <cstdint>

namespace spanshade {

class SpanQueue {
 public:
  // Spans per batch: a few of the kernels' setup batches (16 spans), so a flush amortizes its call, and
  // small enough (3 KiB) for one queue per thread on the stack.
  static constexpr std::int32_t kCapacity = 64;

  // Checks the shader once (it is immutable while spans are queued). Never fails: see push().
  SPANSHADE_API explicit SpanQueue(const Shader& shader) noexcept;
  // Shades what is still queued.
  ~SpanQueue() { flush(); }
  SpanQueue(const SpanQueue&) = delete;
  SpanQueue& operator=(const SpanQueue&) = delete;

  // Queues one span whose pixel i goes to intensity[i] (two_terms: and intensity[count + i]) and rgba[i]
  // (either may be null), and shades the
  // whole queue when it is full. ok, bad_count (count < 0 or > kMaxSpanPixels) or bad_shader; a refused span
  // is not queued. count == 0 queues nothing.
  Status push(const Span& span, float* intensity, std::uint32_t* rgba) noexcept {
    // One unsigned compare on the hot path: count - 1 < limit_ holds for 1 <= count <= kMaxSpanPixels on a
    // prepared shader (limit_ is 0 on an unprepared one); refuse() sorts out everything else.
    if (static_cast<std::uint32_t>(span.count) - 1u >= limit_) return refuse(span.count);
    next_->span = span;
    next_->intensity = intensity;
    next_->rgba = rgba;
    if (++next_ == jobs_ + kCapacity) flush();
    return Status::ok;
  }

  // Shades every queued span now (in push order) and empties the queue. ok, or bad_shader for a queue
  // built on an unprepared Shader (which never holds a span).
  SPANSHADE_API Status flush() noexcept;

  std::int32_t size() const noexcept { return static_cast<std::int32_t>(next_ - jobs_); }  // queued, not shaded

 private:
  SPANSHADE_API Status refuse(std::int32_t count) const noexcept;  // push()'s status for a span it does not queue

  const Shader* shader_;
  Status status_;          // the shader's: ok, or why every push is refused
  std::uint32_t limit_;    // kMaxSpanPixels, or 0 for an unprepared shader
  SpanJob* next_ = jobs_;  // where the next push goes
  SpanJob jobs_[kCapacity];
};

}  // namespace spanshade

#endif  // SPANSHADE_SPAN_QUEUE_H
