// `spanshade bench`: every method x ISA x tolerance on captured frames of real meshes.
//
// For each mesh, view, size and material the frame is rasterized once (capture_frame); its depth-visible
// runs are then shaded with every configuration through shade_spans() (one batch per row), first
// untimed to measure the error per pixel against float64 Phong (and slerp), then timed in interleaved,
// shuffled rounds. The whole frame (raster::FrameContext::render: setup, depth pass, shade_triangle()) is
// timed too for every method (adaptive at 0.5 LSB) on one thread and on --threads N (default: every CPU the
// process may use; the extra threads are pinned to the other CPUs).
// Speedups are ratios of medians measured in the same rounds, against exact and exact-naive at the same
// ISA. The process is pinned to one CPU. Timings are recorded, never judged.
#include <spanshade_raster/camera.hpp>
#include <spanshade_raster/error.hpp>
#include <spanshade_raster/frame_context.hpp>
#include <spanshade_raster/mesh_set.hpp>
#include <spanshade_raster/rasterizer.hpp>

#include <algorithm>
#include <cmath>
#include <memory>
#include <cstdio>
#include <exception>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

#include "bench_configs.hpp"
#include "bench_record.hpp"
#include "bench_support.hpp"
#include "common.hpp"
#include "frame_bench.hpp"
#include "interleaved.hpp"
#include "scene_options.hpp"

