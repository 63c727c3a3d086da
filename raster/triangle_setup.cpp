#include "triangle_setup.hpp"

#include <glm/geometric.hpp>

#include <algorithm>
#include <tuple>
#include <utility>

namespace spanshade::raster::detail {
namespace {

// Guard band in NDC units: |x|, |y| <= kGuard w keeps screen coordinates within 4.5 image sides of the
// viewport (below 2^17 px for the largest image), where a float still resolves 1/64 px. Only triangles
// reaching beyond it are clipped against it; the viewport itself is scissored per row, exactly.
constexpr float kGuard = 8.0f;

enum : std::uint32_t {
  kNear = 1u << 0,
  kFar = 1u << 1,
  kGuardLeft = 1u << 2,
  kGuardRight = 1u << 3,
  kGuardBottom = 1u << 4,
  kGuardTop = 1u << 5,
  kLeft = 1u << 6,
  kRight = 1u << 7,
  kBottom = 1u << 8,
  kTop = 1u << 9,
};
constexpr std::uint32_t kClipPlanes = kNear | kFar | kGuardLeft | kGuardRight | kGuardBottom | kGuardTop;
constexpr std::uint32_t kRejectPlanes = kNear | kFar | kLeft | kRight | kBottom | kTop;

// Plane k of kClipPlanes as dot(p, plane) >= 0 inside.
glm::vec4 clip_plane(int bit) {
  switch (bit) {
    case 0: return {0.0f, 0.0f, 1.0f, 1.0f};      // z >= -w
    case 1: return {0.0f, 0.0f, -1.0f, 1.0f};     // z <= w
    case 2: return {1.0f, 0.0f, 0.0f, kGuard};    // x >= -G w
    case 3: return {-1.0f, 0.0f, 0.0f, kGuard};   // x <= G w
    case 4: return {0.0f, 1.0f, 0.0f, kGuard};    // y >= -G w
    default: return {0.0f, -1.0f, 0.0f, kGuard};  // y <= G w
  }
}

std::uint32_t outcode(const glm::vec4& c) {
  std::uint32_t o = 0;
  if (c.z < -c.w) o |= kNear;
  if (c.z > c.w) o |= kFar;
  if (c.x < -kGuard * c.w) o |= kGuardLeft;
  if (c.x > kGuard * c.w) o |= kGuardRight;
  if (c.y < -kGuard * c.w) o |= kGuardBottom;
  if (c.y > kGuard * c.w) o |= kGuardTop;
  if (c.x < -c.w) o |= kLeft;
  if (c.x > c.w) o |= kRight;
  if (c.y < -c.w) o |= kBottom;
  if (c.y > c.w) o |= kTop;
  return o;
}

bool lexicographic_less(const glm::vec4& a, const glm::vec4& b) {
  if (a.x != b.x) return a.x < b.x;
  if (a.y != b.y) return a.y < b.y;
  if (a.z != b.z) return a.z < b.z;
  return a.w < b.w;
}

}  // namespace

void TriangleSetup::begin_frame(const Mesh& mesh, const Camera& camera, int width, int height, bool cull_back_faces) {
  mesh_ = &mesh;
  clip_from_world_ = glm::mat4(camera.projection * camera.view);
  view_from_world_ = glm::mat4(camera.view);
  normal_from_world_ = glm::mat3(view_from_world_);  // the camera has no scale: its rotation maps normals
  width_ = width;
  height_ = height;
  half_w_ = 0.5f * static_cast<float>(width);
  half_h_ = 0.5f * static_cast<float>(height);
  cull_ = cull_back_faces;
  vertices_.resize(mesh.positions.size());
}

void TriangleSetup::transform(std::size_t first, std::size_t end) {
  for (std::size_t i = first; i < end; ++i) {
    Vertex& v = vertices_[i];
    const glm::vec4 p(mesh_->positions[i], 1.0f);
    v.clip = clip_from_world_ * p;
    v.view = glm::vec3(view_from_world_ * p);
    v.normal = glm::normalize(normal_from_world_ * mesh_->normals[i]);
    v.outcode = outcode(v.clip);
    const float inv_w = 1.0f / v.clip.w;
    v.sx = v.clip.x * inv_w * half_w_ + half_w_;
    v.sy = half_h_ - v.clip.y * inv_w * half_h_;
  }
}

void TriangleSetup::project(Corner* c) const {
  const float inv_w = 1.0f / c->clip.w;
  c->sx = c->clip.x * inv_w * half_w_ + half_w_;
  c->sy = half_h_ - c->clip.y * inv_w * half_h_;
}

// Sutherland-Hodgman against each plane in `planes`. A crossing edge's new corner is computed from its two
// endpoints in one canonical order, so the two triangles sharing the edge get the same corner.
int TriangleSetup::clip_polygon(Corner* poly, int n, std::uint32_t planes) const {
  Corner tmp[kMaxCorners];
  for (int bit = 0; bit < 6 && n >= 3; ++bit) {
    if (!(planes & (1u << bit))) continue;
    const glm::vec4 plane = clip_plane(bit);
    int m = 0;
    for (int i = 0; i < n; ++i) {
      const Corner& a = poly[i];
      const Corner& b = poly[(i + 1) % n];
      const float da = glm::dot(a.clip, plane), db = glm::dot(b.clip, plane);
      if (da >= 0.0f && m < kMaxCorners) tmp[m++] = a;
      if ((da >= 0.0f) != (db >= 0.0f) && m < kMaxCorners) {
        const bool a_first = lexicographic_less(a.clip, b.clip);
        const Corner& p = a_first ? a : b;
        const Corner& q = a_first ? b : a;
        const float dp = a_first ? da : db, dq = a_first ? db : da;
        const float t = dp / (dp - dq);
        Corner c;
        c.clip = p.clip + t * (q.clip - p.clip);
        c.view = p.view + t * (q.view - p.view);
        c.normal = p.normal + t * (q.normal - p.normal);
        tmp[m++] = c;
      }
    }
    std::copy(tmp, tmp + m, poly);
    n = m;
  }
  return n;
}

bool TriangleSetup::setup(std::uint32_t t, PreparedTriangle* out) const {
  const glm::uvec3 tri = mesh_->triangles[t];
  const Vertex* v[3] = {&vertices_[tri[0]], &vertices_[tri[1]], &vertices_[tri[2]]};
  if (v[0]->outcode & v[1]->outcode & v[2]->outcode & kRejectPlanes) return false;  // wholly outside one plane

  // Facing: the face normal, oriented like the vertex normals, against the direction to the eye (the origin).
  glm::vec3 face = glm::cross(v[1]->view - v[0]->view, v[2]->view - v[0]->view);
  if (glm::dot(face, v[0]->normal + v[1]->normal + v[2]->normal) < 0.0f) face = -face;
  const bool back = glm::dot(face, v[0]->view) > 0.0f;
  if (back && cull_) return false;
  const float flip = back ? -1.0f : 1.0f;

  Corner poly[kMaxCorners];
  for (int k = 0; k < 3; ++k) {
    poly[k].clip = v[k]->clip;
    poly[k].view = v[k]->view;
    poly[k].normal = flip * v[k]->normal;
    poly[k].sx = v[k]->sx;
    poly[k].sy = v[k]->sy;
    out->unit_normals[k] = poly[k].normal;
  }
  int n = 3;
  const std::uint32_t planes = (v[0]->outcode | v[1]->outcode | v[2]->outcode) & kClipPlanes;
  if (planes != 0) {
    n = clip_polygon(poly, n, planes);
    if (n < 3) return false;
    for (int k = 0; k < n; ++k) project(&poly[k]);
  }

  // Edges and rows.
  float ymin = poly[0].sy, ymax = poly[0].sy;
  out->edge_count = 0;
  for (int k = 0; k < n; ++k) {
    const Corner* a = &poly[k];
    const Corner* b = &poly[(k + 1) % n];
    ymin = std::min(ymin, a->sy);
    ymax = std::max(ymax, a->sy);
    if (a->sy == b->sy) continue;  // horizontal edges bound rows, never cross them
    if (b->sy < a->sy || (b->sy == a->sy && b->sx < a->sx)) std::swap(a, b);
    ScreenEdge& e = out->edges[out->edge_count++];
    e.x_top = a->sx;
    e.y_top = a->sy;
    e.y_bottom = b->sy;
    e.slope = (b->sx - a->sx) / (b->sy - a->sy);
  }
  if (!(std::isfinite(ymin) && std::isfinite(ymax))) return false;
  out->three_corners = false;
  if (n == 3 && out->edge_count >= 2) {
    int l = 0;
    for (int k = 1; k < out->edge_count; ++k) {
      const ScreenEdge& e = out->edges[k];
      if (e.y_bottom - e.y_top > out->edges[l].y_bottom - out->edges[l].y_top) l = k;
    }
    int others[2], m = 0;
    for (int k = 0; k < out->edge_count; ++k) {
      if (k != l) others[m++] = k;
    }
    out->long_edge = static_cast<std::int8_t>(l);
    if (m == 1) {
      out->upper_edge = out->lower_edge = static_cast<std::int8_t>(others[0]);
      out->y_split = -INFINITY;
    } else {
      const bool first_on_top = out->edges[others[0]].y_top < out->edges[others[1]].y_top;
      out->upper_edge = static_cast<std::int8_t>(first_on_top ? others[0] : others[1]);
      out->lower_edge = static_cast<std::int8_t>(first_on_top ? others[1] : others[0]);
      out->y_split = out->edges[out->lower_edge].y_top;
    }
    out->three_corners = true;
  }
  const float first = std::ceil(ymin - 0.5f), end = std::ceil(ymax - 0.5f);
  out->y0 = first > 0.0f ? static_cast<int>(first) : 0;
  out->y1 = end < static_cast<float>(height_) ? static_cast<int>(end) : height_;
  if (out->y1 <= out->y0) return false;

  // The plane triangle: the triangle itself, or the clipped polygon's largest fan triangle.
  int best = 1;
  auto twice_area = [&](int i, int j, int k) {
    return (double(poly[j].sx) - poly[i].sx) * (double(poly[k].sy) - poly[i].sy) -
           (double(poly[k].sx) - poly[i].sx) * (double(poly[j].sy) - poly[i].sy);
  };
  for (int k = 2; k + 1 < n; ++k) {
    if (std::abs(twice_area(0, k, k + 1)) > std::abs(twice_area(0, best, best + 1))) best = k;
  }
  const Corner* p[3] = {&poly[0], &poly[best], &poly[best + 1]};
  const double d = twice_area(0, best, best + 1);
  if (d == 0.0 || !std::isfinite(d)) return false;
  double z[3];
  for (int k = 0; k < 3; ++k) {
    const float inv_w = 1.0f / p[k]->clip.w;
    z[k] = double(p[k]->clip.z) * inv_w * 0.5 + 0.5;
    out->shading.x[k] = p[k]->sx;
    out->shading.y[k] = p[k]->sy;
    for (int c = 0; c < 3; ++c) {
      out->shading.normal[k][c] = p[k]->normal[c] * inv_w;
      out->shading.position[k][c] = p[k]->view[c] * inv_w;
    }
    out->shading.position[k][3] = inv_w;
  }
  const double x1 = double(p[1]->sx) - p[0]->sx, y1 = double(p[1]->sy) - p[0]->sy;
  const double x2 = double(p[2]->sx) - p[0]->sx, y2 = double(p[2]->sy) - p[0]->sy;
  out->x_base = p[0]->sx;
  out->y_base = p[0]->sy;
  out->z_base = static_cast<float>(z[0]);
  out->z_dx = static_cast<float>(((z[1] - z[0]) * y2 - (z[2] - z[0]) * y1) / d);
  out->z_dy = static_cast<float>(((z[2] - z[0]) * x1 - (z[1] - z[0]) * x2) / d);
  out->index = t;
  return true;
}

bool mesh_is_closed(const Mesh& mesh) {
  // Vertices are compared by position: a crease the file shades sharply has two vertices at one point, and
  // the surface is still closed there.
  std::vector<std::uint32_t> order(mesh.positions.size()), same(mesh.positions.size());
  for (std::uint32_t i = 0; i < order.size(); ++i) order[i] = i;
  auto key = [&](std::uint32_t i) {
    return std::make_tuple(mesh.positions[i].x, mesh.positions[i].y, mesh.positions[i].z);
  };
  std::sort(order.begin(), order.end(), [&](std::uint32_t a, std::uint32_t b) { return key(a) < key(b); });
  for (std::size_t i = 0; i < order.size(); ++i) {
    same[order[i]] = i > 0 && key(order[i]) == key(order[i - 1]) ? same[order[i - 1]] : order[i];
  }
  std::vector<std::pair<std::uint32_t, std::uint32_t>> edges;
  edges.reserve(mesh.triangles.size() * 3);
  for (const glm::uvec3& t : mesh.triangles) {
    for (int k = 0; k < 3; ++k) {
      const std::uint32_t a = same[t[k]], b = same[t[(k + 1) % 3]];
      edges.emplace_back(std::min(a, b), std::max(a, b));
    }
  }
  std::sort(edges.begin(), edges.end());
  for (std::size_t i = 0; i < edges.size();) {
    std::size_t j = i;
    while (j < edges.size() && edges[j] == edges[i]) ++j;
    if (j - i != 2) return false;
    i = j;
  }
  return !edges.empty();
}

}  // namespace spanshade::raster::detail
