// How a scanline rasterizer calls spanshade: one triangle with a normal per vertex, normals interpolated
// along the edges to each row's ends, then one shade_span() call per row. Writes a PPM and prints stats.
//   spanshade_example [out.ppm] [method]      (method names as in `spanshade methods`; default adaptive)
// Only the public API (spanshade.h) is used: no GLM, nothing from the library's internals.
#include <spanshade/spanshade.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <vector>

namespace {

constexpr int kWidth = 320, kHeight = 240;

struct Vertex {
  float x, y;  // screen position in pixels
  float n[3];  // vertex normal (any length: the kernel normalizes per pixel)
};

// Where row y crosses edge a-b, and the normal there (linear along the edge). False if it does not cross.
bool cross_edge(const Vertex& a, const Vertex& b, float y, float* x, float n[3]) {
  if ((y < a.y) == (y < b.y)) return false;  // both ends on one side (half-open: no double counting)
  const float t = (y - a.y) / (b.y - a.y);
  *x = a.x + t * (b.x - a.x);
  for (int k = 0; k < 3; ++k) n[k] = a.n[k] + t * (b.n[k] - a.n[k]);
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  const char* out_path = argc > 1 ? argv[1] : "scanline_example.ppm";
  spanshade::ShadingSetup setup;  // one directional light along +z, infinite viewer along +z
  setup.material.ambient = 0.08f;
  setup.material.diffuse = 0.62f;
  setup.material.specular = 0.3f;
  setup.material.exponent = 40.0f;
  setup.material.colour[0] = 1.0f, setup.material.colour[1] = 0.8f, setup.material.colour[2] = 0.45f;
  setup.lights[0].direction[0] = -0.4f, setup.lights[0].direction[1] = -0.5f, setup.lights[0].direction[2] = 1.0f;
  setup.method = spanshade::Method::adaptive;
  setup.tolerance_lsb = 0.5f;
  if (argc > 2 && !spanshade::method_from_name(argv[2], &setup.method)) {
    std::fprintf(stderr, "spanshade_example: unknown method '%s'\n", argv[2]);
    return 2;
  }
  // prepare() once per draw call: every parameter error is reported here, never per span.
  spanshade::Shader shader;
  if (const spanshade::Status s = spanshade::prepare(setup, &shader); s != spanshade::Status::ok) {
    std::fprintf(stderr, "spanshade_example: %s\n", spanshade::status_message(s));
    return 1;
  }

  // A triangle whose normals fan out strongly, like a coarse sphere patch: the case where per-pixel
  // normalization matters and Gouraud shading would miss the highlight.
  const Vertex tri[3] = {{160.0f, 12.0f, {0.0f, -0.9f, 0.45f}},
                         {18.0f, 226.0f, {-0.85f, 0.5f, 0.35f}},
                         {300.0f, 200.0f, {0.8f, 0.45f, 0.4f}}};
  std::vector<std::uint32_t> image(kWidth * kHeight, 0xFF202020u);  // opaque dark grey background
  std::vector<float> intensity(kWidth);
  long spans = 0, pixels = 0;
  double sum = 0.0;
  const auto t0 = std::chrono::steady_clock::now();
  for (int y = 0; y < kHeight; ++y) {
    const float yc = static_cast<float>(y) + 0.5f;  // sample at pixel centres
    float xs[2], ns[2][3];
    int hits = 0;
    for (int e = 0; e < 3 && hits < 2; ++e) {
      if (cross_edge(tri[e], tri[(e + 1) % 3], yc, &xs[hits], ns[hits])) ++hits;
    }
    if (hits < 2) continue;
    const int l = xs[0] <= xs[1] ? 0 : 1, r = 1 - l;
    // Pixels whose centre lies in [x_left, x_right): x0 = ceil(xl - 0.5), x1 = ceil(xr - 0.5), clipped.
    const int x0 = std::max(0, static_cast<int>(std::ceil(xs[l] - 0.5f)));
    const int x1 = std::min(kWidth, static_cast<int>(std::ceil(xs[r] - 0.5f)));
    if (x1 <= x0) continue;
    // The normal is affine in screen x along the row: its value at the first pixel centre, and its step.
    const float width = xs[r] - xs[l];
    spanshade::Span span;
    span.count = x1 - x0;
    for (int k = 0; k < 3; ++k) {
      span.dn[k] = width > 0.0f ? (ns[r][k] - ns[l][k]) / width : 0.0f;
      span.n0[k] = ns[l][k] + (static_cast<float>(x0) + 0.5f - xs[l]) * span.dn[k];
    }
    // One call per span, straight into the framebuffer row (rgba) and a scratch row (intensity).
    spanshade::shade_span(shader, span, intensity.data(), &image[static_cast<std::size_t>(y) * kWidth + x0]);
    ++spans;
    pixels += span.count;
    for (int i = 0; i < span.count; ++i) sum += intensity[i];
  }
  const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();

  // PPM (P6): the packed pixel is r | g << 8 | b << 16 | a << 24.
  std::FILE* f = std::fopen(out_path, "wb");
  if (f == nullptr) {
    std::perror(out_path);
    return 1;
  }
  std::fprintf(f, "P6\n%d %d\n255\n", kWidth, kHeight);
  for (std::uint32_t p : image) {
    const unsigned char rgb[3] = {static_cast<unsigned char>(p), static_cast<unsigned char>(p >> 8),
                                  static_cast<unsigned char>(p >> 16)};
    std::fwrite(rgb, 1, 3, f);
  }
  const bool written = std::fclose(f) == 0;
  std::printf("spanshade_example: method %s, isa %s: %ld spans, %ld pixels, mean intensity %.4f, %.3f ms; %s %s\n",
              spanshade::method_name(setup.method), spanshade::isa_name(spanshade::default_isa()), spans, pixels,
              pixels > 0 ? sum / static_cast<double>(pixels) : 0.0, ms, written ? "wrote" : "FAILED to write",
              out_path);
  return written && pixels > 0 ? 0 : 1;
}
