#include <spanshade_raster/camera.hpp>
#include <spanshade_raster/error.hpp>

#include <glm/geometric.hpp>
#include <glm/gtc/matrix_transform.hpp>

#include <algorithm>
#include <cmath>

namespace spanshade::raster {

Camera fit_camera(const Mesh& mesh, View view, int width, int height) {
  if (view.index < 0 || view.index >= kViewCount) {
    fail("view " + std::to_string(view.index), "no such view (expected 0.." + std::to_string(kViewCount - 1) + ")");
  }
  if (width < 1 || height < 1) fail("image size", "width and height must be positive");
  if (mesh.positions.empty()) fail(mesh.name, "the mesh has no vertices");

  glm::dvec3 lo(mesh.positions[0]), hi(mesh.positions[0]);
  for (const glm::vec3& p : mesh.positions) {
    lo = glm::min(lo, glm::dvec3(p));
    hi = glm::max(hi, glm::dvec3(p));
  }
  const glm::dvec3 centre = 0.5 * (lo + hi);
  double radius = 0.0;
  for (const glm::vec3& p : mesh.positions) radius = std::max(radius, glm::length(glm::dvec3(p) - centre));
  if (!(radius > 0.0)) radius = 1.0;

  const double kPi = 3.14159265358979323846;
  const double azimuth = (30.0 + 90.0 * view.index) * kPi / 180.0;
  const double elevation = (view.index == 3 ? 50.0 : 20.0) * kPi / 180.0;
  const glm::dvec3 dir(std::cos(elevation) * std::sin(azimuth), std::sin(elevation),
                       std::cos(elevation) * std::cos(azimuth));

  const double fovy = 35.0 * kPi / 180.0;
  const double aspect = static_cast<double>(width) / height;
  // Half-angle of the narrower direction decides how far back the sphere fits.
  const double half = std::min(fovy / 2.0, std::atan(std::tan(fovy / 2.0) * aspect));
  const double distance = radius / std::sin(half) * 1.02;
  Camera cam;
  cam.view = glm::lookAt(centre + distance * dir, centre, glm::dvec3(0.0, 1.0, 0.0));
  const double near_plane = std::max(distance - 1.01 * radius, distance * 1e-3);
  const double far_plane = distance + 1.01 * radius;
  cam.projection = glm::perspective(fovy, aspect, near_plane, far_plane);
  return cam;
}

}  // namespace spanshade::raster
