// A perspective camera fitted to a mesh, from one of a few fixed named views orbiting it.
#pragma once

#include <spanshade_raster/mesh.hpp>

#include <glm/mat4x4.hpp>

namespace spanshade::raster {

// Fixed views so that benchmark reports name "a few fixed views" per mesh: view k orbits the mesh's
// bounding sphere at azimuth 30 + 90k degrees, elevation 20 degrees (view 3: 50 degrees), y up.
inline constexpr int kViewCount = 4;
struct View {
  int index = 0;  // 0 .. kViewCount-1
};

struct Camera {
  glm::dmat4 view{1.0};        // world -> view space (camera at the origin looking down -z, y up)
  glm::dmat4 projection{1.0};  // view -> clip space (OpenGL conventions, NDC z in [-1, 1])
};

// Frames the mesh's bounding sphere (centre = bounding-box centre) with a 35-degree field of view in the
// narrower image direction, near and far planes just outside the sphere. Throws Error for a bad view index
// or image size.
Camera fit_camera(const Mesh& mesh, View view, int width, int height);

}  // namespace spanshade::raster
