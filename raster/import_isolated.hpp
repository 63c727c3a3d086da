// Runs a mesh importer in a child process, so that a crash inside the third-party importer (Debian's assimp
// 5.2.5 reads out of bounds and abort()s on some malformed files; fuzz_mesh finds them in seconds) becomes
// a clean raster::Error in the caller instead of killing the process. POSIX fork() + a pipe.
#pragma once

#include <spanshade_raster/mesh.hpp>

#include <functional>
#include <string>

namespace spanshade::raster {

// Calls import() in a forked child and returns its RawMesh. A raster::Error thrown by import() is thrown
// again here with its message; a child that dies (signal, abort, any exit but a clean one) gives
// "`path`: malformed mesh: the importer crashed on it (<signal>)", and one that runs past its time limit
// (5 s plus 1 s per 4 MiB of the `bytes` it parses) "... did not finish in time on it".
RawMesh import_isolated(const std::string& path, const std::function<RawMesh()>& import, std::size_t bytes);

}  // namespace spanshade::raster
