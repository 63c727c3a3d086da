// A scanline rasterizer that produces the spans a span shader takes, as an embedding rasterizer would.
//
// Per triangle: vertices go through the camera to clip space; triangles are clipped against the near and
// far planes in homogeneous clip space (x and y are scissored to the viewport per row and pixel, which is
// exact and adds no vertices). Coverage uses pixel centres and the top-left fill rule: a centre exactly on
// a left or top edge is inside, on a right or bottom edge outside, so triangles sharing an edge cover each
// pixel along it exactly once (edge crossings are computed from the endpoints in one canonical order, so
// both triangles get the same bits).
//
// Normals: the view-space vertex normals are interpolated affinely in screen space, with no perspective
// correction. That is the contract of the kernel (docs/MATH.md §1.3: the span normal is n0 + i*dn, affine in
// screen x; with perspective correction it would not be, and the dyadic pixel grid of the adaptive method
// would not apply). Depth (NDC z) is affine in screen space too, so the same plane equations serve it.
// Two-sided lighting: where a triangle's face (oriented by its vertex normals) faces away from the viewer,
// as the inside of the teapot seen through its opening does, its normals are flipped for shading.
//
// Depth: a float z-buffer, nearer wins, ties go to the earlier triangle. After all triangles are in, each
// span is cut into its maximal depth-visible runs (Frame::visible), the spans a rasterizer with a depth
// pre-pass would shade.
//
// Threads: rows are split into contiguous bands, one per thread; a row is only ever touched by one thread
// and its spans are produced in triangle order, so the frame (and the image) is the same for any count.
#pragma once

#include <spanshade_raster/camera.hpp>
#include <spanshade_raster/frame.hpp>
#include <spanshade_raster/mesh.hpp>

namespace spanshade::raster {

// Image size limits (an absurd size is an error, never an allocation attempt).
inline constexpr int kMaxImageSide = 16384;
inline constexpr long long kMaxImagePixels = 1ll << 26;
// Throws Error("image size WxH: <problem>") unless 1 <= w, h <= kMaxImageSide and w*h <= kMaxImagePixels.
void check_image_size(long long width, long long height);

// Rasterizes the mesh from the camera into spans and visible runs, without shading.
Frame rasterize(const Mesh& mesh, const Camera& camera, int width, int height, int threads = 1);

// The same with the camera fitted to the mesh from one of the fixed views.
Frame capture_frame(const Mesh& mesh, View view, int width, int height, int threads = 1);

}  // namespace spanshade::raster
