// Triangle meshes for the rasterizer: positions, one unit normal per vertex, indexed triangles.
//
// load_mesh() reads OBJ, PLY (ASCII and binary, both endiannesses), OFF and STL (ASCII and binary) through
// assimp (Debian's libassimp-dev), then build_mesh() welds by position, drops zero-area triangles and
// computes area-weighted smooth normals where the file has none. Every problem (missing or unreadable
// file, malformed, truncated or empty mesh, NaN/Inf coordinates, out-of-range indices, absurd header
// counts, no faces, only degenerate faces) is thrown as Error with the file's name and the problem.
#pragma once

#include <glm/vec3.hpp>

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace spanshade::raster {

struct Mesh {
  std::string name;  // file name (without directories) or procedural name
  std::vector<glm::vec3> positions;
  std::vector<glm::vec3> normals;      // unit length, one per position
  std::vector<glm::uvec3> triangles;   // indices into positions; every triangle has non-zero area
  std::size_t dropped_degenerate = 0;  // zero-area triangles removed by build_mesh()
};

// Bounds that keep a hostile file from asking for unbounded memory or time.
inline constexpr std::uint64_t kMaxMeshFileBytes = 256ull << 20;
inline constexpr std::size_t kMaxTriangles = 1u << 24;

// Corners as a loader or generator produced them, before welding.
struct RawMesh {
  std::vector<glm::vec3> positions;
  std::vector<glm::vec3> normals;  // empty, or one per position (the file's own normals)
  std::vector<glm::uvec3> triangles;
};

// Validates and finishes a raw mesh (the name goes into error messages):
//  - every coordinate must be finite and every index in range;
//  - vertices are welded by position (by position and normal when the file has normals, so that creases
//    the file shades sharply stay sharp), then triangles whose welded corners repeat or whose area is
//    zero are dropped (counted in dropped_degenerate): they cover no pixel and would only bring 0/0;
//  - normals: the file's where present, finite and non-zero; otherwise the area-weighted sum of the
//    adjacent face normals, normalized; where that sum cancels to zero, the largest adjacent face's normal;
//  - unused vertices are removed.
// Throws Error if nothing is left to draw.
Mesh build_mesh(const std::string& name, const RawMesh& raw);

// Reads a mesh file (format by extension: .obj .ply .off .stl). Throws Error("<path>: <problem>").
Mesh load_mesh(const std::string& path);

}  // namespace spanshade::raster
