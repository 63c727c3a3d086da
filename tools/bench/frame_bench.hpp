// Timing and checking every configuration on one captured frame (one "case": mesh, view, material, size).
#pragma once

#include <spanshade_raster/frame.hpp>
#include <spanshade_raster/frame_context.hpp>
#include <spanshade_raster/mesh.hpp>

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "bench_configs.hpp"
#include "bench_record.hpp"

namespace spanshade::bench {

struct CaseInfo {
  std::string mesh;
  long long triangles = 0;
  int view = 0;
  std::string material;
  int width = 0, height = 0;
};

struct CaseOptions {
  int rounds = 15;       // interleaved rounds of shading the captured frame
  int frame_rounds = 9;  // interleaved rounds of whole frames
  raster::ShadingPass pass = raster::ShadingPass::visible;
  std::uint32_t seed = 1;
  std::function<void(const std::string&)> progress;  // optional status line
};

// Shades the frame's depth-visible runs with every configuration through its entry: one shade_spans() batch
// per row (as raster::shade_frame does), shade_triangle() per triangle, shade_span() per run, or a SpanQueue
// fed run by run; rgba into a frame buffer. First, untimed, each configuration's intensity is
// compared per pixel with float64 standard Phong (and slerp for slerp-based methods); then all
// configurations are timed in interleaved, shuffled rounds. One "shade" record per configuration.
std::vector<Record> bench_shading(const CaseInfo& info, const raster::Frame& frame, const std::vector<Config>& configs,
                                  const ShadingSetup& material, const CaseOptions& options);

// Times the whole frame, raster::FrameContext::render() (setup, depth pass, shade_triangle() per triangle and
// band), for every configuration on every context (one per thread count), all pairs interleaved in the same
// rounds. `frame` is the scene's span capture: its visible pixels are the covered pixels each time is divided
// by (checked against what the render covered). The errors are copied from the matching "shade" record
// (triangles entry where there is one). One "frame" record per configuration and context.
std::vector<Record> bench_whole_frame(const CaseInfo& info, const raster::Scene& scene, const raster::Frame& frame,
                                      const std::vector<const Config*>& configs,
                                      const std::vector<raster::FrameContext*>& contexts,
                                      const std::vector<Record>& shade_records, const CaseOptions& options);

}  // namespace spanshade::bench
