// What prepare() stores inside the opaque spanshade::Shader, and the kernels' calling convention. Internal:
// nothing here is installed, so any of it may change between versions (the Shader's size and alignment may
// not: see spanshade.h). Tests and tools that need it link spanshade_internal.
#pragma once

#include <cstdint>
#include <new>
#include <type_traits>

#include <spanshade/spanshade.h>

namespace spanshade::detail {

// Constants prepare() derives once per draw call; every kernel reads them.
struct PreparedLight {
  float l[3];  // unit direction to the light (directional)
  float h[3];  // unit half vector (directional light, infinite viewer)
  float kd;    // diffuse * intensity
  float ks;    // specular * intensity
  // Positional scenes (Prepared::positional): Q = pos * (1/w) - (X/w, Y/w, Z/w) for point and spot lights,
  // Q = pos (the unit direction) for directional ones.
  float pos[3];
  float att[3];        // k_c, k_l, k_q (attenuated only)
  float spot_axis[3];  // unit S (spot only)
  float spot_cos;      // cos(cut-off)
  float spot_exponent;
  std::uint8_t positional;  // point or spot
  std::uint8_t attenuated;  // att != {1, 0, 0}
  std::uint8_t spot;        // a cone (cut-off < 180 deg)
};
struct Prepared {
  PreparedLight lights[kMaxLights];
  std::int32_t light_count;
  float ambient;
  float colour[3];  // in the output's byte order (PixelFormat): colour[c] goes to bits 8c
  float top;        // the float output's clamp: 1 (intensity), FLT_MAX (two_terms' unclamped factors)
  // The rgba bits a shading pass keeps from the word already there (a channel pass merging its bytes into
  // the earlier passes' words, ShaderState::passes); 0: a plain store.
  std::uint32_t rgba_keep;
  // A pass with top != 1 or rgba_keep != 0: shaded through the loops that test the outputs per vector (the
  // careful path, emit()), so that the common loops pay nothing for either.
  bool generic_output;
  float exponent;
  std::int32_t int_exponent;  // exponent when it is an integer, else -1
  float tolerance_lsb;        // adaptive's tolerance (denormals flushed to 0 by prepare())
  float d_max;                // adaptive: residual budget d_max (docs/MATH.md §4.3), 0 if adaptive never bisects
  float stop_e0[16];          // adaptive: stop at the first level j with 1 - cos(psi) <= stop_e0[j]
  float budget;               // adaptive: the tolerance in intensity units, less a float32 margin
  float gap_max;              // adaptive: largest direction gap (rad) left for the slerp/Phong and
                              //   end-length terms (docs/MATH.md §3.2, §3.3); beyond it, exact fallback
  bool specular;              // any ks > 0
  bool positional;            // a point or spot light or a local viewer: the positional kernels
  bool local_viewer;
  float eye[3];   // local viewer position
  float view[3];  // infinite viewer: unit direction to the viewer
  Method method;
  Isa isa;
};

// One span as a kernel loop sees it.
struct SpanArgs {
  std::int32_t count;
  const float* n0;
  const float* dn;
  float* intensity;
  std::uint32_t* rgba;
};

using SpanFn = void (*)(const Prepared&, const SpanJob* jobs, std::int32_t n) noexcept;
using TriangleFn = void (*)(const Prepared&, const Triangle& tri, const TriangleSpan* spans, std::int32_t n) noexcept;

inline constexpr std::uint32_t kShaderMagic = 0x5350534Eu;  // "SPSN": set only by a successful prepare()

// One shading of the spans with its own constants, for setups one kernel call cannot shade (spanshade.h, the
// cost of colours): a colour channel of the rgba output, or one of the two_terms factors.
struct ShadingPass {
  Prepared prepared;
  SpanFn fn;
  TriangleFn triangle_fn;
  std::int8_t float_plane;  // which count floats of the float output it writes: -1 none, 0 the first, 1 the next
  bool writes_rgba;         // the packed words themselves (proportional channels: Prepared::colour)
  // A colour channel: its values (the float output, clamp(I_c, 0, 1)) go to this plane of a stack buffer that
  // shade_passes.cpp packs into the words; -1 for the other passes. Spans too long for the buffer merge the
  // channel's bytes into the words instead, with these bits of each word kept (Prepared::rgba_keep).
  std::int8_t rgba_plane;
  std::uint32_t merge_keep;
};
inline constexpr int kMaxPasses = 5;  // two_terms' two factors and three colour channels

// The contents of a Shader's storage.
struct ShaderState {
  Prepared prepared;
  SpanFn fn;
  TriangleFn triangle_fn;
  // shade_span() of a span shorter than short_below: short_fn (adaptive's spans that exact shades; 0 otherwise).
  SpanFn short_fn;
  std::int32_t short_below;
  std::uint32_t magic;  // kShaderMagic once prepare() succeeded; a zeroed Shader is unprepared
  // 0: one kernel call shades everything (prepared, fn). Else these passes do, in order (entry_points.cpp).
  std::int32_t pass_count;
  ShadingPass passes[kMaxPasses];
  std::int8_t channel_plane[3];  // colour channels r, g, b: the plane that holds each
  std::uint8_t channel_byte[3];  // and its byte in the packed word (PixelFormat)
};
static_assert(sizeof(ShaderState) <= sizeof(Shader::storage), "grow kShaderSize (an ABI break)");
static_assert(alignof(ShaderState) <= alignof(Shader), "Shader's alignment must cover ShaderState");
static_assert(std::is_trivially_copyable_v<ShaderState>, "Shaders are copied as bytes");

// Starts a fresh, unprepared state in the storage (prepare() calls it before anything else).
inline ShaderState& reset_state(Shader& s) noexcept { return *new (s.storage) ShaderState{}; }
// The state in a Shader. A Shader is only ever filled by reset_state() and copied as bytes.
inline const ShaderState& state_of(const Shader& s) noexcept {
  return *std::launder(reinterpret_cast<const ShaderState*>(s.storage));
}
inline bool is_prepared(const Shader& s) noexcept {
  const ShaderState& st = state_of(s);
  return st.magic == kShaderMagic && st.fn != nullptr && st.triangle_fn != nullptr;
}

}  // namespace spanshade::detail
