// `spanshade render`: rasterize a mesh, shade it with the kernel, write a PNG, and report the error
// against float64 Phong. The image is the fast frame (raster::FrameContext, shade_triangle() per triangle);
// the span capture (raster::rasterize) runs beside it for the statistics, the error map and --capture. The
// rasterizer calls the kernel only through its public API.
#include <spanshade/spanshade.h>
#include <spanshade_raster/camera.hpp>
#include <spanshade_raster/error.hpp>
#include <spanshade_raster/error_map.hpp>
#include <spanshade_raster/frame_context.hpp>
#include <spanshade_raster/mesh_set.hpp>
#include <spanshade_raster/png_io.hpp>
#include <spanshade_raster/procedural.hpp>
#include <spanshade_raster/rasterizer.hpp>
#include <spanshade_raster/shade_frame.hpp>
#include <spanshade_raster/span_capture.hpp>
#include <spanshade_raster/staged_output.hpp>

#include <cstdio>
#include <string>

#include "common.hpp"
#include "scene_options.hpp"

namespace spanshade::cli {
namespace {

constexpr const char* kName = "render";

void usage() {
  std::printf(
      "usage: spanshade render [MESH] [options]\n\n"
      "Rasterizes MESH (.obj .ply .off .stl, or procedural:sphere-N|torus-N|icosphere-N; default: the embedded\n"
      "procedural:%s), shades it with the kernel and reports the error against float64 Phong.\n\n"
      "  --method M          exact-naive exact exact-ieee gouraud lyon angular bisection adaptive floor (exact)\n"
      "  --tolerance T       adaptive's error budget in LSB (0.5)\n"
      "  --size WxH          image size (512x512)\n"
      "  --isa I             scalar sse41 avx2 avx512 (default: the best this CPU has)\n"
      "  -o FILE             write the image as PNG\n"
      "  --error-map FILE    write the per-pixel error against float64 Phong, false colour, legend in LSB\n"
      "  --threads N         split bands of rows across N threads (1); the image is the same for any N\n"
      "  --pass P            visible (depth and ids first, then each covered pixel shaded once) or forward\n"
      "                      (each span shaded as it passes the depth test) (visible)\n"
      "  --view V            fixed view 0..%d orbiting the mesh (0)\n"
      "  --material K        diffuse or specular (diffuse)\n"
      "  --light L           dir:X,Y,Z | point:X,Y,Z | spot:X,Y,Z:DX,DY,DZ:CUTOFF_DEG:EXPONENT, in the mesh's\n"
      "                      normalized frame (bounding sphere centred at 0, radius 1); repeatable, up to 4\n"
      "                      (default: one directional light along the view axis)\n"
      "  --viewer V          infinite or local (local: the camera's own position) (infinite)\n"
      "  --capture FILE      save the frame's spans and visible runs for replay\n",
      raster::kDefaultProcedural, raster::kViewCount - 1);
}

bool parse_size(const std::string& text, long long* w, long long* h) {
  const std::size_t x = text.find('x');
  return x != std::string::npos && parse_int(text.substr(0, x), 0, 1ll << 40, w) &&
         parse_int(text.substr(x + 1), 0, 1ll << 40, h);
}

int run(const Args& args) {
  const Options opt(args);
  if (opt.has("--help")) {
    usage();
    return 0;
  }
  const std::string unknown =
      opt.unknown({"--method", "--tolerance", "--size", "--isa", "-o", "--error-map", "--threads", "--view",
                   "--material", "--capture", "--pass", "--light", "--viewer", "--help"});
  if (!unknown.empty()) return fail(kName, "unknown option '" + unknown + "' (see spanshade render --help)");
  for (const char* flag : {"--method", "--tolerance", "--size", "--isa", "-o", "--error-map", "--threads", "--view",
                           "--material", "--capture", "--pass", "--light", "--viewer"}) {
    if (opt.has(flag) && !opt.value(flag)) return fail(kName, std::string(flag) + " needs a value");
  }
  if (opt.positional().size() > 1) return fail(kName, "more than one mesh given: '" + opt.positional()[1] + "'");

  const std::string material = opt.value("--material").value_or("diffuse");
  if (material != "diffuse" && material != "specular") {
    return fail(kName, "--material '" + material + "': expected diffuse or specular");
  }
  ShadingSetup setup = material_setup(material == "specular");
  std::string error;
  if (!parse_method(opt.value("--method").value_or("exact"), &setup.method, &error)) return fail(kName, error);
  if (opt.value("--tolerance") && !parse_float(*opt.value("--tolerance"), &setup.tolerance_lsb)) {
    return fail(kName, "--tolerance '" + *opt.value("--tolerance") + "': not a number");
  }
  setup.isa = Isa::best;
  if (opt.value("--isa") ? !parse_isa(*opt.value("--isa"), &setup.isa, &error) : !check_isa(Isa::best, &error)) {
    return fail(kName, error);
  }
  long long width = 512, height = 512, threads = 1, view = 0;
  if (opt.value("--size") && !parse_size(*opt.value("--size"), &width, &height)) {
    return fail(kName, "--size '" + *opt.value("--size") + "': expected WxH, e.g. 512x512");
  }
  if (opt.value("--threads") && !parse_int(*opt.value("--threads"), 1, 64, &threads)) {
    return fail(kName, "--threads '" + *opt.value("--threads") + "': expected 1..64");
  }
  if (opt.value("--view") && !parse_int(*opt.value("--view"), 0, raster::kViewCount - 1, &view)) {
    return fail(kName, "--view '" + *opt.value("--view") + "': expected 0.." + std::to_string(raster::kViewCount - 1));
  }

  raster::RenderOptions render_options;
  render_options.intensity = true;  // for the error against float64 Phong
  if (const auto pass = opt.value("--pass")) {
    if (*pass == "forward") {
      render_options.pass = raster::ShadingPass::forward;
    } else if (*pass != "visible") {
      return fail(kName, "--pass '" + *pass + "': expected visible or forward");
    }
  }

  SceneSpec lighting;
  const auto viewer = opt.value("--viewer");
  if (!parse_scene(opt.values("--light"), viewer ? &*viewer : nullptr, &lighting, &error)) return fail(kName, error);

  try {
    raster::check_image_size(width, height);
    const raster::MeshSource source =
        opt.positional().empty()
            ? raster::mesh_source_from_arg(std::string(raster::kProceduralPrefix) + raster::kDefaultProcedural)
            : raster::mesh_source_from_arg(opt.positional()[0]);
    const raster::Mesh mesh = raster::load_mesh_source(source);
    const int w = static_cast<int>(width), h = static_cast<int>(height), n = static_cast<int>(threads);
    const raster::Scene scene = raster::make_scene(mesh, raster::View{static_cast<int>(view)}, w, h);
    glm::dvec3 centre;
    double radius = 1.0;
    mesh_frame(mesh.positions, &centre, &radius);
    apply_scene(lighting, scene.camera.view, centre, radius, &setup);
    Shader shader;
    const Status prepared = prepare(setup, &shader);
    if (prepared != Status::ok)
      return fail(kName, std::string("cannot prepare the shader: ") + status_message(prepared));
    raster::FrameContext context(n);
    const raster::FrameStats drawn = context.render(scene, w, h, shader, render_options);
    const raster::Frame frame = raster::rasterize(scene, w, h, n);
    if (drawn.covered_pixels != frame.visible_pixels()) {
      return fail(kName, "internal error: the frame covered " + std::to_string(drawn.covered_pixels) +
                             " pixels, its span capture " + std::to_string(frame.visible_pixels()));
    }
    const std::vector<float> err = raster::error_lsb_triangles(frame, context.intensity(), setup);
    const raster::ErrorStats stats = raster::error_stats(err);
    const double scale = raster::error_scale(stats.max_lsb);

    // Every output is staged and renamed only once all are written: an error leaves none behind.
    raster::StagedOutputs outputs;
    if (opt.value("-o")) raster::write_png(outputs.stage(*opt.value("-o")), context.image());
    if (opt.value("--error-map")) {
      raster::write_png(outputs.stage(*opt.value("--error-map")), raster::error_map_image(err, w, h, scale));
    }
    if (opt.value("--capture")) raster::write_capture(outputs.stage(*opt.value("--capture")), {frame});
    outputs.commit();

    std::printf("mesh: %s (%zu vertices, %zu degenerate triangles dropped)\n", mesh.name.c_str(), mesh.positions.size(),
                mesh.dropped_degenerate);
    std::printf("setup: method %s, isa %s, material %s, lights %s, viewer %s, view %lld, %lldx%lld, %lld thread%s\n",
                method_name(setup.method), isa_name(shader_isa(shader)), material.c_str(),
                lighting.lights_label().c_str(), lighting.viewer_label().c_str(), view, width, height, threads,
                threads == 1 ? "" : "s");
    std::printf("raster: %s pass, back faces %s, %u triangles drawn, %u culled or outside, %llu pixels shaded\n",
                raster::shading_pass_name(render_options.pass),
                scene.cull_back_faces ? "culled (closed mesh)" : "two-sided (open mesh)", drawn.triangles_drawn,
                drawn.triangles_culled, static_cast<unsigned long long>(drawn.shaded_pixels));
    if (method_uses_tolerance(setup.method)) std::printf("tolerance: %g LSB\n", double(setup.tolerance_lsb));
    std::printf("triangles: %u\n", frame.triangle_count);
    std::printf("spans: %zu\n", frame.spans.size());
    std::printf("mean span length: %.2f px\n", frame.mean_span_length());
    std::printf("visible runs: %zu (%llu pixels shaded)\n", frame.visible.size(),
                static_cast<unsigned long long>(stats.pixels));
    std::printf("error vs float64 Phong: max %.4g LSB, mean %.4g LSB, p99.9 %.4g LSB\n", stats.max_lsb, stats.mean_lsb,
                stats.p999_lsb);
    if (opt.value("-o")) std::printf("image: %s\n", opt.value("-o")->c_str());
    if (opt.value("--error-map"))
      std::printf("error map: %s (colour scale 0 .. %g LSB)\n", opt.value("--error-map")->c_str(), scale);
    if (opt.value("--capture")) std::printf("capture: %s\n", opt.value("--capture")->c_str());
    return 0;
  } catch (const raster::Error& e) {
    return fail(kName, e.what());
  } catch (const std::bad_alloc&) {
    return fail(kName, "out of memory");
  }
}

const Register reg{{kName, "rasterize a mesh, shade it, write a PNG and the error against float64 Phong", &run}};

}  // namespace
}  // namespace spanshade::cli
