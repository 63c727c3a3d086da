// Mesh files fuzz_mesh found that made Debian's assimp 5.2.5 abort() the whole process in its triangulation
// step (a PLY with a NaN coordinate; an ASCII PLY with a garbage face line). The loader now fans polygons
// itself, so they must come back as a clear raster::Error naming the file, never a crash.
#include <gtest/gtest.h>
#include <spanshade_raster/error.hpp>
#include <spanshade_raster/mesh.hpp>

#include <string>

namespace {

void expect_clean_error(const std::string& name) {
  const std::string path = std::string(SPANSHADE_SOURCE_DIR) + "/tests/data/fuzz_mesh/" + name;
  try {
    (void)spanshade::raster::load_mesh(path);
    FAIL() << path << " loaded, but it has no valid faces";
  } catch (const spanshade::raster::Error& e) {
    EXPECT_NE(std::string(e.what()).find(name), std::string::npos) << "the error names the file: " << e.what();
  }
}

TEST(MeshFuzzRegressions, PlyWithGarbageFaceLine) { expect_clean_error("ply_triangulate_assert.ply"); }
TEST(MeshFuzzRegressions, BinaryPlyWithNanCoordinate) { expect_clean_error("ply_binary_nan_triangulate_assert.ply"); }

}  // namespace
