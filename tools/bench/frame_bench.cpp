#include "frame_bench.hpp"

#include <spanshade_raster/camera.hpp>
#include <spanshade_raster/frame_context.hpp>
#include <spanshade_raster/rasterizer.hpp>
#include <spanshade/span_queue.h>

#include <glm/geometric.hpp>
#include <glm/vec3.hpp>

#include <algorithm>
#include <stdexcept>

#include "bench_support.hpp"
#include "interleaved.hpp"
#include "reference.hpp"

namespace spanshade::bench {
namespace {

// The visible runs as shade_spans() jobs, grouped into one batch per row.
struct Batches {
  std::vector<SpanJob> jobs;
  std::vector<std::size_t> row_begin;     // batch b is jobs[row_begin[b], row_begin[b+1])
  std::vector<std::size_t> pixel_offset;  // first pixel of run k in run-pixel order
  std::size_t pixels = 0;
};

Batches make_batches(const raster::Frame& frame, std::uint32_t* rgba) {
  Batches b;
  b.jobs.reserve(frame.visible.size());
  for (std::size_t k = 0; k < frame.visible.size(); ++k) {
    const raster::SpanRecord& r = frame.visible[k];
    if (k == 0 || r.y != frame.visible[k - 1].y) b.row_begin.push_back(k);
    SpanJob j;
    j.span = raster::to_span(r);
    j.rgba =
        rgba + static_cast<std::size_t>(r.y) * static_cast<std::size_t>(frame.width) + static_cast<std::size_t>(r.x0);
    b.jobs.push_back(j);
    b.pixel_offset.push_back(b.pixels);
    b.pixels += static_cast<std::size_t>(r.count);
  }
  b.row_begin.push_back(b.jobs.size());
  return b;
}

// The same runs grouped by triangle, for shade_triangle() (a forward rasterizer hands them over that way).
struct TriangleBatches {
  std::vector<TriangleSpan> spans;
  std::vector<std::size_t> begin;         // triangle group g is spans[begin[g], begin[g+1])
  std::vector<std::uint32_t> triangle;    // its triangle
  std::vector<std::size_t> pixel_offset;  // first pixel of spans[k] in run-pixel order (Batches')
};

TriangleBatches make_triangle_batches(const raster::Frame& frame, const Batches& rows) {
  std::vector<std::size_t> order(frame.visible.size());
  for (std::size_t k = 0; k < order.size(); ++k) order[k] = k;
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return frame.visible[a].triangle < frame.visible[b].triangle; });
  TriangleBatches t;
  for (std::size_t k : order) {
    const raster::SpanRecord& r = frame.visible[k];
    if (t.triangle.empty() || t.triangle.back() != r.triangle) {
      t.begin.push_back(t.spans.size());
      t.triangle.push_back(r.triangle);
    }
    TriangleSpan s;
    s.x = r.x0;
    s.y = r.y;
    s.count = r.count;
    s.rgba = rows.jobs[k].rgba;
    s.intensity = rows.jobs[k].intensity;
    t.spans.push_back(s);
    t.pixel_offset.push_back(rows.pixel_offset[k]);
  }
  t.begin.push_back(t.spans.size());
  return t;
}

void shade_triangles(const Shader& shader, const raster::Frame& frame, const TriangleBatches& t) {
  for (std::size_t g = 0; g + 1 < t.begin.size(); ++g) {
    const Status st = shade_triangle(shader, frame.plane_triangles[t.triangle[g]], t.spans.data() + t.begin[g],
                                     static_cast<std::int32_t>(t.begin[g + 1] - t.begin[g]));
    if (st != Status::ok) throw std::runtime_error(std::string("shade_triangle: ") + status_message(st));
  }
}

// float64 standard Phong of the pixels of the triangle entry: the normal and position fields of the plane
// triangle (the affine interpolation of its float vertex data, in double) at each pixel centre.
void phong_triangle_runs(const reference::Lighting& lit, const raster::Frame& frame, const TriangleBatches& t,
                         double* out) {
  for (std::size_t g = 0; g + 1 < t.begin.size(); ++g) {
    const reference::TrianglePlanes planes(frame.plane_triangles[t.triangle[g]]);
    for (std::size_t k = t.begin[g]; k < t.begin[g + 1]; ++k) {
      const TriangleSpan& s = t.spans[k];
      for (int i = 0; i < s.count; ++i) {
        out[t.pixel_offset[k] + static_cast<std::size_t>(i)] = planes.phong(lit, s.x + i + 0.5, s.y + 0.5);
      }
    }
  }
}

