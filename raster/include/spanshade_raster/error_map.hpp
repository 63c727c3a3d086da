// Per-pixel error of a shaded frame against float64 standard Phong (spanshade::reference::phong_pixel on the
// same span), its statistics, and a false-colour error map with a legend in LSB.
#pragma once

#include <spanshade_raster/frame.hpp>
#include <spanshade_raster/shade_frame.hpp>

#include <spanshade/spanshade.h>

#include <cstdint>
#include <vector>

namespace spanshade::raster {

// |kernel intensity - reference intensity| * 255 per pixel (LSB); kNoPixel where uncovered.
std::vector<float> error_lsb(const Frame& frame, const ShadedFrame& shaded, const ShadingSetup& setup);

// The same for a frame shaded through shade_triangle() (FrameContext::render): the reference at each visible
// pixel is float64 standard Phong of its triangle's normal field (Frame::plane_triangles, interpolated in
// double at the pixel centre). `intensity` is the frame's width x height float intensities.
std::vector<float> error_lsb_triangles(const Frame& frame, const float* intensity, const ShadingSetup& setup);

struct ErrorStats {
  std::uint64_t pixels = 0;
  double max_lsb = 0.0;
  double mean_lsb = 0.0;
  double p999_lsb = 0.0;  // 99.9th percentile (nearest rank)
};
ErrorStats error_stats(const std::vector<float>& error);

// The legend's top value: the smallest 1, 2 or 5 x 10^k at or above max_lsb (at least 1e-4).
double error_scale(double max_lsb);

// False colour (viridis-like ramp from 0 to scale_lsb, values above it in the top colour; background
// black) with a legend strip below the image: the ramp, tick values and "LSB".
Image error_map_image(const std::vector<float>& error, int width, int height, double scale_lsb);

}  // namespace spanshade::raster
