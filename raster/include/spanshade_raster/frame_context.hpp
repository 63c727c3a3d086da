// Rendering whole frames fast: the rasterizer a host would embed, feeding the kernel through its public API
// (shade_triangle(), one call per triangle and band of rows).
//
// Per frame: float vertex transform; per triangle, back-face culling (closed meshes) or two-sided lighting
// (open ones), clipping against the near and far planes and a guard band (the viewport itself is scissored
// per row, exactly), edges, depth plane and the kernel's Triangle with perspective-correct normals (n / w) and
// view-space positions in homogeneous form (X/w, Y/w, Z/w, 1/w: what point and spot lights and a local viewer need).
// Triangles are binned into bands of rows; threads take bands. Per band, in cache:
//   ShadingPass::visible: a SIMD depth pass writes depth and triangle ids, then each triangle's visible runs
//     (its row spans where the id buffer holds it) go to shade_triangle(): every covered pixel shaded once;
//   ShadingPass::forward: each span is depth-tested in SIMD and the pixels that pass are shaded at once
//     (overdraw is shaded too, and later overwritten).
// Coverage follows the top-left fill rule (triangles sharing an edge cover each pixel along it once), depth
// ties go to the earlier triangle, and the image does not depend on the thread count or the ISA that
// rasterized it. Buffers belong to the context and are reused: in steady state a frame allocates nothing.
#pragma once

#include <spanshade_raster/camera.hpp>
#include <spanshade_raster/mesh.hpp>
#include <spanshade_raster/shade_frame.hpp>

#include <spanshade/spanshade.h>

#include <cstdint>
#include <memory>
#include <vector>

namespace spanshade::raster {

// A mesh seen from a camera, with what is decided once per mesh (not per frame).
struct Scene {
  const Mesh* mesh = nullptr;
  Camera camera;
  bool cull_back_faces = false;  // true for closed meshes (every edge shared by two triangles)
};
// The camera is kept; culling is on exactly when the mesh is closed. The mesh must outlive the scene.
Scene make_scene(const Mesh& mesh, const Camera& camera);
// The camera fitted to the mesh from one of the fixed views. Throws Error for a bad view or size.
Scene make_scene(const Mesh& mesh, View view, int width, int height);

enum class ShadingPass : std::uint8_t { visible, forward };
const char* shading_pass_name(ShadingPass p);  // "visible", "forward"

struct RenderOptions {
  ShadingPass pass = ShadingPass::visible;
  bool intensity = false;  // also keep the kernel's float intensity per pixel (kNoPixel where uncovered)
};

struct FrameStats {
  std::uint64_t covered_pixels = 0;     // pixels some triangle covers (the visible pixels)
  std::uint64_t rasterized_pixels = 0;  // pixels of every drawn triangle's spans (what the depth test saw)
  std::uint64_t shaded_pixels = 0;      // pixels the kernel shaded (covered for visible, more for forward)
  std::uint32_t triangles_drawn = 0;    // triangles that reached the rows (not culled or outside)
  std::uint32_t triangles_culled = 0;   // back faces dropped, or triangles outside the view volume
};

class FrameContext {
 public:
  // `threads` in all (1..64), the caller's included. cpus: if not empty, worker k pins itself to
  // cpus[k % cpus.size()] (a benchmark pinned to one CPU passes the others here). After each render() the
  // workers spin (yielding) for up to 3 ms before they sleep, so that frames drawn back to back do not wait
  // for a worker to wake (~55 us on the machine measured, a tenth of a small frame).
  explicit FrameContext(int threads = 1, const std::vector<int>& cpus = {});
  ~FrameContext();
  FrameContext(const FrameContext&) = delete;
  FrameContext& operator=(const FrameContext&) = delete;

  // Renders one frame into the context's buffers (valid until the next render). Throws Error for a bad
  // image size, a mesh without one normal per vertex, or a status other than ok from the kernel.
  const FrameStats& render(const Scene& scene, int width, int height, const Shader& shader,
                           const RenderOptions& options = {});

  int threads() const;
  int width() const;
  int height() const;
  const std::uint32_t* rgba() const;  // width * height packed pixels, background where uncovered
  const float* intensity() const;     // null unless the last render asked for it
  Image image() const;                // a copy of rgba()
  const FrameStats& stats() const;

  struct Impl;

 private:
  std::unique_ptr<Impl> impl_;
};

}  // namespace spanshade::raster
