#include "scene_options.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>

#include <glm/geometric.hpp>
#include <glm/vec4.hpp>

#include "common.hpp"

namespace spanshade::cli {
namespace {

bool parse_vec3(const std::string& text, glm::dvec3* out) {
  std::size_t start = 0;
  for (int k = 0; k < 3; ++k) {
    const std::size_t comma = text.find(',', start);
    const bool last = k == 2;
    if (last != (comma == std::string::npos)) return false;
    float v = 0.0f;
    if (!parse_float(text.substr(start, last ? std::string::npos : comma - start), &v) || !std::isfinite(v))
      return false;
    (*out)[k] = v;
    start = comma + 1;
  }
  return true;
}

std::vector<std::string> split(const std::string& text, char sep) {
  std::vector<std::string> parts;
  std::size_t start = 0;
  for (;;) {
    const std::size_t at = text.find(sep, start);
    parts.push_back(text.substr(start, at == std::string::npos ? std::string::npos : at - start));
    if (at == std::string::npos) return parts;
    start = at + 1;
  }
}

const char* kind_label(LightKind k) { return k == LightKind::point ? "point" : k == LightKind::spot ? "spot" : "dir"; }

}  // namespace

bool SceneSpec::positional() const noexcept {
  if (local_viewer) return true;
  for (const LightSpec& l : lights) {
    if (l.kind != LightKind::directional) return true;
  }
  return false;
}

std::string SceneSpec::lights_label() const {
  if (lights.empty()) return "dir";
  std::string s;
  for (const LightSpec& l : lights) s += (s.empty() ? "" : "+") + std::string(kind_label(l.kind));
  return s;
}

std::string SceneSpec::viewer_label() const { return local_viewer ? "local" : "infinite"; }

bool parse_light(const std::string& text, LightSpec* out, std::string* error) {
  const std::vector<std::string> parts = split(text, ':');
  const std::string usage =
      "--light '" + text + "': expected dir:X,Y,Z, point:X,Y,Z or spot:X,Y,Z:DX,DY,DZ:CUTOFF_DEG:EXPONENT";
  LightSpec l;
  if (parts[0] == "dir" || parts[0] == "point") {
    l.kind = parts[0] == "dir" ? LightKind::directional : LightKind::point;
    if (parts.size() != 2 || !parse_vec3(parts[1], &l.at)) return *error = usage, false;
    if (l.kind == LightKind::directional && !(glm::length(l.at) > 0.0)) {
      return *error = "--light '" + text + "': the direction is zero", false;
    }
  } else if (parts[0] == "spot") {
    l.kind = LightKind::spot;
    if (parts.size() != 5 || !parse_vec3(parts[1], &l.at) || !parse_vec3(parts[2], &l.axis) ||
        !parse_float(parts[3], &l.cutoff_deg) || !parse_float(parts[4], &l.exponent)) {
      return *error = usage, false;
    }
    if (!(glm::length(l.axis) > 0.0)) return *error = "--light '" + text + "': the spot axis is zero", false;
    if (!((l.cutoff_deg >= 0.0f && l.cutoff_deg <= 90.0f) || l.cutoff_deg == 180.0f)) {
      return *error = "--light '" + text + "': CUTOFF_DEG must be in [0, 90] or 180", false;
    }
    if (!(l.exponent >= 0.0f && l.exponent <= kMaxExponent)) {
      return *error = "--light '" + text + "': EXPONENT must be in [0, 4096]", false;
    }
  } else {
    return *error = usage, false;
  }
  *out = l;
  return true;
}

bool parse_scene(const std::vector<std::string>& lights, const std::string* viewer, SceneSpec* out,
                 std::string* error) {
  SceneSpec s;
  if (lights.size() > static_cast<std::size_t>(kMaxLights)) {
    *error = "--light given " + std::to_string(lights.size()) + " times: at most " + std::to_string(kMaxLights);
    return false;
  }
  for (const std::string& text : lights) {
    LightSpec l;
    if (!parse_light(text, &l, error)) return false;
    s.lights.push_back(l);
  }
  if (viewer != nullptr) {
    if (*viewer != "infinite" && *viewer != "local") {
      *error = "--viewer '" + *viewer + "': expected infinite or local";
      return false;
    }
    s.local_viewer = *viewer == "local";
  }
  *out = s;
  return true;
}

void mesh_frame(const std::vector<glm::vec3>& positions, glm::dvec3* centre, double* radius) {
  glm::dvec3 lo(0.0), hi(0.0);
  if (!positions.empty()) lo = hi = glm::dvec3(positions[0]);
  for (const glm::vec3& p : positions) {
    lo = glm::min(lo, glm::dvec3(p));
    hi = glm::max(hi, glm::dvec3(p));
  }
  *centre = 0.5 * (lo + hi);
  double r = 0.0;
  for (const glm::vec3& p : positions) r = std::max(r, glm::length(glm::dvec3(p) - *centre));
  *radius = r > 0.0 ? r : 1.0;
}

void apply_scene(const SceneSpec& scene, const glm::dmat4& view, const glm::dvec3& centre, double radius,
                 ShadingSetup* setup) {
  const auto put = [](float* out, const glm::dvec3& v) {
    for (int k = 0; k < 3; ++k) out[k] = static_cast<float>(v[k]);
  };
  const auto point_to_view = [&](const glm::dvec3& p) {
    return glm::dvec3(view * glm::dvec4(centre + radius * p, 1.0));
  };
  const auto dir_to_view = [&](const glm::dvec3& d) { return glm::dvec3(view * glm::dvec4(d, 0.0)); };
  if (!scene.lights.empty()) {
    setup->light_count = static_cast<std::int32_t>(scene.lights.size());
    for (std::size_t l = 0; l < scene.lights.size(); ++l) {
      const LightSpec& spec = scene.lights[l];
      Light light;
      light.kind = spec.kind;
      light.intensity = 1.0f / static_cast<float>(scene.lights.size());
      if (spec.kind == LightKind::directional) {
        put(light.direction, glm::normalize(dir_to_view(spec.at)));
      } else {
        put(light.position, point_to_view(spec.at));
        put(light.spot_axis, glm::normalize(dir_to_view(spec.axis)));
        light.spot_cutoff_deg = spec.cutoff_deg;
        light.spot_exponent = spec.exponent;
      }
      setup->lights[l] = light;
    }
  }
  setup->viewer.kind = scene.local_viewer ? ViewerKind::local : ViewerKind::infinite;
  for (int k = 0; k < 3; ++k) setup->viewer.position[k] = 0.0f;  // the camera: the view-space origin
}

}  // namespace spanshade::cli
