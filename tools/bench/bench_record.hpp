// One line of `spanshade bench --json`: a method x ISA x tolerance timed on one captured frame (kind
// "shade": shading the frame's visible runs) or the whole frame (kind "frame": raster + shade), and the
// run's metadata. Quantities that do not apply are NaN and written as null.
#pragma once

#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

namespace spanshade::bench {

struct Record {
  std::string kind;  // "shade" or "frame"
  std::string mesh;
  long long triangles = 0;
  int view = 0;
  std::string material;             // "diffuse" or "specular"
  std::string lights = "dir";       // the scene's lights in order, '+'-joined: "dir", "point", "point+point+spot"
  std::string viewer = "infinite";  // "infinite" or "local"
  int width = 0, height = 0;
  std::string method, isa;
  std::string entry = "spans";   // "spans" (shade_spans, a batch per row) or "triangles" (shade_triangle)
  double tolerance_lsb = NAN;    // NaN for methods that take none
  long long spans = 0;           // visible runs shaded (what shade_spans() received)
  long long pixels = 0;          // pixels shaded (each covered pixel once)
  double mean_span_px = 0.0;     // pixels / spans
  long long captured_spans = 0;  // spans the rasterizer produced before the depth test split them
  double mean_captured_span_px = 0.0;
  int rounds = 0;
  double ns_per_pixel_median = NAN, ns_per_pixel_min = NAN, ns_per_pixel_max = NAN;
  double ms_per_frame_median = NAN;
  double speedup_vs_exact = NAN;                             // median(exact) / median(this), same case, kind and ISA
  double speedup_vs_exact_naive = NAN;                       // median(exact-naive) / median(this)
  double max_err_lsb = NAN, p999_err_lsb = NAN;              // against float64 standard Phong
  double max_err_lsb_slerp = NAN, p999_err_lsb_slerp = NAN;  // against float64 slerp (angular, bisection, adaptive)
  bool within_contract = true;  // the header's bound for exact-naive, exact, exact-ieee, adaptive
  // Whole frames (kind "frame"): the threads that rendered it and the raster's shading pass ("visible" or
  // "forward"; empty for "shade" records, written only for frames), and the pixels the depth test saw.
  int threads = 1;
  std::string pass;
  long long rasterized_pixels = 0;
};

struct RunInfo {
  std::string cpu_model, compiler, flags, commit, date, command_line, default_isa;
  double tsc_mhz_calibrated = 0.0, cpu_mhz_cpuinfo = 0.0;
  int pinned_cpu = -1;
  bool quick = false;
  int rounds = 0, frame_rounds = 0, batch_spans = 0;
  std::vector<int> frame_threads;  // thread counts the whole frame was timed at
  std::vector<std::string> isas, methods, meshes, sizes;
  std::vector<double> tolerances;
  std::vector<int> views;
  double elapsed_s = 0.0;
};

// Writes {"schema": ..., "metadata": {...}, "records": [...]}.
void write_bench_json(std::FILE* out, const RunInfo& info, const std::vector<Record>& records);

// Fills speedup_vs_exact and speedup_vs_exact_naive of every record from the records of the same case,
// kind, ISA and thread count (records of other cases are ignored, so pass one case at a time or all: the key covers
// it). The baseline is the faster entry point of exact (exact-naive): the strongest kernel, whatever the entry.
void fill_speedups(std::vector<Record>& records);

}  // namespace spanshade::bench
