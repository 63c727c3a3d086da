// libFuzzer harness for mesh loading (raster/: assimp + the header prechecks + build_mesh). The first byte
// picks what is fuzzed:
//   - a mesh file: the rest of the input is written to a temporary .obj/.ply/.off/.stl file and read with
//     load_mesh(), exactly as the CLI reads a user's file;
//   - build_mesh() directly: the rest becomes a RawMesh (any floats, any indices).
// Every problem must come back as raster::Error (any other exception escapes and libFuzzer reports it),
// and an accepted mesh must keep mesh.hpp's promises: finite positions, one unit normal per position,
// indices in range, no zero-area triangle. Memory is bounded by -rss_limit_mb (scripts/fuzz.sh).
#include <fuzzer/FuzzedDataProvider.h>
#include <spanshade_raster/error.hpp>
#include <spanshade_raster/mesh.hpp>

#include <glm/geometric.hpp>

#include <unistd.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>

namespace {

using spanshade::raster::Mesh;
using spanshade::raster::RawMesh;

[[noreturn]] void fail(const char* check) {
  std::fprintf(stderr, "fuzz_mesh: check failed: %s\n", check);
  std::abort();
}

bool finite(const glm::vec3& v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }

void check_mesh(const Mesh& m) {
  if (m.triangles.empty()) fail("an accepted mesh has triangles");
  if (m.normals.size() != m.positions.size()) fail("one normal per position");
  for (const glm::vec3& p : m.positions) {
    if (!finite(p)) fail("positions are finite");
  }
  for (const glm::vec3& n : m.normals) {
    if (!finite(n) || std::abs(glm::length(n) - 1.0f) > 1e-3f) fail("normals have unit length");
  }
  for (const glm::uvec3& t : m.triangles) {
    if (t.x >= m.positions.size() || t.y >= m.positions.size() || t.z >= m.positions.size()) fail("index in range");
    if (t.x == t.y || t.y == t.z || t.x == t.z) fail("no triangle repeats a corner");
  }
}

// A per-process temporary file, reused for every input.
const std::string& temp_base() {
  static const std::string base = "/tmp/spanshade_fuzz_mesh." + std::to_string(getpid());
  return base;
}

void fuzz_file(const std::uint8_t* data, std::size_t size, const char* ext) {
  const std::string path = temp_base() + "." + ext;
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (f == nullptr) fail("temporary file");
  if (size > 0 && std::fwrite(data, 1, size, f) != size) fail("temporary file write");
  std::fclose(f);
  try {
    check_mesh(spanshade::raster::load_mesh(path));
  } catch (const spanshade::raster::Error& e) {
    if (std::strlen(e.what()) == 0) fail("errors carry a message");
  }
  std::remove(path.c_str());
}

float fuzz_float(FuzzedDataProvider& fdp) {
  if (fdp.ConsumeIntegralInRange<int>(0, 7) == 0) {
    const auto bits = fdp.ConsumeIntegral<std::uint32_t>();
    float v;
    std::memcpy(&v, &bits, sizeof v);
    return v;
  }
  return fdp.ConsumeFloatingPointInRange<float>(-4.0f, 4.0f);
}

void fuzz_build(FuzzedDataProvider& fdp) {
  RawMesh raw;
  const std::size_t n = fdp.ConsumeIntegralInRange<std::size_t>(0, 64);
  const bool with_normals = fdp.ConsumeBool();
  for (std::size_t i = 0; i < n; ++i) {
    raw.positions.emplace_back(fuzz_float(fdp), fuzz_float(fdp), fuzz_float(fdp));
    if (with_normals) raw.normals.emplace_back(fuzz_float(fdp), fuzz_float(fdp), fuzz_float(fdp));
  }
  const std::size_t t = fdp.ConsumeIntegralInRange<std::size_t>(0, 96);
  for (std::size_t i = 0; i < t; ++i) {
    const auto index = [&] { return fdp.ConsumeIntegralInRange<unsigned>(0, static_cast<unsigned>(n + 1)); };
    raw.triangles.emplace_back(index(), index(), index());
  }
  try {
    check_mesh(spanshade::raster::build_mesh("fuzz", raw));
  } catch (const spanshade::raster::Error& e) {
    if (std::strlen(e.what()) == 0) fail("errors carry a message");
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  static const char* const kExt[] = {"obj", "ply", "off", "stl"};
  const unsigned mode = data[0] % 5;
  if (mode < 4) {
    fuzz_file(data + 1, size - 1, kExt[mode]);
  } else {
    FuzzedDataProvider fdp(data + 1, size - 1);
    fuzz_build(fdp);
  }
  return 0;
}
