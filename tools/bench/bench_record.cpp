#include "bench_record.hpp"

#include <map>
#include <tuple>

#include "json_writer.hpp"

namespace spanshade::bench {
namespace {

void string_list(JsonWriter& w, const char* key, const std::vector<std::string>& v) {
  w.key(key);
  w.begin_array();
  for (const auto& s : v) w.value(s);
  w.end_array();
}

void write_record(JsonWriter& w, const Record& r) {
  w.begin_object();
  w.key("kind"), w.value(r.kind);
  w.key("mesh"), w.value(r.mesh);
  w.key("triangles"), w.value(r.triangles);
  w.key("view"), w.value(r.view);
  w.key("material"), w.value(r.material);
  w.key("lights"), w.value(r.lights);
  w.key("viewer"), w.value(r.viewer);
  w.key("width"), w.value(r.width);
  w.key("height"), w.value(r.height);
  w.key("method"), w.value(r.method);
  w.key("isa"), w.value(r.isa);
  w.key("entry"), w.value(r.entry);
  w.key("tolerance_lsb"), w.value(r.tolerance_lsb);
  w.key("spans"), w.value(r.spans);
  w.key("pixels"), w.value(r.pixels);
  w.key("mean_span_px"), w.value(r.mean_span_px);
  w.key("captured_spans"), w.value(r.captured_spans);
  w.key("mean_captured_span_px"), w.value(r.mean_captured_span_px);
  w.key("rounds"), w.value(r.rounds);
  w.key("ns_per_pixel_median"), w.value(r.ns_per_pixel_median);
  w.key("ns_per_pixel_min"), w.value(r.ns_per_pixel_min);
  w.key("ns_per_pixel_max"), w.value(r.ns_per_pixel_max);
  w.key("ms_per_frame_median"), w.value(r.ms_per_frame_median);
  w.key("speedup_vs_exact"), w.value(r.speedup_vs_exact);
  w.key("speedup_vs_exact_naive"), w.value(r.speedup_vs_exact_naive);
  w.key("max_err_lsb"), w.value(r.max_err_lsb);
  w.key("p999_err_lsb"), w.value(r.p999_err_lsb);
  w.key("max_err_lsb_slerp"), w.value(r.max_err_lsb_slerp);
  w.key("p999_err_lsb_slerp"), w.value(r.p999_err_lsb_slerp);
  w.key("within_contract"), w.value(r.within_contract);
  w.key("threads"), w.value(r.threads);
  if (r.kind == "frame") {
    w.key("pass"), w.value(r.pass);
    w.key("rasterized_pixels"), w.value(r.rasterized_pixels);
  }
  w.end_object();
}

}  // namespace

void write_bench_json(std::FILE* out, const RunInfo& info, const std::vector<Record>& records) {
  JsonWriter w(out);
  w.begin_object();
  w.key("schema"), w.value("spanshade-bench/1");
  w.key("metadata");
  w.begin_object();
  w.key("cpu_model"), w.value(info.cpu_model);
  w.key("cpu_mhz_cpuinfo"), w.value(info.cpu_mhz_cpuinfo);
  w.key("tsc_mhz_calibrated"), w.value(info.tsc_mhz_calibrated);
  w.key("pinned_cpu"), w.value(info.pinned_cpu);
  w.key("compiler"), w.value(info.compiler);
  w.key("flags"), w.value(info.flags);
  w.key("commit"), w.value(info.commit);
  w.key("date"), w.value(info.date);
  w.key("command_line"), w.value(info.command_line);
  w.key("default_isa"), w.value(info.default_isa);
  w.key("quick"), w.value(info.quick);
  w.key("rounds"), w.value(info.rounds);
  w.key("frame_rounds"), w.value(info.frame_rounds);
  w.key("batch_spans"), w.value(info.batch_spans);
  w.key("frame_threads");
  w.begin_array();
  for (int t : info.frame_threads) w.value(t);
  w.end_array();
  string_list(w, "isas", info.isas);
  string_list(w, "methods", info.methods);
  string_list(w, "meshes", info.meshes);
  string_list(w, "sizes", info.sizes);
  w.key("tolerances_lsb");
  w.begin_array();
  for (double t : info.tolerances) w.value(t);
  w.end_array();
  w.key("views");
  w.begin_array();
  for (int v : info.views) w.value(v);
  w.end_array();
  w.key("elapsed_s"), w.value(info.elapsed_s);
  w.end_object();
  w.key("records");
  w.begin_array();
  for (const Record& r : records) write_record(w, r);
  w.end_array();
  w.end_object();
}

void fill_speedups(std::vector<Record>& records) {
  using Key =
      std::tuple<std::string, std::string, int, std::string, std::string, int, int, std::string, int, std::string>;
  auto key = [](const Record& r, const std::string& method) {
    return Key{r.kind,  r.mesh,   r.view, r.material, r.lights + "/" + r.viewer,
               r.width, r.height, r.isa,  r.threads,  method};
  };
  // The baselines are the faster of their entry points: the strongest exact kernel the project has.
  std::map<Key, double> baseline;
  for (const Record& r : records) {
    if (r.method != "exact" && r.method != "exact-naive") continue;
    const auto it = baseline.find(key(r, r.method));
    if (it == baseline.end() || r.ns_per_pixel_median < it->second) baseline[key(r, r.method)] = r.ns_per_pixel_median;
  }
  for (Record& r : records) {
    const auto e = baseline.find(key(r, "exact"));
    const auto n = baseline.find(key(r, "exact-naive"));
    r.speedup_vs_exact = e != baseline.end() ? e->second / r.ns_per_pixel_median : NAN;
    r.speedup_vs_exact_naive = n != baseline.end() ? n->second / r.ns_per_pixel_median : NAN;
  }
}

}  // namespace spanshade::bench
