#include <spanshade_raster/error.hpp>
#include <spanshade_raster/mesh_set.hpp>
#include <spanshade_raster/procedural.hpp>

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <system_error>

#include <sys/stat.h>

namespace spanshade::raster {
namespace {

bool is_file(const std::string& path) {
  struct stat st {};
  return stat(path.c_str(), &st) == 0 && S_ISREG(st.st_mode);
}

std::string stem(const std::string& file) { return file.substr(0, file.find_last_of('.')); }

bool is_mesh_file(const std::string& file) {
  std::string ext = file.substr(file.find_last_of('.') + 1);
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return char(std::tolower(c)); });
  return file.find('.') != std::string::npos && (ext == "obj" || ext == "off" || ext == "ply" || ext == "stl");
}

}  // namespace

std::vector<MeshSource> default_mesh_set(const std::string& repo_root, const std::string& extra_mesh_dir) {
  std::vector<MeshSource> set;
  // Copies the repository carries (see meshes/README.md).
  for (const char* file : {"teapot.obj", "mushroom.off", "apple.ply", "spider.obj"}) {
    const std::string path = repo_root + "/meshes/" + file;
    if (!is_file(path)) fail(path, "bundled mesh missing from the repository");
    set.push_back({stem(file), path, {}});
  }
  // Opt-in meshes from outside the repository (SPANSHADE_EXTRA_MESH_DIR): every mesh file there, by name,
  // except those whose name the bundled set already has.
  if (!extra_mesh_dir.empty()) {
    std::error_code ec;
    std::vector<std::string> files;
    for (const auto& entry : std::filesystem::directory_iterator(extra_mesh_dir, ec)) {
      const std::string file = entry.path().filename().string();
      if (entry.is_regular_file(ec) && is_mesh_file(file)) files.push_back(file);
    }
    if (ec) fail(extra_mesh_dir, "cannot list the extra mesh directory: " + ec.message());
    std::sort(files.begin(), files.end());
    for (const std::string& file : files) {
      const bool bundled =
          std::any_of(set.begin(), set.end(), [&](const MeshSource& m) { return m.name == stem(file); });
      if (!bundled) set.push_back({stem(file), extra_mesh_dir + "/" + file, {}});
    }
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
