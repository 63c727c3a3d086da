// build_mesh(): welding, area weighting, zero-area triangles and cancelling normals never give NaN.
#include <spanshade_raster/error.hpp>
#include <spanshade_raster/mesh.hpp>

#include <glm/geometric.hpp>
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace spanshade::test {
namespace {

using raster::build_mesh;
using raster::RawMesh;

bool finite(const glm::vec3& v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }

TEST(MeshBuild, WeldsRepeatedPositions) {
  // Two triangles of a square with their shared corners repeated (as STL and the teapot's seams do).
  RawMesh raw;
  raw.positions = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 0, 0}, {1, 1, 0}, {0, 1, 0}};
  raw.triangles = {{0, 1, 2}, {3, 4, 5}};
  const raster::Mesh m = build_mesh("square", raw);
  EXPECT_EQ(m.positions.size(), 4u);
  EXPECT_EQ(m.triangles.size(), 2u);
}

TEST(MeshBuild, NormalsAreAreaWeighted) {
  // A vertex shared by a big triangle facing +z and a small one facing +x: area weighting leans to +z
  // in the ratio of the areas (4 : 1).
  RawMesh raw;
  raw.positions = {{0, 0, 0}, {2, 0, 0}, {0, 2, 0}, {0, -1, 0}, {0, 0, 1}};
  raw.triangles = {{0, 1, 2}, {0, 4, 3}};
  const raster::Mesh m = build_mesh("weights", raw);
  const glm::vec3 n = m.normals[0];
  EXPECT_NEAR(n.x / n.z, 0.5f / 2.0f, 1e-6f);
}

TEST(MeshBuild, ZeroAreaTrianglesDroppedNotNaN) {
  RawMesh raw;
  raw.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {2, 0, 0}, {0, 0, 0}};
  // A good triangle, a collinear one, and one with a repeated (welded) corner.
  raw.triangles = {{0, 1, 2}, {0, 1, 3}, {0, 4, 1}};
  const raster::Mesh m = build_mesh("degenerate", raw);
  EXPECT_EQ(m.triangles.size(), 1u);
  EXPECT_EQ(m.dropped_degenerate, 2u);
  EXPECT_EQ(m.positions.size(), 3u);  // the collinear triangle's extra vertex is unused, so removed
  for (const glm::vec3& n : m.normals) EXPECT_TRUE(finite(n));
}

TEST(MeshBuild, CancellingNormalsFallBackToAFace) {
  // Two coincident triangles with opposite winding: the area-weighted sum is zero at every vertex.
  RawMesh raw;
  raw.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  raw.triangles = {{0, 1, 2}, {0, 2, 1}};
  const raster::Mesh m = build_mesh("sheet", raw);
  for (const glm::vec3& n : m.normals) {
    ASSERT_TRUE(finite(n));
    EXPECT_NEAR(std::abs(n.z), 1.0f, 1e-6f);
  }
}

TEST(MeshBuild, BrokenFileNormalsAreReplaced) {
  RawMesh raw;
  raw.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  const float nan = std::numeric_limits<float>::quiet_NaN();
  raw.normals = {{0, 0, 0}, {nan, 0, 0}, {0, 0, 2}};
  raw.triangles = {{0, 1, 2}};
  const raster::Mesh m = build_mesh("normals", raw);
  for (const glm::vec3& n : m.normals) EXPECT_NEAR(glm::distance(n, glm::vec3(0, 0, 1)), 0.0f, 1e-6f);
}

TEST(MeshBuild, Errors) {
  RawMesh raw;
  raw.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  EXPECT_THROW(build_mesh("empty", raw), raster::Error);
  raw.triangles = {{0, 1, 5}};
  EXPECT_THROW(build_mesh("range", raw), raster::Error);
  raw.triangles = {{0, 1, 2}};
  raw.positions[1].y = std::numeric_limits<float>::infinity();
  EXPECT_THROW(build_mesh("inf", raw), raster::Error);
  raw.positions[1] = {2, 0, 0};
  raw.positions[2] = {4, 0, 0};
  try {
    build_mesh("line", raw);
    ADD_FAILURE() << "only degenerate faces accepted";
  } catch (const raster::Error& e) {
    EXPECT_NE(std::string(e.what()).find("line: all 1 faces are degenerate"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace spanshade::test