namespace spanshade::cli {
namespace {

constexpr const char* kName = "bench";

void usage() {
  std::printf(
      "usage: spanshade bench [--mesh FILE|procedural:NAME]... [--json FILE] [--quick] [--isa ISA]\n"
      "                       [--size N]... [--rounds N] [--frame-rounds N] [--cpu N] [--threads N]\n"
      "                       [--pass visible|forward]\n\n"
      "Times every shading method x ISA x tolerance on captured frames of each mesh (default: the default\n"
      "mesh set), views 0-2, sizes 1024x1024 and 512x512, materials diffuse and specular (n = 32), and the\n"
      "whole frame (raster + shade, shade_triangle() per triangle) for every method (adaptive at 0.5 LSB) on 1 and\n"
      "N threads. Prints a summary; --json FILE writes every record with the run's metadata.\n\n"
      "  --quick          CI mode: view 0, 512x512 only, 3 rounds (same code path; under a minute)\n"
      "  --isa ISA        only this ISA (scalar, sse41, avx2, avx512; one the CPU lacks is an error)\n"
      "  --size N         frames of N x N pixels instead of the default sizes (repeatable; 16..8192)\n"
      "  --rounds N       interleaved shading rounds per frame (default 15, quick 3)\n"
      "  --frame-rounds N interleaved raster+shade rounds per frame (default 9, quick 2)\n"
      "  --cpu N          pin to CPU N (default: the CPU the command starts on)\n"
      "  --threads N      also time whole frames on N threads (default: the CPUs this process may use; 1: single\n"
      "                   thread only); thread k is pinned to the k-th of those CPUs after --cpu's\n"
      "  --pass P         the whole frame's shading pass: visible (each covered pixel shaded once) or forward\n"

      "  --light L        dir:X,Y,Z | point:X,Y,Z | spot:X,Y,Z:DX,DY,DZ:CUTOFF_DEG:EXPONENT in the mesh's normalized\n"
      "                   frame (repeatable, up to 4)\n"
      "  --viewer V       infinite or local (the camera's position) (infinite)\n"
      "Without --light and --viewer every case runs three scene sets: one directional light along the view axis\n"
      "with an infinite viewer; point:0.4,2.0,0.6 with a local viewer; point:0.4,2.0,0.6 + point:-1.6,1.4,0.4 +\n"
      "spot:0,2.4,0:0,-1,0:35:8 with a local viewer. The two point-light sets run on a budget: meshes of 300-1500\n"
      "triangles, the first view only, at most 7 shading and 3 whole-frame rounds (each record says its rounds).\n"
      "Every JSON record names its scene: `lights` (e.g. \"dir\", \"point+point+spot\") and `viewer`.\n");
}

const std::vector<float> kTolerances = {0.25f, 0.5f, 1.0f, 2.0f};
// The whole frame times adaptive at the library's default tolerance only.
constexpr float kFrameTolerance = 0.5f;
constexpr int kBatchIsRow = 0;  // recorded as batch_spans = 0: one shade_spans() batch per row

struct Plan {
  std::vector<raster::MeshSource> meshes;
  std::vector<Isa> isas;
  std::vector<int> views;
  std::vector<int> sizes;
  bench::CaseOptions options;
  bool quick = false;
  int cpu = -1;
  int threads = 0;  // 0: every allowed CPU
  std::string json_path;
  std::vector<SceneSpec> scenes;  // the lights and viewer of each case
  // Whether scenes[k] is a default point-light scene set, run on the budget below.
  std::vector<bool> budgeted;
};

// The default point-light scene sets are the goal's cells, on a budget (the full report runs them in
// a few minutes): the meshes of 300-1500 triangles, view 0 only (every size), at most 7 shading and 3
// whole-frame rounds. A scene given by --light / --viewer runs on every case of the plan instead.
constexpr long long kBudgetMinTriangles = 300, kBudgetMaxTriangles = 1500;
constexpr int kBudgetRounds = 7, kBudgetFrameRounds = 3;

// The default scene sets (mesh frame: the bounding sphere's centre at the origin, radius 1): the directional
// light along the view axis with an infinite viewer; one point light about the object's size from its centre
// with a local viewer; two point lights plus a spot light, local viewer. The lights sit above the object,
// where every view (elevation 20-50 degrees) sees their lit side and never looks along L = -V (no half
// vector there); the spot's cone (35 degrees, from 2.4 radii away) holds the whole object, whose bounding sphere
// subtends 25 degrees from there, so that no cone edge, a step no float kernel can place exactly, crosses it.
std::vector<SceneSpec> default_scenes() {
  const auto scene = [](std::vector<const char*> lights, bool local) {
    SceneSpec s;
    for (const char* text : lights) {
      LightSpec l;
      std::string error;
      if (!parse_light(text, &l, &error)) throw std::logic_error(error);
      s.lights.push_back(l);
    }
    s.local_viewer = local;
    return s;
  };
  return {scene({}, false), scene({"point:0.4,2.0,0.6"}, true),
          scene({"point:0.4,2.0,0.6", "point:-1.6,1.4,0.4", "spot:0,2.4,0:0,-1,0:35:8"}, true)};
}

bool parse_count(const Options& opt, const char* flag, int* out, std::string* error) {
  const auto v = opt.value(flag);
  if (!v) return true;
  long long n = 0;
  if (!parse_int(*v, 1, 100000, &n)) {
    *error = std::string(flag) + " expects an integer in [1, 100000], got '" + *v + "'";
    return false;
  }
  *out = static_cast<int>(n);
  return true;
}

bool make_plan(const Args& args, Plan* plan, std::string* error) {
  const Options opt(args);
  const std::string bad = opt.unknown({"--mesh", "--json", "--quick", "--isa", "--size", "--rounds", "--frame-rounds",
                                       "--cpu", "--threads", "--pass", "--light", "--viewer", "--help"});
  if (!bad.empty()) {
    *error = "unknown option '" + bad + "' (see spanshade bench --help)";
    return false;
  }
  if (!opt.positional().empty()) {
    *error = "unexpected argument '" + opt.positional().front() + "'";
    return false;
  }
  const auto viewer = opt.value("--viewer");
  if (opt.has("--viewer") && !viewer) {
    *error = "--viewer expects infinite or local";
    return false;
  }
  if (opt.has("--light") || opt.has("--viewer")) {
    SceneSpec scene;
    if (!parse_scene(opt.values("--light"), viewer ? &*viewer : nullptr, &scene, error)) return false;
    plan->scenes = {scene};
    plan->budgeted = {false};
  } else {
    plan->scenes = default_scenes();
    plan->budgeted.assign(plan->scenes.size(), true);
    plan->budgeted[0] = false;  // the directional set: every case
  }
  plan->quick = opt.has("--quick");
  plan->views = plan->quick ? std::vector<int>{0} : std::vector<int>{0, 1, 2};
  plan->sizes = plan->quick ? std::vector<int>{512} : std::vector<int>{1024, 512};
  if (opt.has("--size")) {
    const auto sizes = opt.values("--size");
    if (sizes.empty()) {
      *error = "--size expects a frame side in pixels";
      return false;
    }
    plan->sizes.clear();
    for (const auto& text : sizes) {
      long long n = 0;
      if (!parse_int(text, 16, 8192, &n)) {
        *error = "--size expects an integer in [16, 8192], got '" + text + "'";
        return false;
      }
      plan->sizes.push_back(static_cast<int>(n));
    }
  }
  plan->options.rounds = plan->quick ? 3 : 15;
  plan->options.frame_rounds = plan->quick ? 2 : 9;
  if (!parse_count(opt, "--rounds", &plan->options.rounds, error)) return false;
  if (!parse_count(opt, "--frame-rounds", &plan->options.frame_rounds, error)) return false;
  if (const auto cpu = opt.value("--cpu")) {
    long long n = 0;
    if (!parse_int(*cpu, 0, 4095, &n)) {
      *error = "--cpu expects a CPU number, got '" + *cpu + "'";
      return false;
    }
    plan->cpu = static_cast<int>(n);
  }
  if (opt.has("--threads")) {
    const auto v = opt.value("--threads");
    long long n = 0;
    if (!v || !parse_int(*v, 1, 64, &n)) {
      *error = "--threads expects an integer in [1, 64], got '" + v.value_or("") + "'";
      return false;
    }
    plan->threads = static_cast<int>(n);
  }
  if (opt.has("--pass")) {
    const auto v = opt.value("--pass");
    if (v && *v == "forward") {
      plan->options.pass = raster::ShadingPass::forward;
    } else if (!v || *v != "visible") {
      *error = "--pass expects visible or forward, got '" + v.value_or("") + "'";
      return false;
    }
  }
  if (opt.has("--json")) {
    const auto path = opt.value("--json");
    if (!path || path->empty()) {
      *error = "--json expects a file name";
      return false;
    }
    plan->json_path = *path;
  }
  if (opt.has("--isa")) {
    const auto text = opt.value("--isa");
    Isa isa{};
    if (!text || !parse_isa(*text, &isa, error)) {
      if (!text) *error = "--isa expects an ISA name";
      return false;
    }
    if (isa == Isa::best) isa = default_isa();
    plan->isas = {isa};
  } else {
    for (int i = 0; i < kIsaCount; ++i) {
      if (isa_supported(static_cast<Isa>(i))) plan->isas.push_back(static_cast<Isa>(i));
    }
  }
  const auto mesh_args = opt.values("--mesh");
  if (opt.has("--mesh") && mesh_args.empty()) {
    *error = "--mesh expects a file name or procedural:NAME";
    return false;
  }
  try {
    if (mesh_args.empty()) {
      plan->meshes = raster::default_mesh_set(SPANSHADE_SOURCE_DIR, SPANSHADE_EXTRA_MESH_DIR);
    } else {
      for (const auto& m : mesh_args) plan->meshes.push_back(raster::mesh_source_from_arg(m));
    }
  } catch (const std::exception& e) {
    *error = e.what();
    return false;
  }
  return true;
}

std::string joined_command(const Args& args) {
  std::string s = "spanshade bench";
  for (const auto& a : args) s += " " + a;
  return s;
}

// One line per method x ISA over all cases of a material: pixel-weighted ns/pixel, geometric-mean speedup
// against exact at the same ISA, and the largest error.
void print_summary(const std::vector<bench::Record>& records) {
  struct Acc {
    double time_ns = 0.0, pixels = 0.0, log_speedup = 0.0, max_err = 0.0;
    int n = 0;
  };
  std::map<std::string, Acc> acc;
  std::vector<std::string> order;
  for (const auto& r : records) {
    if (r.kind != "shade") continue;
    std::string label = r.method;
    if (!std::isnan(r.tolerance_lsb)) {
      char buf[32];
      std::snprintf(buf, sizeof buf, "@%g", r.tolerance_lsb);
      label += buf;
    }
    if (r.entry != "spans") label += "/" + r.entry;
    const std::string key = r.lights + "/" + r.viewer + " " + r.material + " " + r.isa + " " + label;
    if (acc.find(key) == acc.end()) order.push_back(key);
    Acc& a = acc[key];
    a.time_ns += r.ns_per_pixel_median * double(r.pixels);
    a.pixels += double(r.pixels);
    a.log_speedup += std::log(r.speedup_vs_exact);
    a.max_err = std::max(a.max_err, r.max_err_lsb);
    ++a.n;
  }
  std::printf("%-24s %-9s %-7s %-26s %10s %12s %12s\n", "lights/viewer", "material", "isa", "method", "ns/pixel",
              "vs exact", "max err LSB");
  for (const auto& key : order) {
    const Acc& a = acc[key];
    char scene[64], material[16], isa[16], label[48];
    std::sscanf(key.c_str(), "%63s %15s %15s %47s", scene, material, isa, label);
    std::printf("%-24s %-9s %-7s %-26s %10.3f %11.2fx %12.4g\n", scene, material, isa, label, a.time_ns / a.pixels,
                std::exp(a.log_speedup / a.n), a.max_err);
  }
}

int run(const Args& args) {
  for (const auto& a : args) {
    if (a == "--help" || a == "-h") {
      usage();
      return 0;
    }
  }
  Plan plan;
  std::string error;
  if (!make_plan(args, &plan, &error)) return fail(kName, error);

  bench::RunInfo info;
  std::vector<int> cpus = bench::allowed_cpus();  // before pinning narrows them to one
  info.pinned_cpu = bench::pin_to_cpu(plan.cpu, &error);
  if (info.pinned_cpu < 0) return fail(kName, error);
  // Worker k of a frame context pins itself to cpus[k]: the pinned CPU first, then the others.
  cpus.erase(std::remove(cpus.begin(), cpus.end(), info.pinned_cpu), cpus.end());
  cpus.insert(cpus.begin(), info.pinned_cpu);
  const int many = plan.threads > 0 ? plan.threads : static_cast<int>(cpus.size());
  std::vector<std::unique_ptr<raster::FrameContext>> owned;
  std::vector<raster::FrameContext*> contexts;
  for (int n : many > 1 ? std::vector<int>{1, many} : std::vector<int>{1}) {
    owned.push_back(std::make_unique<raster::FrameContext>(n, cpus));
    contexts.push_back(owned.back().get());
    info.frame_threads.push_back(n);
  }
  info.cpu_model = bench::cpu_model();
  info.cpu_mhz_cpuinfo = bench::cpuinfo_mhz_hz() * 1e-6;
  info.tsc_mhz_calibrated = bench::calibrate_tsc_hz(0.1) * 1e-6;
  info.compiler = bench::compiler_id();
  info.flags = bench::build_flags();
  info.commit = bench::source_commit();
  info.date = bench::utc_now_iso8601();
  info.command_line = joined_command(args);
  info.default_isa = isa_name(default_isa());
  info.quick = plan.quick;
  info.rounds = plan.options.rounds;
  info.frame_rounds = plan.options.frame_rounds;
  info.batch_spans = kBatchIsRow;
  for (Isa i : plan.isas) info.isas.push_back(isa_name(i));
  for (int m = 0; m < kMethodCount; ++m) info.methods.push_back(method_name(static_cast<Method>(m)));
  for (float t : kTolerances) info.tolerances.push_back(t);
  info.views = plan.views;
  for (int s : plan.sizes) info.sizes.push_back(std::to_string(s) + "x" + std::to_string(s));

  const double t_start = bench::now_seconds();
  std::vector<bench::Record> records;
  std::size_t budgeted_sets = 0;
  for (bool b : plan.budgeted) budgeted_sets += b ? 1 : 0;
  // (at most: the budgeted sets skip meshes outside their triangle range)
  const std::size_t total_cases = plan.meshes.size() * plan.sizes.size() * 2 *
                                  ((plan.scenes.size() - budgeted_sets) * plan.views.size() + budgeted_sets);
  std::size_t case_no = 0;
  try {
    for (const auto& source : plan.meshes) {
      const raster::Mesh mesh = raster::load_mesh_source(source);
      info.meshes.push_back(source.name);
      for (int view : plan.views) {
        for (int size : plan.sizes) {
          const raster::Scene scene = raster::make_scene(mesh, raster::View{view}, size, size);
          const raster::Frame frame = raster::rasterize(scene, size, size);
          for (std::size_t set = 0; set < plan.scenes.size(); ++set) {
            const SceneSpec& lighting = plan.scenes[set];
            const long long triangles = static_cast<long long>(mesh.triangles.size());
            bench::CaseOptions options = plan.options;
            if (plan.budgeted[set]) {
              if (view != plan.views.front() || triangles < kBudgetMinTriangles || triangles > kBudgetMaxTriangles)
                continue;
              options.rounds = std::min(options.rounds, kBudgetRounds);
              options.frame_rounds = std::min(options.frame_rounds, kBudgetFrameRounds);
            }
            for (bool specular : {false, true}) {
              ++case_no;
              bench::CaseInfo ci{source.name, static_cast<long long>(mesh.triangles.size()),
                                 view,        specular ? "specular" : "diffuse",
                                 size,        size};
              char head[256];
              std::snprintf(head, sizeof head,
                            "bench [%zu/<=%zu] %s (%lld tris) view %d %dx%d %s, %s/%s, %zu px:", case_no, total_cases,
                            ci.mesh.c_str(), ci.triangles, view, size, size, ci.material.c_str(),
                            lighting.lights_label().c_str(), lighting.viewer_label().c_str(),
                            static_cast<std::size_t>(frame.visible_pixels()));
              std::fprintf(stderr, "%s checking and timing\n", head);
              options.progress = [&](const std::string& what) { std::fprintf(stderr, "%s %s\n", head, what.c_str()); };
              options.seed = static_cast<std::uint32_t>(case_no);
              ShadingSetup material = material_setup(specular);
              glm::dvec3 centre;
              double radius = 1.0;
              mesh_frame(mesh.positions, &centre, &radius);
              apply_scene(lighting, scene.camera.view, centre, radius, &material);
              std::vector<bench::Config> configs;
              if (!bench::make_configs(material, plan.isas, kTolerances, &configs, &error)) return fail(kName, error);
              if (frame.visible.empty()) {
                std::fprintf(stderr, "%s nothing visible, skipped\n", head);
                continue;
              }
              std::vector<bench::Record> shade = bench::bench_shading(ci, frame, configs, material, options);
              for (const auto& r : shade) {
                if (!r.within_contract) {
                  std::fprintf(stderr, "%s warning: %s/%s max error %.4g LSB exceeds the header's bound\n", head,
                               r.method.c_str(), r.isa.c_str(), r.max_err_lsb);
                }
              }
              // One configuration per method and ISA (the frame shades through shade_triangle() whatever the
              // config's entry).
              std::vector<const bench::Config*> frame_configs;
              for (const auto& c : configs) {
                if (c.entry == bench::Entry::spans &&
                    (c.method != Method::adaptive || c.tolerance_lsb == kFrameTolerance)) {
                  frame_configs.push_back(&c);
                }
              }
              options.progress("whole-frame rounds");
              std::vector<bench::Record> whole =
                  bench::bench_whole_frame(ci, scene, frame, frame_configs, contexts, shade, options);
              for (auto* part : {&shade, &whole}) {
                for (bench::Record& r : *part) {
                  r.lights = lighting.lights_label();
                  r.viewer = lighting.viewer_label();
                }
              }
              records.insert(records.end(), shade.begin(), shade.end());
              records.insert(records.end(), whole.begin(), whole.end());
            }
          }
        }
      }
    }
  } catch (const std::exception& e) {
    return fail(kName, e.what());
  }
  info.elapsed_s = bench::now_seconds() - t_start;
  std::fprintf(stderr, "bench: %zu records in %.1f s\n", records.size(), info.elapsed_s);

  print_summary(records);
  if (!plan.json_path.empty()) {
    std::FILE* out = std::fopen(plan.json_path.c_str(), "w");
    if (out == nullptr) return fail(kName, "cannot write '" + plan.json_path + "'");
    bench::write_bench_json(out, info, records);
    if (std::fclose(out) != 0) return fail(kName, "error writing '" + plan.json_path + "'");
  }
  return 0;
}

static Register reg{{kName, "time every method x ISA x tolerance on captured frames (--json for the report)", &run}};

}  // namespace
}  // namespace spanshade::cli