void shade_batches(const Shader& shader, const Batches& b) {
  for (std::size_t i = 0; i + 1 < b.row_begin.size(); ++i) {
    const std::size_t first = b.row_begin[i];
    const Status st = shade_spans(shader, b.jobs.data() + first, static_cast<std::int32_t>(b.row_begin[i + 1] - first));
    if (st != Status::ok) throw std::runtime_error(std::string("shade_spans: ") + status_message(st));
  }
}

// A host's per-span hook: one call per run, in row order, straight to shade_span() ...
void shade_each(const Shader& shader, const Batches& b) {
  for (const SpanJob& j : b.jobs) {
    const Status st = shade_span(shader, j.span, j.intensity, j.rgba);
    if (st != Status::ok) throw std::runtime_error(std::string("shade_span: ") + status_message(st));
  }
}

// ... or into a SpanQueue, flushed at the end of the frame (the destructor would do it too).
void shade_queued(const Shader& shader, const Batches& b) {
  SpanQueue queue(shader);
  for (const SpanJob& j : b.jobs) {
    const Status st = queue.push(j.span, j.intensity, j.rgba);
    if (st != Status::ok) throw std::runtime_error(std::string("SpanQueue::push: ") + status_message(st));
  }
  const Status st = queue.flush();
  if (st != Status::ok) throw std::runtime_error(std::string("SpanQueue::flush: ") + status_message(st));
}

Record base_record(const CaseInfo& info, const raster::Frame& frame, const Config& c, const char* kind) {
  Record r;
  r.kind = kind;
  r.mesh = info.mesh;
  r.triangles = info.triangles;
  r.view = info.view;
  r.material = info.material;
  r.width = info.width;
  r.height = info.height;
  r.method = method_name(c.method);
  r.isa = isa_name(c.isa);
  r.entry = entry_name(c.entry);
  r.tolerance_lsb = c.tolerance_lsb;
  r.spans = static_cast<long long>(frame.visible.size());
  r.pixels = static_cast<long long>(frame.visible_pixels());
  r.mean_span_px = r.spans > 0 ? double(r.pixels) / double(r.spans) : 0.0;
  r.captured_spans = static_cast<long long>(frame.spans.size());
  r.mean_captured_span_px = frame.mean_span_length();
  return r;
}

void set_times(Record& r, const std::vector<double>& seconds) {
  std::vector<double> ns;
  ns.reserve(seconds.size());
  for (double s : seconds) ns.push_back(1e9 * s / double(r.pixels > 0 ? r.pixels : 1));
  const Summary sum = summarize(ns);
  r.rounds = static_cast<int>(seconds.size());
  r.ns_per_pixel_median = sum.median;
  r.ns_per_pixel_min = sum.min;
  r.ns_per_pixel_max = sum.max;
  r.ms_per_frame_median = summarize(seconds).median * 1e3;
}

}  // namespace

