#include <spanshade_raster/error.hpp>
#include <spanshade_raster/frame_context.hpp>
#include <spanshade_raster/rasterizer.hpp>

#include "capture_pass.hpp"

namespace spanshade::raster {

double Frame::mean_span_length() const {
  return spans.empty() ? 0.0 : static_cast<double>(span_pixels()) / static_cast<double>(spans.size());
}
std::uint64_t Frame::span_pixels() const {
  std::uint64_t n = 0;
  for (const SpanRecord& s : spans) n += static_cast<std::uint64_t>(s.count);
  return n;
}
std::uint64_t Frame::visible_pixels() const {
  std::uint64_t n = 0;
  for (const SpanRecord& s : visible) n += static_cast<std::uint64_t>(s.count);
  return n;
}

void check_image_size(long long width, long long height) {
  const std::string what = "image size " + std::to_string(width) + "x" + std::to_string(height);
  if (width < 1 || height < 1) fail(what, "width and height must be at least 1");
  if (width > kMaxImageSide || height > kMaxImageSide || width * height > kMaxImagePixels) {
    fail(what, "too large (at most " + std::to_string(kMaxImageSide) + " per side and " +
                   std::to_string(kMaxImagePixels) + " pixels)");
  }
}

Frame rasterize(const Scene& scene, int width, int height, int threads) {
  if (scene.mesh == nullptr) fail("rasterize", "the scene has no mesh");
  if (scene.mesh->normals.size() != scene.mesh->positions.size()) {
    fail(scene.mesh->name, "the mesh has no normal per vertex");
  }
  return detail::capture(scene, width, height, threads);
}

Frame rasterize(const Mesh& mesh, const Camera& camera, int width, int height, int threads) {
  check_image_size(width, height);
  return rasterize(make_scene(mesh, camera), width, height, threads);
}

Frame capture_frame(const Mesh& mesh, View view, int width, int height, int threads) {
  return rasterize(make_scene(mesh, view, width, height), width, height, threads);
}

}  // namespace spanshade::raster
