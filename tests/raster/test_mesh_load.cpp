// Loading real and generated meshes in every supported format: triangle and vertex counts after welding,
// unit normals that point outwards, the bundled meshes and the opt-in extra mesh directory.
#include <spanshade_raster/mesh.hpp>
#include <spanshade_raster/mesh_set.hpp>
#include <spanshade_raster/procedural.hpp>

#include <glm/geometric.hpp>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "mesh_files.hpp"

namespace spanshade::test {
namespace {

using raster::Mesh;

void expect_unit_normals(const Mesh& m) {
  ASSERT_EQ(m.normals.size(), m.positions.size()) << m.name;
  for (std::size_t i = 0; i < m.normals.size(); ++i) {
    ASSERT_NEAR(glm::length(m.normals[i]), 1.0f, 1e-5f) << m.name << " vertex " << i;
  }
}

// Every normal of the unit cube points away from its centre.
void expect_cube(const Mesh& m, std::size_t vertices) {
  EXPECT_EQ(m.triangles.size(), 12u) << m.name;
  EXPECT_EQ(m.positions.size(), vertices) << m.name;
  EXPECT_EQ(m.dropped_degenerate, 0u) << m.name;
  expect_unit_normals(m);
  for (std::size_t i = 0; i < m.positions.size(); ++i) {
    EXPECT_GT(glm::dot(m.normals[i], m.positions[i] - glm::vec3(0.5f)), 0.1f) << m.name << " vertex " << i;
  }
}

TEST(MeshLoad, ObjQuadsGroupsMissingMtllib) {
  TempDir dir;
  expect_cube(raster::load_mesh(dir.write("cube.obj", cube_obj_quads())), 8);
}

TEST(MeshLoad, ObjPentagonIsFanTriangulated) {
  TempDir dir;
  std::string s;
  for (int k = 0; k < 5; ++k)
    s += "v " + std::to_string(std::cos(k * 1.2566)) + " " + std::to_string(std::sin(k * 1.2566)) + " 0\n";
  const Mesh m = raster::load_mesh(dir.write("pentagon.obj", s + "f 1 2 3 4 5\n"));
  EXPECT_EQ(m.triangles.size(), 3u);
  EXPECT_EQ(m.positions.size(), 5u);
  for (const glm::vec3& n : m.normals) EXPECT_NEAR(n.z, 1.0f, 1e-6f);
}

TEST(MeshLoad, ObjNormalsOnlyAndNegativeIndices) {
  TempDir dir;
  // The file's single normal is zero: every vertex falls back to the computed, welded one.
  expect_cube(raster::load_mesh(dir.write("rel_vn.obj", cube_obj_relative(false))), 8);
}

TEST(MeshLoad, ObjTexcoordsNormalsAndNegativeIndices) {
  TempDir dir;
  expect_cube(raster::load_mesh(dir.write("rel_vtvn.obj", cube_obj_relative(true))), 8);
}

TEST(MeshLoad, ObjFileNormalsAreKept) {
  TempDir dir;
  const Mesh m = raster::load_mesh(dir.write("tri.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nvn 0 0.6 0.8\nf 1//1 2//1 3//1\n"));
  ASSERT_EQ(m.normals.size(), 3u);
  for (const glm::vec3& n : m.normals) EXPECT_NEAR(glm::distance(n, glm::vec3(0.0f, 0.6f, 0.8f)), 0.0f, 1e-6f);
}

TEST(MeshLoad, PlyAscii) {
  TempDir dir;
  expect_cube(raster::load_mesh(dir.write("cube.ply", cube_ply_ascii())), 8);
}

TEST(MeshLoad, PlyBinaryLittleEndian) {
  TempDir dir;
  expect_cube(raster::load_mesh(dir.write("cube_le.ply", cube_ply_binary(false))), 8);
}

TEST(MeshLoad, PlyBinaryBigEndian) {
  TempDir dir;
  expect_cube(raster::load_mesh(dir.write("cube_be.ply", cube_ply_binary(true))), 8);
}

TEST(MeshLoad, Off) {
  TempDir dir;
  expect_cube(raster::load_mesh(dir.write("cube.off", cube_off())), 8);
}

TEST(MeshLoad, StlAsciiIsWelded) {
  TempDir dir;
  expect_cube(raster::load_mesh(dir.write("cube.stl", cube_stl_ascii())), 8);
}

TEST(MeshLoad, StlBinaryIsWelded) {
  TempDir dir;
  expect_cube(raster::load_mesh(dir.write("cube_bin.stl", cube_stl_binary())), 8);
}

TEST(MeshLoad, UpperCaseExtension) {
  TempDir dir;
  expect_cube(raster::load_mesh(dir.write("CUBE.OFF", cube_off())), 8);
}

// The repository's meshes and any opt-in extra ones (SPANSHADE_EXTRA_MESH_DIR), with their known counts
// (after welding).
TEST(MeshLoad, DefaultMeshSet) {
  const auto set = raster::default_mesh_set(SPANSHADE_SOURCE_DIR, SPANSHADE_EXTRA_MESH_DIR);
  bool saw_teapot = false;
  for (const raster::MeshSource& source : set) {
    const Mesh m = raster::load_mesh_source(source);
    SCOPED_TRACE(source.name);
    EXPECT_GT(m.triangles.size(), 300u);
    expect_unit_normals(m);
    if (source.name == "teapot") {
      saw_teapot = true;
      EXPECT_EQ(m.triangles.size(), 992u);
      EXPECT_EQ(m.positions.size(), 529u);  // 792 in the file, welded at the patch seams
    }
    if (source.name == "spider") {
      EXPECT_EQ(m.dropped_degenerate, 56u);
    }
    if (source.name == "mushroom") {
      EXPECT_EQ(m.triangles.size(), 448u);
    }
    if (source.name == "apple") {
      EXPECT_EQ(m.triangles.size(), 1704u);
    }
    if (source.name == "spot_1k") {
      EXPECT_EQ(m.triangles.size(), 1000u);
    }
  }
  EXPECT_TRUE(saw_teapot);
}

// An extra mesh directory adds its mesh files by name, skips names the bundled set has and other files, and
// one that cannot be listed is an error, not an empty set.
TEST(MeshLoad, ExtraMeshDirectory) {
  TempDir dir;
  dir.write("b_cube.off", cube_off());
  dir.write("a_cube.OFF", cube_off());
  dir.write("teapot.obj", cube_off());  // a bundled name: the repository's teapot stays
  dir.write("notes.txt", "not a mesh");
  const auto bundled = raster::default_mesh_set(SPANSHADE_SOURCE_DIR);
  const auto set = raster::default_mesh_set(SPANSHADE_SOURCE_DIR, dir.path());
  ASSERT_EQ(set.size(), bundled.size() + 2);
  std::vector<std::string> names;
  for (const auto& m : set) names.push_back(m.name);
  EXPECT_EQ(std::count(names.begin(), names.end(), "teapot"), 1);
  const auto a = std::find(names.begin(), names.end(), "a_cube"), b = std::find(names.begin(), names.end(), "b_cube");
  ASSERT_NE(a, names.end());
  ASSERT_NE(b, names.end());
  EXPECT_LT(a, b);
  for (const auto& m : set) {
    if (m.name == "teapot") {
      EXPECT_EQ(m.path, std::string(SPANSHADE_SOURCE_DIR) + "/meshes/teapot.obj");
    }
  }
  EXPECT_THROW(raster::default_mesh_set(SPANSHADE_SOURCE_DIR, dir.path() + "/missing"), std::exception);
}

TEST(MeshLoad, ProceduralCountsInPaperRange) {
  for (const char* name : {"sphere-300", "sphere-960", "sphere-1500", "torus-300", "torus-1024", "torus-1500",
                           "icosphere-320", "icosphere-1280"}) {
    const Mesh m = raster::make_procedural(name);
    SCOPED_TRACE(name);
    EXPECT_GE(m.triangles.size(), 280u);
    EXPECT_LE(m.triangles.size(), 1600u);
    EXPECT_EQ(m.dropped_degenerate, 0u);
    expect_unit_normals(m);
    // Closed surfaces: every edge is shared by exactly two triangles (Euler: V - E + F = 2 or 0).
    const long long v = static_cast<long long>(m.positions.size()), f = static_cast<long long>(m.triangles.size());
    const long long euler = v - 3 * f / 2 + f;
    EXPECT_EQ(euler, std::string(name).rfind("torus", 0) == 0 ? 0 : 2);
  }
  // Sphere normals are radial.
  const Mesh s = raster::make_sphere(960);
  EXPECT_EQ(s.triangles.size(), 960u);
  for (std::size_t i = 0; i < s.positions.size(); ++i) EXPECT_NEAR(glm::dot(s.normals[i], s.positions[i]), 1.0f, 1e-5f);
}

}  // namespace
}  // namespace spanshade::test
