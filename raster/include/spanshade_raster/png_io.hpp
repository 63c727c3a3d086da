// PNG output through libpng (Debian's libpng-dev).
#pragma once

#include <spanshade_raster/shade_frame.hpp>

#include <string>

namespace spanshade::raster {

// Writes an 8-bit RGBA PNG. Throws Error("<path>: <problem>"); a failed write removes what it wrote.
void write_png(const std::string& path, const Image& image);

// Reads an 8-bit RGBA or RGB PNG back (for tests and tools). Throws Error("<path>: <problem>").
Image read_png(const std::string& path);

}  // namespace spanshade::raster
