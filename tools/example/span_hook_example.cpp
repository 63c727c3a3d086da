// How a rasterizer with a per-span hook embeds spanshade: the host calls a static drawSpan(equations, x, y, x2)
// once per scanline run (x2 exclusive) with the triangle's interpolants (value = a x + b y + c per attribute,
// so the per-pixel step is a), rows spread over threads with OpenMP, no triangle begin/end. The hook
// depth-tests the run, writes depth, and pushes each visible piece into its thread's SpanQueue, which shades
// them in batches through shade_spans(). Writes a PPM and prints stats.
//   spanshade_span_hook_example [out.ppm] [method]     (OMP_NUM_THREADS picks the thread count)
// The image is the same for any thread count (CI compares 1 and 3 threads byte for byte).
#include <spanshade/span_queue.h>
#include <spanshade/spanshade.h>

#ifdef _OPENMP
#include <omp.h>
#endif

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

namespace {

constexpr int kWidth = 400, kHeight = 300;

// Affine interpolants of one triangle in screen space: attribute k at (x, y) is a[k] x + b[k] y + c[k].
enum { kNx, kNy, kNz, kDepth, kAttributes };
struct Equations {
  float a[kAttributes], b[kAttributes], c[kAttributes];
  float at(int k, float x, float y) const { return a[k] * x + b[k] * y + c[k]; }
};

struct Vertex {
  float x, y, attr[kAttributes];  // screen position; normal and depth (larger = nearer)
};

std::vector<std::uint32_t> g_colour(kWidth* kHeight, 0xFF302820u);
std::vector<float> g_depth(kWidth* kHeight, -1e30f);
thread_local spanshade::SpanQueue* t_queue = nullptr;  // this thread's queue, for the static hook

// The host's hook: pixels x .. x2-1 of row y. Depth-tested pixel by pixel; each run of visible pixels becomes
// one span (normal at its first pixel centre, step a per pixel) pushed into this thread's queue.
void drawSpan(const Equations& eq, int x, int y, int x2) {
  const float yc = static_cast<float>(y) + 0.5f;
  float* depth = &g_depth[static_cast<std::size_t>(y) * kWidth];
  std::uint32_t* colour = &g_colour[static_cast<std::size_t>(y) * kWidth];
  float z = eq.at(kDepth, static_cast<float>(x) + 0.5f, yc);
  int run = -1;  // first pixel of the current visible run
  for (int i = x; i <= x2; ++i, z += eq.a[kDepth]) {
    const bool visible = i < x2 && z > depth[i];
    if (visible) depth[i] = z;
    if (visible && run < 0) run = i;
    if (!visible && run >= 0) {
      spanshade::Span span;
      span.count = i - run;
      for (int k = 0; k < 3; ++k) {
        span.n0[k] = eq.at(kNx + k, static_cast<float>(run) + 0.5f, yc);
        span.dn[k] = eq.a[kNx + k];
      }
      t_queue->push(span, nullptr, colour + run);  // counts are in range by construction: cannot fail
      run = -1;
    }
  }
}

// Plane equations of every attribute through the three vertices (false for a zero-area triangle).
bool make_equations(const Vertex v[3], Equations* eq) {
  const float ex1 = v[1].x - v[0].x, ey1 = v[1].y - v[0].y, ex2 = v[2].x - v[0].x, ey2 = v[2].y - v[0].y;
  const float det = ex1 * ey2 - ex2 * ey1;
  if (det == 0.0f) return false;
  for (int k = 0; k < kAttributes; ++k) {
    const float d1 = v[1].attr[k] - v[0].attr[k], d2 = v[2].attr[k] - v[0].attr[k];
    eq->a[k] = (d1 * ey2 - d2 * ey1) / det;
    eq->b[k] = (d2 * ex1 - d1 * ex2) / det;
    eq->c[k] = v[0].attr[k] - eq->a[k] * v[0].x - eq->b[k] * v[0].y;
  }
  return true;
}

// The host's rasterizer: rows of one triangle whose index is `row_phase` modulo `row_step` (this thread's
// rows), pixels whose centre is inside (top-left style: [x_left, x_right) on each row).
void rasterize(const Vertex v[3], int row_phase, int row_step) {
  Equations eq;
  if (!make_equations(v, &eq)) return;
  const float ymin = std::min({v[0].y, v[1].y, v[2].y}), ymax = std::max({v[0].y, v[1].y, v[2].y});
  int y = std::max(0, static_cast<int>(std::ceil(ymin - 0.5f)));
  y += ((row_phase - y) % row_step + row_step) % row_step;
  for (; y < kHeight && static_cast<float>(y) + 0.5f < ymax; y += row_step) {
    const float yc = static_cast<float>(y) + 0.5f;
    float xl = 1e30f, xr = -1e30f;
    for (int e = 0; e < 3; ++e) {
      const bool up = v[e].y < v[(e + 1) % 3].y;  // each edge in one orientation: neighbours agree on it
      const Vertex &p = up ? v[e] : v[(e + 1) % 3], &q = up ? v[(e + 1) % 3] : v[e];
      if ((yc < p.y) == (yc < q.y)) continue;
      const float xe = p.x + (yc - p.y) / (q.y - p.y) * (q.x - p.x);
      xl = std::min(xl, xe), xr = std::max(xr, xe);
    }
    const int x0 = std::max(0, static_cast<int>(std::ceil(xl - 0.5f)));
    const int x2 = std::min(kWidth, static_cast<int>(std::ceil(xr - 0.5f)));
    if (x0 < x2) drawSpan(eq, x0, y, x2);
  }
}

// Two overlapping spheres as latitude-longitude triangles (orthographic view along -z), front faces only.
std::vector<Vertex> make_scene() {
  std::vector<Vertex> tris;
  const float spheres[2][4] = {{170.0f, 150.0f, 0.0f, 120.0f}, {270.0f, 170.0f, 40.0f, 95.0f}};
  constexpr int kLat = 18, kLon = 28;
  for (const auto& s : spheres) {
    auto vertex = [&](int i, int j) {
      const float th = 3.14159265f * static_cast<float>(i) / kLat, ph = 6.2831853f * static_cast<float>(j) / kLon;
      const float n[3] = {std::sin(th) * std::cos(ph), std::cos(th), std::sin(th) * std::sin(ph)};
      return Vertex{s[0] + s[3] * n[0], s[1] + s[3] * n[1], {n[0], -n[1], n[2], s[2] + s[3] * n[2]}};
    };
    for (int i = 0; i < kLat; ++i) {
      for (int j = 0; j < kLon; ++j) {
        const Vertex q[4] = {vertex(i, j), vertex(i + 1, j), vertex(i + 1, j + 1), vertex(i, j + 1)};
        static const int kSplit[2][3] = {{0, 1, 2}, {0, 2, 3}};
        for (const auto& t : kSplit) {
          const Vertex tri[3] = {q[t[0]], q[t[1]], q[t[2]]};
          const float area =
              (tri[1].x - tri[0].x) * (tri[2].y - tri[0].y) - (tri[2].x - tri[0].x) * (tri[1].y - tri[0].y);
          if (area != 0.0f && tri[0].attr[kNz] + tri[1].attr[kNz] + tri[2].attr[kNz] > 0.0f)
            tris.insert(tris.end(), tri, tri + 3);
        }
      }
    }
  }
  return tris;
}

}  // namespace

