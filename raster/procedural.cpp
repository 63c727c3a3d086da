// Procedural meshes with analytic unit normals (no welding needed: the generators share seam vertices).
#include <spanshade_raster/error.hpp>
#include <spanshade_raster/procedural.hpp>

#include <glm/geometric.hpp>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <map>
#include <utility>

namespace spanshade::raster {
namespace {

constexpr double kPi = 3.14159265358979323846;

Mesh finish(const std::string& kind, RawMesh raw) {
  const std::string name = kind + "-" + std::to_string(raw.triangles.size());
  Mesh m = build_mesh(name, raw);
  return m;
}

}  // namespace

Mesh make_sphere(int target_triangles) {
  // 4 s (s - 1) triangles for s stacks: pick the s nearest the target.
  int stacks = 2;
  while (std::abs(4 * (stacks + 1) * stacks - target_triangles) <
         std::abs(4 * stacks * (stacks - 1) - target_triangles)) {
    ++stacks;
  }
  const int slices = 2 * stacks;
  RawMesh raw;
  raw.positions.emplace_back(0.0f, 1.0f, 0.0f);  // north pole
  for (int i = 1; i < stacks; ++i) {
    const double theta = kPi * i / stacks;
    for (int j = 0; j < slices; ++j) {
      const double phi = 2.0 * kPi * j / slices;
      raw.positions.emplace_back(std::sin(theta) * std::cos(phi), std::cos(theta), -std::sin(theta) * std::sin(phi));
    }
  }
  raw.positions.emplace_back(0.0f, -1.0f, 0.0f);  // south pole
  const auto south = static_cast<std::uint32_t>(raw.positions.size() - 1);
  auto ring = [slices](int i, int j) { return static_cast<std::uint32_t>(1 + (i - 1) * slices + (j % slices)); };
  for (int j = 0; j < slices; ++j) {  // counter-clockwise seen from outside
    raw.triangles.emplace_back(0u, ring(1, j), ring(1, j + 1));
    raw.triangles.emplace_back(south, ring(stacks - 1, j + 1), ring(stacks - 1, j));
  }
  for (int i = 1; i + 1 < stacks; ++i) {
    for (int j = 0; j < slices; ++j) {
      raw.triangles.emplace_back(ring(i, j), ring(i + 1, j), ring(i + 1, j + 1));
      raw.triangles.emplace_back(ring(i, j), ring(i + 1, j + 1), ring(i, j + 1));
    }
  }
  raw.normals = raw.positions;  // unit sphere: the normal is the position
  return finish("sphere", std::move(raw));
}

Mesh make_torus(int target_triangles) {
  const int v = std::max(3, static_cast<int>(std::lround(std::sqrt(target_triangles / 4.0))));
  const int u = 2 * v;
  const double major = 1.0, minor = 0.4;
  RawMesh raw;
  for (int i = 0; i < u; ++i) {
    const double a = 2.0 * kPi * i / u;
    for (int j = 0; j < v; ++j) {
      const double b = 2.0 * kPi * j / v;
      const glm::dvec3 n(std::cos(a) * std::cos(b), std::sin(b), -std::sin(a) * std::cos(b));
      const glm::dvec3 centre(major * std::cos(a), 0.0, -major * std::sin(a));
      raw.positions.emplace_back(centre + minor * n);
      raw.normals.emplace_back(n);
    }
  }
  auto at = [u, v](int i, int j) { return static_cast<std::uint32_t>((i % u) * v + (j % v)); };
  for (int i = 0; i < u; ++i) {
    for (int j = 0; j < v; ++j) {
      raw.triangles.emplace_back(at(i, j), at(i + 1, j), at(i + 1, j + 1));
      raw.triangles.emplace_back(at(i, j), at(i + 1, j + 1), at(i, j + 1));
    }
  }
  return finish("torus", std::move(raw));
}

Mesh make_icosphere(int target_triangles) {
  int levels = 0;
  while (levels < 10 && std::abs(20.0 * std::pow(4.0, levels + 1) - target_triangles) <
                            std::abs(20.0 * std::pow(4.0, levels) - target_triangles)) {
    ++levels;
  }
  const double t = (1.0 + std::sqrt(5.0)) / 2.0;
  std::vector<glm::dvec3> p = {{-1, t, 0},  {1, t, 0},  {-1, -t, 0}, {1, -t, 0}, {0, -1, t},  {0, 1, t},
                               {0, -1, -t}, {0, 1, -t}, {t, 0, -1},  {t, 0, 1},  {-t, 0, -1}, {-t, 0, 1}};
  for (glm::dvec3& q : p) q = glm::normalize(q);
  std::vector<glm::uvec3> tris = {{0, 11, 5},  {0, 5, 1},  {0, 1, 7},  {0, 7, 10}, {0, 10, 11}, {1, 5, 9}, {5, 11, 4},
                                  {11, 10, 2}, {10, 7, 6}, {7, 1, 8},  {3, 9, 4},  {3, 4, 2},   {3, 2, 6}, {3, 6, 8},
                                  {3, 8, 9},   {4, 9, 5},  {2, 4, 11}, {6, 2, 10}, {8, 6, 7},   {9, 8, 1}};
  for (int l = 0; l < levels; ++l) {
    std::map<std::pair<std::uint32_t, std::uint32_t>, std::uint32_t> midpoint;
    auto mid = [&](std::uint32_t a, std::uint32_t b) {
      const auto key = std::minmax(a, b);
      const auto found = midpoint.find(key);
      if (found != midpoint.end()) return found->second;
      p.push_back(glm::normalize(p[a] + p[b]));
      const auto id = static_cast<std::uint32_t>(p.size() - 1);
      midpoint.emplace(key, id);
      return id;
    };
    std::vector<glm::uvec3> next;
    for (const glm::uvec3& f : tris) {
      const std::uint32_t ab = mid(f.x, f.y), bc = mid(f.y, f.z), ca = mid(f.z, f.x);
      next.insert(next.end(), {{f.x, ab, ca}, {f.y, bc, ab}, {f.z, ca, bc}, {ab, bc, ca}});
    }
    tris = std::move(next);
  }
  RawMesh raw;
  for (const glm::dvec3& q : p) raw.positions.emplace_back(q);
  raw.normals = raw.positions;
  raw.triangles = std::move(tris);
  return finish("icosphere", std::move(raw));
}

Mesh make_procedural(const std::string& name) {
  const std::size_t dash = name.rfind('-');
  const std::string kind = dash == std::string::npos ? name : name.substr(0, dash);
  long long n = -1;
  if (dash != std::string::npos && dash + 1 < name.size() && name.size() - dash <= 8) {
    char* end = nullptr;
    n = std::strtoll(name.c_str() + dash + 1, &end, 10);
    if (*end != '\0') n = -1;
  }
  if (n < 20 || n > 4194304) {
    fail(name, "not a procedural mesh (expected sphere-N, torus-N or icosphere-N with N in 20..4194304)");
  }
  if (kind == "sphere") return make_sphere(static_cast<int>(n));
  if (kind == "torus") return make_torus(static_cast<int>(n));
  if (kind == "icosphere") return make_icosphere(static_cast<int>(n));
  fail(name, "unknown procedural mesh '" + kind + "' (expected sphere, torus or icosphere)");
}

}  // namespace spanshade::raster
