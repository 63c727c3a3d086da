#include <spanshade_raster/error.hpp>
#include <spanshade_raster/mesh_set.hpp>
#include <spanshade_raster/procedural.hpp>

#include <sys/stat.h>

namespace spanshade::raster {
namespace {

bool is_file(const std::string& path) {
  struct stat st {};
  return stat(path.c_str(), &st) == 0 && S_ISREG(st.st_mode);
}

std::string stem(const std::string& file) { return file.substr(0, file.find_last_of('.')); }

}  // namespace

std::vector<MeshSource> default_mesh_set(const std::string& repo_root) {
  std::vector<MeshSource> set;
  // Copies the repository may carry (see meshes/README.md).
  for (const char* file : {"teapot.obj", "mushroom.off", "apple.ply", "spider.obj"}) {
    const std::string path = repo_root + "/meshes/" + file;
    if (!is_file(path)) fail(path, "bundled mesh missing from the repository");
    set.push_back({stem(file), path, {}});
  }
  // Read in place (not copied into the repository): Spot, and the large mug for scaling.
  for (const char* file :
       {"spot_control_mesh.obj", "spot_1k.obj", "spot_1500.obj", "spot_triangulated.obj", "mug.obj"}) {
    const std::string path = repo_root + "/../shared/meshes/" + file;
    if (is_file(path)) set.push_back({stem(file), path, {}});
  }
  for (const char* name : {"sphere-960", "torus-1024", "icosphere-1280"}) set.push_back({name, {}, name});
  return set;
}

MeshSource mesh_source_from_arg(const std::string& arg) {
  const std::string prefix = kProceduralPrefix;
  if (arg.compare(0, prefix.size(), prefix) == 0) {
    const std::string name = arg.substr(prefix.size());
    return {name, {}, name};
  }
  const std::size_t slash = arg.find_last_of('/');
  return {stem(slash == std::string::npos ? arg : arg.substr(slash + 1)), arg, {}};
}

Mesh load_mesh_source(const MeshSource& source) {
  return source.path.empty() ? make_procedural(source.procedural) : load_mesh(source.path);
}

}  // namespace spanshade::raster
