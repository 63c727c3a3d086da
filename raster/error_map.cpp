#include <spanshade_raster/error_map.hpp>

#include <reference.hpp>

#include <glm/geometric.hpp>
#include <glm/vec3.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <string>

namespace spanshade::raster {

std::vector<float> error_lsb(const Frame& frame, const ShadedFrame& shaded, const ShadingSetup& setup) {
  const reference::Lighting lit = reference::lighting_from(setup);
  std::vector<float> error(shaded.intensity.size(), kNoPixel);
  const std::size_t w = static_cast<std::size_t>(frame.width);
  for (const SpanRecord& run : frame.visible) {
    const Span span = to_span(run);
    const std::size_t row = static_cast<std::size_t>(run.y) * w + static_cast<std::size_t>(run.x0);
    for (int i = 0; i < run.count; ++i) {
      const double truth = reference::phong_pixel(lit, span, i);
      error[row + i] = static_cast<float>(std::abs(double(shaded.intensity[row + i]) - truth) * 255.0);
    }
  }
  return error;
}

std::vector<float> error_lsb_triangles(const Frame& frame, const float* intensity, const ShadingSetup& setup) {
  const reference::Lighting lit = reference::lighting_from(setup);
  const std::size_t w = static_cast<std::size_t>(frame.width);
  std::vector<float> error(w * static_cast<std::size_t>(frame.height), kNoPixel);
  for (const SpanRecord& run : frame.visible) {
    const reference::TrianglePlanes planes(frame.plane_triangles[run.triangle]);
    const std::size_t row = static_cast<std::size_t>(run.y) * w + static_cast<std::size_t>(run.x0);
    for (int i = 0; i < run.count; ++i) {
      const double truth = planes.phong(lit, run.x0 + i + 0.5, run.y + 0.5);
      error[row + i] = static_cast<float>(std::abs(double(intensity[row + i]) - truth) * 255.0);
    }
  }
  return error;
}

ErrorStats error_stats(const std::vector<float>& error) {
  ErrorStats st;
  std::vector<float> values;
  double sum = 0.0;
  for (float e : error) {
    if (e < 0.0f) continue;
    values.push_back(e);
    sum += e;
    st.max_lsb = std::max(st.max_lsb, double(e));
  }
  st.pixels = values.size();
  if (values.empty()) return st;
  st.mean_lsb = sum / static_cast<double>(values.size());
  // Nearest rank: the smallest value with at least 99.9% of the pixels at or below it.
  const std::size_t rank = static_cast<std::size_t>(std::ceil(0.999 * static_cast<double>(values.size())));
  const std::size_t k = std::min(values.size() - 1, rank == 0 ? 0 : rank - 1);
  std::nth_element(values.begin(), values.begin() + static_cast<std::ptrdiff_t>(k), values.end());
  st.p999_lsb = values[k];
  return st;
}

double error_scale(double max_lsb) {
  for (double decade = 1e-4; decade < 1e6; decade *= 10.0) {
    for (double step : {1.0, 2.0, 5.0}) {
      if (step * decade >= max_lsb * (1.0 - 1e-9)) return step * decade;
    }
  }
  return 1e6;
}

namespace {

std::uint32_t pack(int r, int g, int b) {
  return static_cast<std::uint32_t>(r) | static_cast<std::uint32_t>(g) << 8 | static_cast<std::uint32_t>(b) << 16 |
         0xff000000u;
}

// A viridis-like ramp through five anchor colours; t in [0, 1].
std::uint32_t ramp(double t) {
  static const int anchor[5][3] = {{68, 1, 84}, {59, 82, 139}, {33, 145, 140}, {94, 201, 98}, {253, 231, 37}};
  t = std::min(1.0, std::max(0.0, t)) * 4.0;
  const int i = std::min(3, static_cast<int>(t));
  const double f = t - i;
  int c[3];
  for (int k = 0; k < 3; ++k)
    c[k] = static_cast<int>(std::lround(anchor[i][k] + f * (anchor[i + 1][k] - anchor[i][k])));
  return pack(c[0], c[1], c[2]);
}

// 5x7 glyphs for the legend's labels: each row's low five bits, leftmost pixel in bit 4.
const unsigned char* glyph(char c) {
  static const unsigned char digits[10][7] = {
      {14, 17, 19, 21, 25, 17, 14}, {4, 12, 4, 4, 4, 4, 14},    {14, 17, 1, 2, 4, 8, 31},   {31, 2, 4, 2, 1, 17, 14},
      {2, 6, 10, 18, 31, 2, 2},     {31, 16, 30, 1, 1, 17, 14}, {6, 8, 16, 30, 17, 17, 14}, {31, 1, 2, 4, 8, 8, 8},
      {14, 17, 17, 14, 17, 17, 14}, {14, 17, 17, 15, 1, 2, 12}};
  static const unsigned char dot[7] = {0, 0, 0, 0, 0, 12, 12};
  static const unsigned char minus[7] = {0, 0, 0, 31, 0, 0, 0};
  static const unsigned char plus[7] = {0, 4, 4, 31, 4, 4, 0};
  static const unsigned char e[7] = {0, 0, 14, 17, 31, 16, 14};
  static const unsigned char L[7] = {16, 16, 16, 16, 16, 16, 31};
  static const unsigned char S[7] = {15, 16, 16, 14, 1, 1, 30};
  static const unsigned char B[7] = {30, 17, 17, 30, 17, 17, 30};
  static const unsigned char blank[7] = {0, 0, 0, 0, 0, 0, 0};
  if (c >= '0' && c <= '9') return digits[c - '0'];
  switch (c) {
    case '.': return dot;
    case '-': return minus;
    case '+': return plus;
    case 'e': return e;
    case 'L': return L;
    case 'S': return S;
    case 'B': return B;
    default: return blank;
  }
}

class Canvas {
 public:
  explicit Canvas(Image* img) : img_(img) {}
  void put(int x, int y, std::uint32_t c) {
    if (x >= 0 && y >= 0 && x < img_->width && y < img_->height)
      img_->rgba[static_cast<std::size_t>(y) * img_->width + x] = c;
  }
  // Text with its top-left corner at (x, y), each font pixel `s` x `s` image pixels.
  void text(int x, int y, const std::string& t, int s, std::uint32_t c) {
    for (char ch : t) {
      const unsigned char* g = glyph(ch);
      for (int r = 0; r < 7; ++r)
        for (int b = 0; b < 5; ++b)
          if (g[r] >> (4 - b) & 1)
            for (int dy = 0; dy < s; ++dy)
              for (int dx = 0; dx < s; ++dx) put(x + b * s + dx, y + r * s + dy, c);
      x += 6 * s;
    }
  }
  static int text_width(const std::string& t, int s) { return static_cast<int>(t.size()) * 6 * s - s; }

