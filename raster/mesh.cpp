// load_mesh(): file checks, header prechecks, assimp import, then build_mesh().
// assimp (Debian's libassimp-dev) reads every format the project needs, so no parser is hand-written here;
// what is written here is only the checking assimp leaves to its caller.
#include <spanshade_raster/error.hpp>
#include <spanshade_raster/mesh.hpp>
#include <spanshade_raster/mesh_precheck.hpp>

#include "import_isolated.hpp"

#include <assimp/DefaultLogger.hpp>
#include <assimp/Importer.hpp>
#include <assimp/LogStream.hpp>
#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <sys/stat.h>

#include <cctype>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <memory>
#include <mutex>

namespace spanshade::raster {
namespace {

std::string extension_of(const std::string& path) {
  const std::size_t slash = path.find_last_of('/');
  const std::size_t dot = path.find_last_of('.');
  if (dot == std::string::npos || (slash != std::string::npos && dot < slash)) return {};
  std::string ext = path.substr(dot + 1);
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return ext;
}

std::string base_name(const std::string& path) {
  const std::size_t slash = path.find_last_of('/');
  return slash == std::string::npos ? path : path.substr(slash + 1);
}

std::string read_whole_file(const std::string& path) {
  struct stat st {};
  if (stat(path.c_str(), &st) != 0) fail(path, std::string("cannot open: ") + std::strerror(errno));
  if (S_ISDIR(st.st_mode)) fail(path, "cannot read: it is a directory");
  if (!S_ISREG(st.st_mode)) fail(path, "cannot read: not a regular file");
  if (static_cast<std::uint64_t>(st.st_size) > kMaxMeshFileBytes) {
    fail(path, "file is " + std::to_string(st.st_size) + " bytes, more than the limit of " +
                   std::to_string(kMaxMeshFileBytes));
  }
  std::unique_ptr<std::FILE, int (*)(std::FILE*)> f(std::fopen(path.c_str(), "rb"), &std::fclose);
  if (!f) fail(path, std::string("cannot open: ") + std::strerror(errno));
  std::string bytes(static_cast<std::size_t>(st.st_size), '\0');
  if (!bytes.empty() && std::fread(&bytes[0], 1, bytes.size(), f.get()) != bytes.size()) {
    fail(path,
         std::string("cannot read: ") + (std::ferror(f.get()) ? std::strerror(errno) : "file shrank while reading"));
  }
  if (bytes.empty()) fail(path, "the file is empty");
  return bytes;
}

// assimp reports some data errors only in its log and then carries on with a patched value (the OFF loader
// clamps an out-of-range vertex index to the last vertex). Those are errors here: this stream keeps the
// first logged "out of range" message. Other logged errors (a missing mtllib) are harmless and ignored.
class RangeErrorStream : public Assimp::LogStream {
 public:
  explicit RangeErrorStream(std::string* first) : first_(first) {}
  void write(const char* message) override {
    if (first_->empty() && std::strstr(message, "out of range") != nullptr) {
      std::string m(message);
      const std::size_t colon = m.find(": ");  // drop assimp's "Error, T0: " prefix
      if (colon != std::string::npos) m = m.substr(colon + 2);
      while (!m.empty() && (m.back() == '\n' || m.back() == '\r')) m.pop_back();
      *first_ = m;
    }
  }