int main(int argc, char** argv) {
  const char* out_path = argc > 1 ? argv[1] : "span_hook_example.ppm";
  spanshade::ShadingSetup setup;  // one directional light, infinite viewer along +z
  setup.material = {0.06f, 0.6f, 0.34f, 48.0f, {0.95f, 0.75f, 0.5f}};
  setup.lights[0].direction[0] = -0.5f, setup.lights[0].direction[1] = 0.6f, setup.lights[0].direction[2] = 1.0f;
  setup.method = spanshade::Method::adaptive;
  if (argc > 2 && !spanshade::method_from_name(argv[2], &setup.method)) {
    std::fprintf(stderr, "spanshade_span_hook_example: unknown method '%s'\n", argv[2]);
    return 2;
  }
  spanshade::Shader shader;  // prepared once, shared by every thread's queue
  if (const spanshade::Status s = spanshade::prepare(setup, &shader); s != spanshade::Status::ok) {
    std::fprintf(stderr, "spanshade_span_hook_example: %s\n", spanshade::status_message(s));
    return 1;
  }
  const std::vector<Vertex> tris = make_scene();
  int threads = 1;
#pragma omp parallel
  {
    int phase = 0, step = 1;
#ifdef _OPENMP
    phase = omp_get_thread_num(), step = omp_get_num_threads();
#pragma omp single
    threads = step;
#endif
    spanshade::SpanQueue queue(shader);  // one per thread; the hook finds it through t_queue
    t_queue = &queue;
    for (std::size_t t = 0; t < tris.size(); t += 3) rasterize(&tris[t], phase, step);
    queue.flush();  // before the colour buffer is read (the destructor would also flush)
    t_queue = nullptr;
  }

  long lit = 0;
  for (std::uint32_t p : g_colour) lit += p != 0xFF302820u;
  std::FILE* f = std::fopen(out_path, "wb");
  if (f == nullptr) return std::perror(out_path), 1;
  std::fprintf(f, "P6\n%d %d\n255\n", kWidth, kHeight);
  for (std::uint32_t p : g_colour) {
    const unsigned char rgb[3] = {static_cast<unsigned char>(p), static_cast<unsigned char>(p >> 8),
                                  static_cast<unsigned char>(p >> 16)};
    std::fwrite(rgb, 1, 3, f);
  }
  const bool written = std::fclose(f) == 0;
  std::printf("spanshade_span_hook_example: method %s, isa %s, %d thread(s): %zu triangles, %ld pixels shaded; %s %s\n",
              spanshade::method_name(setup.method), spanshade::isa_name(spanshade::default_isa()), threads,
              tris.size() / 3, lit, written ? "wrote" : "FAILED to write", out_path);
  return written && lit > 0 ? 0 : 1;
}
