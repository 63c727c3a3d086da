// build_mesh(): validation, welding, degenerate removal and area-weighted smooth normals.
#include <spanshade_raster/error.hpp>
#include <spanshade_raster/mesh.hpp>

#include <glm/geometric.hpp>
#include <glm/vec3.hpp>

#include <cmath>
#include <cstring>
#include <map>
#include <tuple>

namespace spanshade::raster {

void fail(const std::string& what, const std::string& problem) { throw Error(what + ": " + problem); }

namespace {

bool finite(const glm::vec3& v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }

// Exact bit pattern of a vector: welding merges only identical positions (the teapot's patch seams and the
// mug's UV-seam splits repeat positions exactly). +0 and -0 are one position.
using Key = std::tuple<std::uint32_t, std::uint32_t, std::uint32_t, std::uint32_t, std::uint32_t, std::uint32_t>;
std::uint32_t bits(float f) {
  if (f == 0.0f) f = 0.0f;
  std::uint32_t u;
  std::memcpy(&u, &f, sizeof u);
  return u;
}

// Twice the triangle's area times its unit normal, in double so that small, far-from-origin triangles
// keep their area.
glm::dvec3 area_normal(const glm::vec3& a, const glm::vec3& b, const glm::vec3& c) {
  return glm::cross(glm::dvec3(b) - glm::dvec3(a), glm::dvec3(c) - glm::dvec3(a));
}

}  // namespace

Mesh build_mesh(const std::string& name, const RawMesh& raw) {
  if (raw.triangles.empty()) fail(name, "the mesh has no faces");
  if (raw.triangles.size() > kMaxTriangles) {
    fail(name,
         std::to_string(raw.triangles.size()) + " triangles, more than the limit of " + std::to_string(kMaxTriangles));
  }
  for (std::size_t i = 0; i < raw.positions.size(); ++i) {
    if (!finite(raw.positions[i])) fail(name, "vertex " + std::to_string(i) + " has a NaN or infinite coordinate");
  }
  for (std::size_t t = 0; t < raw.triangles.size(); ++t) {
    for (int k = 0; k < 3; ++k) {
      if (raw.triangles[t][k] >= raw.positions.size()) {
        fail(name, "face " + std::to_string(t) + " uses vertex " + std::to_string(raw.triangles[t][k]) +
                       ", but there are only " + std::to_string(raw.positions.size()));
      }
    }
  }
  // The file's normals count only if every one is usable; a few broken ones are replaced per vertex below.
  const bool file_normals = !raw.normals.empty() && raw.normals.size() == raw.positions.size();

  // Weld: one index per distinct position (and normal, when the file has them).
  std::map<Key, std::uint32_t> index_of;
  std::vector<std::uint32_t> remap(raw.positions.size());
  std::vector<glm::vec3> positions, given_normals;
  for (std::size_t i = 0; i < raw.positions.size(); ++i) {
    const glm::vec3& p = raw.positions[i];
    const glm::vec3 n = file_normals ? raw.normals[i] : glm::vec3(0.0f);
    const Key key{bits(p.x), bits(p.y), bits(p.z), bits(n.x), bits(n.y), bits(n.z)};
    const auto found = index_of.emplace(key, static_cast<std::uint32_t>(positions.size()));
    if (found.second) {
      positions.push_back(p);
      given_normals.push_back(n);
    }
    remap[i] = found.first->second;
  }

  // Drop zero-area triangles (repeated corners after welding, or collinear corners).
  Mesh mesh;
  mesh.name = name;
  std::vector<glm::uvec3> kept;
  std::vector<glm::dvec3> face_normal;  // area-weighted (|cross| = 2 area)
  kept.reserve(raw.triangles.size());
  for (const glm::uvec3& t : raw.triangles) {
    const glm::uvec3 w(remap[t.x], remap[t.y], remap[t.z]);
    const glm::dvec3 an = area_normal(positions[w.x], positions[w.y], positions[w.z]);
    if (w.x == w.y || w.y == w.z || w.x == w.z || glm::dot(an, an) == 0.0 || !std::isfinite(glm::dot(an, an))) {
      ++mesh.dropped_degenerate;
      continue;
    }
    kept.push_back(w);
    face_normal.push_back(an);
  }
  if (kept.empty()) {
    fail(name, "all " + std::to_string(raw.triangles.size()) + " faces are degenerate (zero area)");
  }

  // Area-weighted vertex normals, and each vertex's largest face as the fallback where the sum cancels.
  std::vector<glm::dvec3> sum(positions.size(), glm::dvec3(0.0));
  std::vector<glm::dvec3> largest(positions.size(), glm::dvec3(0.0));
  for (std::size_t f = 0; f < kept.size(); ++f) {
    for (int k = 0; k < 3; ++k) {
      const std::uint32_t v = kept[f][k];
      sum[v] += face_normal[f];
      if (glm::dot(face_normal[f], face_normal[f]) > glm::dot(largest[v], largest[v])) largest[v] = face_normal[f];
    }
  }

  // Compact: keep only vertices some kept triangle uses.
  std::vector<std::uint32_t> compact(positions.size(), UINT32_MAX);
  for (glm::uvec3& t : kept) {
    for (int k = 0; k < 3; ++k) {
      std::uint32_t& v = t[k];
      if (compact[v] == UINT32_MAX) {
        compact[v] = static_cast<std::uint32_t>(mesh.positions.size());
        mesh.positions.push_back(positions[v]);
        const glm::dvec3 given(given_normals[v]);
        const double given_len2 = glm::dot(given, given);
        glm::dvec3 n;
        if (file_normals && std::isfinite(given_len2) && given_len2 > 1e-30) {
          n = given;
        } else if (glm::dot(sum[v], sum[v]) > 0.0 && std::isfinite(glm::dot(sum[v], sum[v]))) {
          n = sum[v];
        } else {
          n = largest[v];  // non-zero: v belongs to at least one kept (non-degenerate) triangle
        }
        mesh.normals.push_back(glm::vec3(glm::normalize(n)));
      }
      v = compact[v];
    }
  }
  mesh.triangles = std::move(kept);
  return mesh;
}

}  // namespace spanshade::raster
