// The default mesh set for renders and benchmarks: the meshes the repository carries (meshes/), any opt-in
// directory of further meshes (the CMake cache variable SPANSHADE_EXTRA_MESH_DIR, empty by default), and
// procedural meshes.
#pragma once

#include <spanshade_raster/mesh.hpp>

#include <string>
#include <vector>

namespace spanshade::raster {

struct MeshSource {
  std::string name;        // short name: "teapot", "spot_1k", "sphere-960"
  std::string path;        // file to load; empty for a procedural mesh
  std::string procedural;  // make_procedural() name when path is empty
};

// Prefix that selects a procedural mesh on a command line: "procedural:torus-1024".
inline constexpr const char* kProceduralPrefix = "procedural:";

// repo_root is the repository's top directory (the CLI and tests know it as SPANSHADE_SOURCE_DIR).
// Bundled meshes missing from repo_root/meshes are an error (the repository ships them). extra_mesh_dir, if
// not empty, adds every .obj/.off/.ply/.stl file in it (sorted by name; names the bundled set has are skipped);
// a directory that cannot be listed is an error.
std::vector<MeshSource> default_mesh_set(const std::string& repo_root, const std::string& extra_mesh_dir = {});

// A command-line mesh argument: "procedural:NAME" or a file path.
MeshSource mesh_source_from_arg(const std::string& arg);

Mesh load_mesh_source(const MeshSource& source);

}  // namespace spanshade::raster
