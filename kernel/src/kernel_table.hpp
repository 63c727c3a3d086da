// The table of span kernels one ISA translation unit exports, and how prepare() indexes it.
// Shared by dispatch.cpp and every isa_*.cpp; it holds only types and constants, no code, so
// nothing in it can be compiled with one ISA's flags and run on another.
#pragma once

#include "shader_state.hpp"

namespace spanshade::detail {

// Which specialization of a method: the specular term left out, or kept with an integer exponent
// (repeated squaring) or a general one (exp/log); each for any number of lights, or for exactly one (the
// light loops compiled out: one light is the common case).
enum class Variant : int {
  diffuse = 0,
  specular_int = 1,
  specular_general = 2,
  diffuse_one_light = 3,
  specular_int_one_light = 4,
  specular_general_one_light = 5,
};
inline constexpr int kVariantCount = 6;
inline constexpr int kOneLightVariants = 3;  // variant v + kOneLightVariants is v for one light
template <Variant V>
inline constexpr bool kSpecular = static_cast<int>(V) % kOneLightVariants != 0;
template <Variant V>
inline constexpr bool kIntExponent = static_cast<int>(V) % kOneLightVariants == 1;
template <Variant V>
inline constexpr bool kOneLight = static_cast<int>(V) >= kOneLightVariants;

// Positional scenes (point or spot lights, a local viewer; method_positional.inl): a row per method that
// shades them, a column per material (Variant diffuse, specular_int, specular_general: the light count is a
// loop bound there, each pixel already does far more than the loop costs) and per scene: infinite or local
// viewer, with or without light factors (attenuation, spot cones), so a scene pays only for what it has.
inline constexpr int kPositionalRows = 5;  // floor, exact-naive, exact, exact-ieee, adaptive
inline constexpr int kPositionalScenes = 4;
constexpr int positional_row(Method m) noexcept {
  switch (m) {
    case Method::floor: return 0;
    case Method::exact_naive: return 1;
    case Method::exact_ieee: return 3;
    case Method::adaptive: return 4;
    default: return 2;  // exact
  }
}
inline constexpr int positional_scene(bool local_viewer, bool factors) noexcept {
  return (local_viewer ? 1 : 0) + (factors ? 2 : 0);
}

struct KernelTable {
  Isa isa;
  const char* name;
  SpanFn fns[kMethodCount][kVariantCount];
  TriangleFn triangle_fns[kMethodCount][kVariantCount];
  SpanFn positional_fns[kPositionalRows][kOneLightVariants][kPositionalScenes];
  TriangleFn positional_triangle_fns[kPositionalRows][kOneLightVariants][kPositionalScenes];
  // adaptive's cost model (adaptive_by_length.inl): spans shorter than these go to exact's kernel, in directional
  // and positional scenes; 0 where adaptive's row holds exact's kernels anyway. shade_span() reads them to call
  // exact's kernel straight away (the batch entries route inside the row's kernel).
  std::int32_t adaptive_exact_below[2];
};

// Defined in isa_<name>.cpp; only the ones in SPANSHADE_ISAS are built (SPANSHADE_HAVE_<NAME> says which).
extern const KernelTable kScalarTable;
extern const KernelTable kSse41Table;
extern const KernelTable kAvx2Table;
extern const KernelTable kAvx512Table;
extern const KernelTable kNeonTable;

// Bounds the kernels rely on.
inline constexpr int kMaxLevel = 13;  // bisection depth cap: 8192 segments (docs/MATH.md §4.6)

}  // namespace spanshade::detail
