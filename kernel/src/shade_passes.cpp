// Running the passes of a setup one kernel call cannot shade (ShaderState::passes; prepare_passes.cpp): each
// pass over every job, on copies of the jobs (kChunk at a time, on the stack) that point each output where that
// pass writes it. The colour channels shade with the common loops into planes of a stack buffer, a group of
// spans at a time, and are then packed into the words; a span longer than the buffer merges each channel's
// bytes into its words instead (the careful path's loops, emit()). A span's output depends only on that span.
#include <cstring>

#include "shade_passes.hpp"

namespace spanshade::detail {
namespace {

constexpr int kChunk = 64;
constexpr std::int32_t kPlanePixels = 1024;  // per colour plane: 12 KB of stack for three

std::int32_t count_of(const SpanJob& j) noexcept { return j.span.count; }
std::int32_t count_of(const TriangleSpan& s) noexcept { return s.count; }

// The passes that write the float output and the proportional rgba (their outputs go straight to the job's).
template <class Job, class Run>
void direct_passes(const ShaderState& state, const Job* jobs, std::int32_t n, Run&& run) noexcept {
  Job chunk[kChunk];
  for (int k = 0; k < state.pass_count; ++k) {
    const ShadingPass& pass = state.passes[k];
    if (pass.rgba_plane >= 0) continue;
    for (std::int32_t first = 0; first < n; first += kChunk) {
      const int in_chunk = n - first < kChunk ? int(n - first) : kChunk;
      int used = 0;
      bool as_given = true;  // every job of the chunk unchanged: shade the caller's array itself
      for (int i = 0; i < in_chunk; ++i) {
        Job j = jobs[first + i];
        const bool floats = pass.float_plane >= 0 && j.intensity != nullptr;
        j.intensity = floats ? j.intensity + pass.float_plane * count_of(j) : nullptr;
        if (!pass.writes_rgba) j.rgba = nullptr;
        as_given = as_given && j.intensity == jobs[first + i].intensity && j.rgba == jobs[first + i].rgba &&
                   (j.intensity != nullptr || j.rgba != nullptr);
        if (j.intensity != nullptr || j.rgba != nullptr) chunk[used++] = j;
      }
      if (as_given) {
        run(pass.prepared, pass, jobs + first, in_chunk);
      } else if (used > 0) {
        run(pass.prepared, pass, chunk, used);
      }
    }
  }
}

// Channel values x in [0, 1] to the packed word, alpha 255: 255 x + 2^23 rounds to the nearest integer (ties to
// even) and leaves it in the low mantissa bits, as rgba_of() does (the library has no FP contraction: the same
// two roundings on every ISA, so exact-ieee's words are the same everywhere too).
std::uint32_t byte_of(float x) noexcept {
  const float rounded = x * 255.0f + 0x1p23f;
  std::uint32_t bits;
  std::memcpy(&bits, &rounded, sizeof bits);
  return bits & 0xFFu;
}

void pack(const ShaderState& state, const float* const planes[3], std::int32_t count, std::uint32_t* out) noexcept {
  const float* r = planes[state.channel_plane[0]];
  const float* g = planes[state.channel_plane[1]];
  const float* b = planes[state.channel_plane[2]];
  const unsigned rs = 8u * state.channel_byte[0], gs = 8u * state.channel_byte[1], bs = 8u * state.channel_byte[2];
  for (std::int32_t i = 0; i < count; ++i) {
    out[i] = 0xFF000000u | byte_of(r[i]) << rs | byte_of(g[i]) << gs | byte_of(b[i]) << bs;
  }
}

template <class Job, class Run>
void channel_passes(const ShaderState& state, const Job* jobs, std::int32_t n, Run&& run) noexcept {
  alignas(64) float planes[3][kPlanePixels];
  Job group[kChunk];  // the jobs with their rgba taken out (in rgba[]); each pass points intensity at its plane
  std::uint32_t* rgba[kChunk];
  std::int32_t at[kChunk];
  int used = 0;
  std::int32_t filled = 0;
  const auto flush = [&] {
    for (int k = 0; k < state.pass_count; ++k) {
      const ShadingPass& pass = state.passes[k];
      if (pass.rgba_plane < 0) continue;
      for (int j = 0; j < used; ++j) group[j].intensity = planes[pass.rgba_plane] + at[j];
      run(pass.prepared, pass, group, used);
    }
    for (int j = 0; j < used; ++j) {
      const float* const p[3] = {planes[0] + at[j], planes[1] + at[j], planes[2] + at[j]};
      pack(state, p, count_of(group[j]), rgba[j]);
    }
    used = 0;
    filled = 0;
  };
  for (std::int32_t i = 0; i < n; ++i) {
    const std::int32_t count = count_of(jobs[i]);
    if (jobs[i].rgba == nullptr || count <= 0) continue;
    if (count > kPlanePixels) {  // too long for the planes: each channel merges its bytes into the words
      for (int k = 0; k < state.pass_count; ++k) {
        const ShadingPass& pass = state.passes[k];
        if (pass.rgba_plane < 0) continue;
        Prepared merging = pass.prepared;
        merging.rgba_keep = pass.merge_keep;
        merging.generic_output = merging.rgba_keep != 0;
        Job j = jobs[i];
        j.intensity = nullptr;
        run(merging, pass, &j, 1);
      }
      continue;
    }
    if (used == kChunk || filled + count > kPlanePixels) flush();
    group[used] = jobs[i];
    group[used].rgba = nullptr;
    rgba[used] = jobs[i].rgba;
    at[used++] = filled;
    filled += count;
  }
  if (used > 0) flush();
}

template <class Job, class Run>
void all_passes(const ShaderState& state, const Job* jobs, std::int32_t n, Run&& run) noexcept {
  direct_passes(state, jobs, n, run);
  if (state.passes[state.pass_count - 1].rgba_plane >= 0) channel_passes(state, jobs, n, run);
}

}  // namespace

void shade_passes(const ShaderState& state, const SpanJob* jobs, std::int32_t n) noexcept {
  all_passes(state, jobs, n,
             [](const Prepared& p, const ShadingPass& pass, const SpanJob* j, int m) { pass.fn(p, j, m); });
}

void shade_passes(const ShaderState& state, const Triangle& tri, const TriangleSpan* spans, std::int32_t n) noexcept {
  all_passes(state, spans, n, [&tri](const Prepared& p, const ShadingPass& pass, const TriangleSpan* s, int m) {
    pass.triangle_fn(p, tri, s, m);
  });
}

}  // namespace spanshade::detail
