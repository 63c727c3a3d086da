// The one error type of the rasterizer library: a message that names the file (or input) and the problem,
// meant to be printed on one line ("teapot.obj: face 12 uses vertex 900, but there are only 529").
#pragma once

#include <stdexcept>
#include <string>

namespace spanshade::raster {

class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Error("<what>: <problem>"), the form every message here takes.
[[noreturn]] void fail(const std::string& what, const std::string& problem);

}  // namespace spanshade::raster
