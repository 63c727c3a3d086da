// Procedural meshes: the embedded default that needs no files, at chosen triangle counts.
// Each generator picks the resolution whose triangle count is nearest the request; normals are analytic.
#pragma once

#include <spanshade_raster/mesh.hpp>

#include <string>

namespace spanshade::raster {

// UV sphere of radius 1: `stacks` rings, 2*stacks slices, 2*slices*(stacks-1) triangles.
Mesh make_sphere(int target_triangles);
// Torus (major radius 1, minor 0.4) with 2v x v quads: 4 v^2 triangles.
Mesh make_torus(int target_triangles);
// Icosahedron subdivided k times onto the unit sphere: 20 * 4^k triangles.
Mesh make_icosphere(int target_triangles);

// "sphere-N", "torus-N" or "icosphere-N" (N = target triangles, 20..4194304). Throws Error otherwise.
Mesh make_procedural(const std::string& name);

// The mesh `spanshade render` draws when no file is given.
inline constexpr const char* kDefaultProcedural = "torus-1024";

}  // namespace spanshade::raster
