// The span capture: the rasterizer's frames as data (every span and depth-visible run with its normal at the
// first pixel and per-pixel step), for error maps, capture files and benchmarks that replay exactly what the
// rasterizer produced. It runs the same setup, culling, clipping, fill rule and depth pass as
// FrameContext::render() (frame_context.hpp, the fast frame), so its visible runs are exactly the pixels a
// render shades, and the span normals follow the same perspective-correct field (the kernel Triangle's
// vertex normals n / w, interpolated affinely in screen space: docs/MATH.md §1.3).
//
// Depth: nearer wins, ties go to the earlier triangle. Threads take bands of rows; the frame is the same for
// any count.
#pragma once

#include <spanshade_raster/camera.hpp>
#include <spanshade_raster/frame_context.hpp>
#include <spanshade_raster/frame.hpp>
#include <spanshade_raster/mesh.hpp>

namespace spanshade::raster {

// Image size limits (an absurd size is an error, never an allocation attempt).
inline constexpr int kMaxImageSide = 16384;
inline constexpr long long kMaxImagePixels = 1ll << 26;
// Throws Error("image size WxH: <problem>") unless 1 <= w, h <= kMaxImageSide and w*h <= kMaxImagePixels.
void check_image_size(long long width, long long height);

// Rasterizes the scene into spans and visible runs, without shading.
Frame rasterize(const Scene& scene, int width, int height, int threads = 1);
// The same for make_scene(mesh, camera) (back faces culled exactly when the mesh is closed).
Frame rasterize(const Mesh& mesh, const Camera& camera, int width, int height, int threads = 1);

// The same with the camera fitted to the mesh from one of the fixed views.
Frame capture_frame(const Mesh& mesh, View view, int width, int height, int threads = 1);

}  // namespace spanshade::raster