std::vector<Record> bench_shading(const CaseInfo& info, const raster::Frame& frame, const std::vector<Config>& configs,
                                  const ShadingSetup& material, const CaseOptions& options) {
  std::vector<std::uint32_t> framebuffer(static_cast<std::size_t>(frame.width) *
                                         static_cast<std::size_t>(frame.height));
  Batches batches = make_batches(frame, framebuffer.data());
  const TriangleBatches triangles = make_triangle_batches(frame, batches);
  const auto shade = [&](const Config& c, const Batches& rows, const TriangleBatches& tris) {
    switch (c.entry) {
      case Entry::spans: shade_batches(c.shader, rows); break;
      case Entry::triangles: shade_triangles(c.shader, frame, tris); break;
      case Entry::span: shade_each(c.shader, rows); break;
      case Entry::queue: shade_queued(c.shader, rows); break;
    }
  };

  // float64 references per visible pixel, in run order.
  const reference::Lighting lit = reference::lighting_from(material);
  std::vector<double> phong(batches.pixels), slerp(batches.pixels);
  for (std::size_t k = 0; k < batches.jobs.size(); ++k) {
    reference::phong_span(lit, batches.jobs[k].span, phong.data() + batches.pixel_offset[k]);
    // (slerp-based methods do not shade positional scenes: prepare() refuses them)
    if (!lit.positional) reference::slerp_span(lit, batches.jobs[k].span, slerp.data() + batches.pixel_offset[k]);
  }

  bool any_triangles = false;
  for (const Config& c : configs) any_triangles = any_triangles || c.entry == Entry::triangles;
  std::vector<double> phong_tri;
  if (any_triangles) {
    phong_tri.resize(batches.pixels);
    phong_triangle_runs(lit, frame, triangles, phong_tri.data());
  }

  // Check before timing: each configuration's float intensity against the references.
  std::vector<Record> records;
  std::vector<float> intensity(batches.pixels);
  Batches checked = batches;
  for (std::size_t k = 0; k < checked.jobs.size(); ++k)
    checked.jobs[k].intensity = intensity.data() + checked.pixel_offset[k];
  const TriangleBatches checked_tris = make_triangle_batches(frame, checked);
  for (const Config& c : configs) {
    shade(c, checked, checked_tris);
    // The triangle entry's pixels follow the plane triangle's field; its slerp reference is not computed.
    const bool spans = c.entry != Entry::triangles;
    const std::vector<double>& reference = spans ? phong : phong_tri;
    const bool vs_slerp_too = spans && slerp_based(c.method);
    ErrorStats vs_phong, vs_slerp;
    vs_phong.reserve(batches.pixels);
    if (vs_slerp_too) vs_slerp.reserve(batches.pixels);
    for (std::size_t i = 0; i < batches.pixels; ++i) {
      vs_phong.add(error_lsb(intensity[i], reference[i]));
      if (vs_slerp_too) vs_slerp.add(error_lsb(intensity[i], slerp[i]));
    }
    Record r = base_record(info, frame, c, "shade");
    r.max_err_lsb = vs_phong.max();
    r.p999_err_lsb = vs_phong.quantile(0.999);
    if (vs_slerp_too) {
      r.max_err_lsb_slerp = vs_slerp.max();
      r.p999_err_lsb_slerp = vs_slerp.quantile(0.999);
    }
    const double exponent = material.material.specular > 0.0f ? double(material.material.exponent) : 0.0;
    const double bound = contract_lsb(c.method, c.tolerance_lsb, exponent);
    r.within_contract = bound < 0.0 || r.max_err_lsb <= bound;
    records.push_back(r);
  }

  const int n = static_cast<int>(configs.size());
  const auto seconds = time_interleaved(
      n, options.rounds, [&](int c) { shade(configs[static_cast<std::size_t>(c)], batches, triangles); }, options.seed,
      [&](int round) {
        if (options.progress && (round + 1) % 5 == 0) {
          options.progress("shading round " + std::to_string(round + 1) + "/" + std::to_string(options.rounds));
        }
      });
  for (int c = 0; c < n; ++c) set_times(records[static_cast<std::size_t>(c)], seconds[static_cast<std::size_t>(c)]);
  fill_speedups(records);
  return records;
}

std::vector<Record> bench_whole_frame(const CaseInfo& info, const raster::Scene& scene, const raster::Frame& frame,
                                      const std::vector<const Config*>& configs,
                                      const std::vector<raster::FrameContext*>& contexts,
                                      const std::vector<Record>& shade_records, const CaseOptions& options) {
  const std::size_t nc = configs.size(), nt = contexts.size();
  raster::RenderOptions render;
  render.pass = options.pass;
  std::vector<raster::FrameStats> stats(nc * nt);
  const auto seconds = time_interleaved(
      static_cast<int>(nc * nt), options.frame_rounds,
      [&](int k) {
        const std::size_t c = static_cast<std::size_t>(k) / nt, t = static_cast<std::size_t>(k) % nt;
        stats[static_cast<std::size_t>(k)] =
            contexts[t]->render(scene, info.width, info.height, configs[c]->shader, render);
      },
      options.seed + 1);
  std::vector<Record> records;
  for (std::size_t k = 0; k < nc * nt; ++k) {
    const Config& config = *configs[k / nt];
    if (stats[k].covered_pixels != frame.visible_pixels()) {
      throw std::runtime_error("the frame covered " + std::to_string(stats[k].covered_pixels) +
                               " pixels, its span capture " + std::to_string(frame.visible_pixels()));
    }
    Record r = base_record(info, frame, config, "frame");
    r.entry = entry_name(Entry::triangles);
    r.threads = contexts[k % nt]->threads();
    r.pass = raster::shading_pass_name(options.pass);
    r.rasterized_pixels = static_cast<long long>(stats[k].rasterized_pixels);
    set_times(r, seconds[k]);
    // Errors: the triangles entry's record where the bench has one for this method, else the spans entry's
    // (shade_triangle() shades those methods span by span).
    const Record* best = nullptr;
    for (const Record& s : shade_records) {
      const bool same_tol =
          s.tolerance_lsb == r.tolerance_lsb || (std::isnan(s.tolerance_lsb) && std::isnan(r.tolerance_lsb));
      if (s.method == r.method && s.isa == r.isa && same_tol && (best == nullptr || s.entry == r.entry)) best = &s;
    }
    if (best != nullptr) {
      r.max_err_lsb = best->max_err_lsb;
      r.p999_err_lsb = best->p999_err_lsb;
      r.max_err_lsb_slerp = best->max_err_lsb_slerp;
      r.p999_err_lsb_slerp = best->p999_err_lsb_slerp;
      r.within_contract = best->within_contract;
    }
    records.push_back(r);
  }
  fill_speedups(records);
  return records;
}

}  // namespace spanshade::bench
