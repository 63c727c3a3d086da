// The per-pixel loops of the rasterizer in SIMD (internal to raster/): the depth test and the visibility
// test against the triangle-id buffer, for AVX-512 and AVX2 with a scalar version for the other ISAs. Every
// version computes pixel i's depth as z0 + float(i) * dz (multiply, then add: never fused) and compares with
// `<`, so all make the same decisions and an image does not depend on the ISA that rasterized it.
#pragma once

#include <spanshade/spanshade.h>

#include <cstddef>
#include <cstdint>

namespace spanshade::raster::detail {

inline constexpr std::uint32_t kNoTriangle = 0xffffffffu;

struct DepthOps {
  // Pixels [0, count) of a span: where z0 + float(i) dz < depth[i], stores that depth and `id`.
  void (*depth_id)(float* depth, std::uint32_t* ids, int count, float z0, float dz, std::uint32_t id);
  // Pixels i0 .. i0 + n - 1 of a span (n <= 64; depth points at pixel i0): where nearer, stores the depth.
  // Returns the pixels that passed, bit k for pixel i0 + k.
  std::uint64_t (*depth_test64)(float* depth, int n, int i0, float z0, float dz);
  // Bit k set where ids[k] == id, for k < n <= 64.
  std::uint64_t (*match64)(const std::uint32_t* ids, int n, std::uint32_t id);
  // p[0 .. n) = v (the background colour of a band: a million pixels a frame at 1024x1024).
  void (*fill32)(std::uint32_t* p, std::size_t n, std::uint32_t v);
};

// The loops for `isa` (scalar for scalar and sse41, or when the SIMD version is not compiled or supported).
const DepthOps& depth_ops(Isa isa);

// Calls emit(x, count) for each maximal run of set bits; chunks of 64 pixels are fed in order through add()
// and runs that continue across a chunk boundary are joined.
class RunBuilder {
 public:
  template <class Emit>
  void add(std::uint64_t mask, int x_base, Emit&& emit) {
    while (mask != 0) {
      const int s = __builtin_ctzll(mask);
      const std::uint64_t rest = ~(mask >> s);
      const int len = rest == 0 ? 64 - s : __builtin_ctzll(rest);
      const int start = x_base + s;
      if (count_ > 0 && x_ + count_ == start) {
        count_ += len;
      } else {
        if (count_ > 0) emit(x_, count_);
        x_ = start;
        count_ = len;
      }
      mask = s + len >= 64 ? 0 : mask & ~((std::uint64_t{1} << (s + len)) - 1);
    }
  }
  template <class Emit>
  void finish(Emit&& emit) {
    if (count_ > 0) emit(x_, count_);
    count_ = 0;
  }

 private:
  int x_ = 0, count_ = 0;
};

}  // namespace spanshade::raster::detail