 private:
  std::string* first_;
};

// assimp's logger is process-global: imports take turns.
std::mutex& import_mutex() {
  static std::mutex m;
  return m;
}

RawMesh import_with_assimp(const std::string& path, const std::string& ext, const std::string& bytes) {
  std::lock_guard<std::mutex> lock(import_mutex());
  std::string range_error;
  Assimp::DefaultLogger::create("", Assimp::Logger::NORMAL, 0);
  Assimp::DefaultLogger::get()->attachStream(new RangeErrorStream(&range_error), Assimp::Logger::Err);
  struct KillLogger {
    ~KillLogger() { Assimp::DefaultLogger::kill(); }  // also deletes the attached stream
  } kill_logger;

  Assimp::Importer importer;
  // Validate indices; no normal generation (build_mesh() welds first). Polygons are fanned below rather than
  // by aiProcess_Triangulate: Debian's assimp 5.2.5 asserts (abort()) in that step on some malformed PLY files
  // (a NaN coordinate, a garbage face line: tests/data/fuzz_mesh/), which would kill the process.
  const aiScene* scene =
      importer.ReadFileFromMemory(bytes.data(), bytes.size(), aiProcess_ValidateDataStructure, ext.c_str());
  if (!range_error.empty()) fail(path, "malformed mesh: " + range_error);
  if (scene == nullptr) {
    std::string why = importer.GetErrorString();
    if (why.find("mNumMeshes is 0") != std::string::npos) why = "no mesh data found";
    if (why.find("contains no faces") != std::string::npos || why.find("no valid faces") != std::string::npos) {
      why = "the mesh has no faces";
    }
    fail(path, "cannot read mesh: " + why);
  }

  RawMesh raw;
  // STL normals are per facet (flat): smooth ones are computed instead. OBJ and PLY normals are kept.
  bool has_normals = ext != "stl";
  std::size_t triangles = 0;
  constexpr unsigned kSurfaces = aiPrimitiveType_TRIANGLE | aiPrimitiveType_POLYGON;
  for (unsigned m = 0; m < scene->mNumMeshes; ++m) {
    const aiMesh* mesh = scene->mMeshes[m];
    if (mesh->mPrimitiveTypes & kSurfaces) {
      has_normals = has_normals && mesh->HasNormals();
      for (unsigned f = 0; f < mesh->mNumFaces; ++f) {
        if (mesh->mFaces[f].mNumIndices >= 3) triangles += mesh->mFaces[f].mNumIndices - 2;
      }
    }
  }
  if (triangles > kMaxTriangles) {
    fail(path, std::to_string(triangles) + " faces, more than the limit of " + std::to_string(kMaxTriangles));
  }
  // Node transforms are not applied: OBJ, PLY, OFF and STL carry none (assimp's nodes are identities).
  for (unsigned m = 0; m < scene->mNumMeshes; ++m) {
    const aiMesh* mesh = scene->mMeshes[m];
    if (!(mesh->mPrimitiveTypes & kSurfaces)) continue;  // points and lines draw nothing
    const auto base = static_cast<std::uint32_t>(raw.positions.size());
    for (unsigned v = 0; v < mesh->mNumVertices; ++v) {
      const aiVector3D& p = mesh->mVertices[v];
      raw.positions.emplace_back(p.x, p.y, p.z);
      if (has_normals) raw.normals.emplace_back(mesh->mNormals[v].x, mesh->mNormals[v].y, mesh->mNormals[v].z);
    }
    for (unsigned f = 0; f < mesh->mNumFaces; ++f) {
      // A polygon with k corners is the fan of k - 2 triangles (points and lines draw nothing).
      const aiFace& face = mesh->mFaces[f];
      for (unsigned c = 2; c < face.mNumIndices; ++c) {
        raw.triangles.emplace_back(base + face.mIndices[0], base + face.mIndices[c - 1], base + face.mIndices[c]);
      }
    }
  }
  return raw;
}

}  // namespace

Mesh load_mesh(const std::string& path) {
  const std::string ext = extension_of(path);
  if (ext != "obj" && ext != "ply" && ext != "off" && ext != "stl") {
    fail(path, "unsupported mesh format '" + (ext.empty() ? std::string("(no extension)") : "." + ext) +
                   "' (expected .obj, .ply, .off or .stl)");
  }
  const std::string bytes = read_whole_file(path);
  precheck_mesh_header(path, ext, bytes);
  // In a child process: assimp 5.2.5 crashes on some malformed files, which must be an error, not a crash.
  const RawMesh raw = import_isolated(
      path, [&] { return import_with_assimp(path, ext, bytes); }, bytes.size());
  Mesh mesh = build_mesh(path, raw);
  mesh.name = base_name(path);
  return mesh;
}

}  // namespace spanshade::raster