 private:
  Image* img_;
};

std::string label(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3g", v);
  return buf;
}

}  // namespace

Image error_map_image(const std::vector<float>& error, int width, int height, double scale_lsb) {
  const int s = width >= 400 ? 2 : 1;  // legend text scale
  const int strip = 24 * s;
  Image img;
  img.width = width;
  img.height = height + strip;
  img.rgba.assign(static_cast<std::size_t>(img.width) * img.height, pack(0, 0, 0));
  for (std::size_t i = 0; i < error.size(); ++i) {
    if (error[i] >= 0.0f) img.rgba[i] = ramp(error[i] / scale_lsb);
  }
  // Legend: the ramp from 0 to scale_lsb, five ticks with values, and the unit.
  Canvas canvas(&img);
  const std::uint32_t white = pack(230, 230, 230);
  const int margin = 4 * s + 3 * 6 * s / 2;  // room for half a label at either end
  const int unit_w = Canvas::text_width("LSB", s) + 4 * s;
  const int x0 = margin, x1 = std::max(x0 + 2, width - margin - unit_w);
  const int bar_top = height + 3 * s, bar_h = 7 * s;
  for (int x = x0; x < x1; ++x) {
    const std::uint32_t c = ramp(static_cast<double>(x - x0) / (x1 - 1 - x0));
    for (int y = bar_top; y < bar_top + bar_h; ++y) canvas.put(x, y, c);
  }
  canvas.text(x1 + 4 * s, bar_top, "LSB", s, white);
  for (int k = 0; k <= 4; ++k) {
    const int x = x0 + (x1 - 1 - x0) * k / 4;
    for (int y = bar_top + bar_h; y < bar_top + bar_h + 2 * s; ++y) canvas.put(x, y, white);
    const std::string t = label(scale_lsb * k / 4.0);
    canvas.text(x - Canvas::text_width(t, s) / 2, bar_top + bar_h + 3 * s, t, s, white);
  }
  return img;
}

}  // namespace spanshade::raster
