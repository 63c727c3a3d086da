// Mesh files on which Debian's assimp 5.2.5 kills the whole process: abort() in its triangulation step (a PLY
// with a NaN coordinate; an ASCII PLY with a garbage face line: the loader fans polygons itself), or an
// out-of-bounds read (the import runs in a child process). Each must come back as a clear raster::Error naming
// the file, never a crash.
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
// assimp reads out of bounds (SEGV under ASan) on this binary PLY header: the import runs in a child process
// (raster/import_isolated.hpp), so the crash is reported as an error.
TEST(MeshFuzzRegressions, BinaryPlyThatCrashesTheImporter) {
  expect_clean_error("ply_binary_header_out_of_bounds.ply");
}
// assimp never returns on this ASCII PLY (a NUL run in the header): the child gets 5 s, then it is an error.
TEST(MeshFuzzRegressions, PlyThatHangsTheImporter) { expect_clean_error("ply_importer_hangs.ply"); }

}  // namespace
