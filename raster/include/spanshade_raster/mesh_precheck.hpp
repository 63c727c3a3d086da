// Header checks run before assimp sees a file. assimp sizes its arrays from the counts in a PLY or OFF
// header and the facet count of a binary STL: an absurd count there (a 70-byte OFF file declaring a
// billion faces) makes it allocate gigabytes before it finds the data missing. These checks compare each
// declared count with the least number of bytes the file would need to hold it, so allocation stays
// proportional to the file's real size, and a truncated binary file is reported as truncated.
#pragma once

#include <cstdint>
#include <string>

namespace spanshade::raster {

// `bytes` is the whole file; `ext` its lower-case extension ("ply", "off", "stl"; others pass unchecked).
// Throws Error("<path>: <problem>").
void precheck_mesh_header(const std::string& path, const std::string& ext, const std::string& bytes);

}  // namespace spanshade::raster
