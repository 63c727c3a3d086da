// The scene options of `render` and `bench`: --light dir:X,Y,Z | point:X,Y,Z | spot:X,Y,Z:DX,DY,DZ:CUTOFF_DEG:EXPONENT
// (repeatable, up to kMaxLights) and --viewer infinite|local. Positions and directions are given in the mesh's
// normalized frame, the one the camera frames: its bounding sphere's centre at the origin, its radius 1, the
// mesh's own axes; they are moved to view space, where the kernels shade, with the camera of each view.
#pragma once

#include <spanshade/spanshade.h>

#include <string>
#include <vector>

#include <glm/mat4x4.hpp>
#include <glm/vec3.hpp>
#include <glm/vec3.hpp>

namespace spanshade::cli {

struct LightSpec {
  LightKind kind = LightKind::directional;
  glm::dvec3 at{0.0, 0.0, 1.0};     // direction (dir) or position (point, spot), mesh frame
  glm::dvec3 axis{0.0, 0.0, -1.0};  // spot axis, mesh frame
  float cutoff_deg = 45.0f, exponent = 0.0f;
};

struct SceneSpec {
  std::vector<LightSpec> lights;  // empty: the tools' default light (directional, along the view axis)
  bool local_viewer = false;
  bool positional() const noexcept;
  std::string lights_label() const;  // "dir", "point", "point+point+spot" (the bench JSON field `lights`)
  std::string viewer_label() const;  // "infinite" or "local"
};

// One --light value; false and a message on error.
bool parse_light(const std::string& text, LightSpec* out, std::string* error);
// Every --light and the --viewer value of a command line.
bool parse_scene(const std::vector<std::string>& lights, const std::string* viewer, SceneSpec* out, std::string* error);

// The mesh's normalized frame as the camera frames it (raster::fit_camera): bounding-box centre, bounding radius.
void mesh_frame(const std::vector<glm::vec3>& positions, glm::dvec3* centre, double* radius);

// Puts the scene's lights and viewer into setup, in view space: world = centre + radius * p (mesh frame), then the
// camera's view matrix. Each light gets intensity 1 / count; the local viewer is the camera (the view-space origin).
void apply_scene(const SceneSpec& scene, const glm::dmat4& view, const glm::dvec3& centre, double radius,
                 ShadingSetup* setup);

}  // namespace spanshade::cli
