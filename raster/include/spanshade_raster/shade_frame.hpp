// Shading a rasterized frame with the kernel, through its public API only (spanshade::shade_spans).
#pragma once

#include <spanshade_raster/frame.hpp>

#include <spanshade/spanshade.h>

#include <cstdint>
#include <vector>

namespace spanshade::raster {

// Packed pixels as the kernel writes them: r | g << 8 | b << 16 | a << 24.
struct Image {
  int width = 0;
  int height = 0;
  std::vector<std::uint32_t> rgba;
};

inline constexpr std::uint32_t kBackground = 0xff2a2222u;  // dark grey-blue, opaque
inline constexpr float kNoPixel = -1.0f;                   // intensity where no triangle covers the pixel

struct ShadedFrame {
  Image image;
  std::vector<float> intensity;  // the kernel's float intensity per pixel, kNoPixel where uncovered
};

// Shades each visible run of the frame as one kernel span (a row's runs as one shade_spans batch).
// Rows are split across `threads`; the result does not depend on the count. Throws Error if the kernel
// rejects a span.
ShadedFrame shade_frame(const Frame& frame, const Shader& shader, int threads = 1);

}  // namespace spanshade::raster
