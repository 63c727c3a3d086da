// The span capture (internal to raster/): the same setup, bands and depth pass as FrameContext::render(),
// recording each drawn triangle's spans and depth-visible runs instead of shading them.
#pragma once

#include <spanshade_raster/frame.hpp>
#include <spanshade_raster/frame_context.hpp>

namespace spanshade::raster::detail {

Frame capture(const Scene& scene, int width, int height, int threads);

}  // namespace spanshade::raster::detail
