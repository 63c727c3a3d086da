// spanshade_llvmpipe: the report's reference renderer. Renders the scene `spanshade bench` times (mesh, fixed
// view, material, light, image size) with Mesa's llvmpipe, the CPU OpenGL renderer a user wanting per-pixel
// Phong on a CPU would pick: EGL surfaceless, OpenGL 4.5 core, an FBO (RGBA8 + 24-bit depth), back faces
// culled exactly where spanshade culls them (closed meshes), per-pixel Blinn-Phong in the fragment shader with
// the same model and constants as the kernel (perspective-correct normal, normalized per fragment), and a
// constant-colour pass (the same geometry, no lighting: llvmpipe's raster floor). Each pass is timed over
// `--rounds` frames (glClear + glDrawElements + glFinish) after warm-up frames; the covered pixels are counted
// from the read-back image and the Phong image is compared with spanshade's own frame of the same scene
// (raster::FrameContext, `exact`). Raster threads: LP_NUM_THREADS (set from --threads before EGL starts).
//
//   spanshade_llvmpipe --mesh FILE|procedural:NAME [--view V] [--size N] [--material diffuse|specular]
//                      [--threads N] [--rounds N] [--json FILE] [--png FILE]
//
// Prints one JSON object (to --json FILE, or stdout). Exits 3 with a message when no llvmpipe context can be
// made (the report then says why it has no comparison).
#include <spanshade/spanshade.h>
#include <spanshade_raster/error.hpp>
#include <spanshade_raster/frame_context.hpp>
#include <spanshade_raster/mesh_set.hpp>
#include <spanshade_raster/png_io.hpp>
#include <spanshade_raster/rasterizer.hpp>

#define EGL_EGLEXT_PROTOTYPES
#include <EGL/egl.h>
#include <EGL/eglext.h>
#define GL_GLEXT_PROTOTYPES
#include <GL/glcorearb.h>

#include <glm/geometric.hpp>
#include <glm/gtc/type_ptr.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "common.hpp"

namespace {

using spanshade::raster::Image;

[[noreturn]] void die(int code, const std::string& message) {
  std::fprintf(stderr, "spanshade_llvmpipe: %s\n", message.c_str());
  std::exit(code);
}

const char* kVertex = R"(#version 450 core
layout(location = 0) in vec3 position;
layout(location = 1) in vec3 normal;
uniform mat4 clip_from_world;
uniform mat3 view_from_world;
out vec3 view_normal;
void main() {
  gl_Position = clip_from_world * vec4(position, 1.0);
  view_normal = view_from_world * normal;
}
)";

// The kernel's model (spanshade.h): I = ambient + sum kd max(N.L, 0) + ks max(N.H, 0)^n, clamp to [0, 1],
// rgba = round(255 clamp(I colour)). Two-sided: a back face's normal is flipped, as spanshade does for open
// meshes (closed ones have their back faces culled).
const char* kPhong = R"(#version 450 core
in vec3 view_normal;
uniform vec3 light_dir, half_dir, colour;
uniform float ambient, kd, ks, exponent;
out vec4 frag;
void main() {
  vec3 n = normalize(gl_FrontFacing ? view_normal : -view_normal);
  float i = ambient + kd * max(dot(n, light_dir), 0.0);
  if (ks > 0.0) i += ks * pow(max(dot(n, half_dir), 0.0), exponent);
  frag = vec4(clamp(i, 0.0, 1.0) * colour, 1.0);
}
)";

const char* kConstant = R"(#version 450 core
in vec3 view_normal;
uniform vec3 colour;
out vec4 frag;
void main() { frag = vec4(colour, 1.0); }
)";

GLuint compile(GLenum kind, const char* source) {
  const GLuint s = glCreateShader(kind);
  glShaderSource(s, 1, &source, nullptr);
  glCompileShader(s);
  GLint ok = 0;
  glGetShaderiv(s, GL_COMPILE_STATUS, &ok);
  if (!ok) {
    char log[2048];
    glGetShaderInfoLog(s, sizeof log, nullptr, log);
    die(2, std::string("shader: ") + log);
  }
  return s;
}

GLuint program(const char* fragment) {
  const GLuint p = glCreateProgram();
  glAttachShader(p, compile(GL_VERTEX_SHADER, kVertex));
  glAttachShader(p, compile(GL_FRAGMENT_SHADER, fragment));
  glLinkProgram(p);
  GLint ok = 0;
  glGetProgramiv(p, GL_LINK_STATUS, &ok);
  if (!ok) die(2, "program does not link");
  return p;
}

struct Timing {
  double median_ms = 0, min_ms = 0, max_ms = 0;
};

Timing time_frames(int rounds, GLsizei index_count) {
  std::vector<double> ms;
  for (int r = -3; r < rounds; ++r) {  // three warm-up frames (shader compilation on first draw, caches)
    const auto t0 = std::chrono::steady_clock::now();
    glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
    glDrawElements(GL_TRIANGLES, index_count, GL_UNSIGNED_INT, nullptr);
    glFinish();
    const auto t1 = std::chrono::steady_clock::now();
    if (r >= 0) ms.push_back(std::chrono::duration<double, std::milli>(t1 - t0).count());
  }
  std::sort(ms.begin(), ms.end());
  Timing t;
  t.median_ms = ms.size() % 2 ? ms[ms.size() / 2] : 0.5 * (ms[ms.size() / 2 - 1] + ms[ms.size() / 2]);
  t.min_ms = ms.front();
  t.max_ms = ms.back();
  return t;
}

// The FBO's pixels top row first, packed as the kernel packs them (r | g << 8 | b << 16 | a << 24).
Image read_image(int w, int h) {
  Image img;
  img.width = w;
  img.height = h;
  img.rgba.resize(static_cast<std::size_t>(w) * h);
  std::vector<std::uint32_t> rows(img.rgba.size());
  glReadPixels(0, 0, w, h, GL_RGBA, GL_UNSIGNED_BYTE, rows.data());
  for (int y = 0; y < h; ++y) {
    std::memcpy(&img.rgba[static_cast<std::size_t>(y) * w], &rows[static_cast<std::size_t>(h - 1 - y) * w],
                static_cast<std::size_t>(w) * 4);
  }
  return img;
}

std::uint64_t covered(const Image& img) {
  std::uint64_t n = 0;
  for (std::uint32_t p : img.rgba) n += p != spanshade::raster::kBackground;
  return n;
}

void json_timing(std::FILE* f, const char* name, const Timing& t, std::uint64_t px, bool comma) {
  std::fprintf(f,
               "  \"%s\": {\"ms_median\": %.6g, \"ms_min\": %.6g, \"ms_max\": %.6g, \"covered_pixels\": %llu, "
               "\"ns_per_pixel_median\": %.6g, \"ns_per_pixel_min\": %.6g}%s\n",
               name, t.median_ms, t.min_ms, t.max_ms, static_cast<unsigned long long>(px),
               px ? t.median_ms * 1e6 / double(px) : 0.0, px ? t.min_ms * 1e6 / double(px) : 0.0, comma ? "," : "");
}

}  // namespace

int main(int argc, char** argv) {
  std::string mesh_arg, json_path, png_path, material = "specular";
  long long view = 0, size = 1024, threads = 1, rounds = 15;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    const char* v = i + 1 < argc ? argv[i + 1] : nullptr;
    auto need = [&]() -> std::string {
      if (!v) die(2, a + " needs a value");
      ++i;
      return v;
    };
    if (a == "--mesh")
      mesh_arg = need();
    else if (a == "--json")
      json_path = need();
    else if (a == "--png")
      png_path = need();
    else if (a == "--material")
      material = need();
    else if (a == "--view") {
      if (!spanshade::cli::parse_int(need(), 0, spanshade::raster::kViewCount - 1, &view)) die(2, "bad --view");
    } else if (a == "--size") {
      if (!spanshade::cli::parse_int(need(), 16, 8192, &size)) die(2, "bad --size");
    } else if (a == "--threads") {
      if (!spanshade::cli::parse_int(need(), 1, 64, &threads)) die(2, "bad --threads");
    } else if (a == "--rounds") {
      if (!spanshade::cli::parse_int(need(), 1, 10000, &rounds)) die(2, "bad --rounds");
    } else
      die(2, "unknown argument '" + a + "'");
  }
  if (mesh_arg.empty()) die(2, "--mesh is required");
  if (material != "diffuse" && material != "specular") die(2, "--material: diffuse or specular");
  const int w = static_cast<int>(size), h = static_cast<int>(size);

  // llvmpipe reads these when the EGL display starts.
  setenv("LP_NUM_THREADS", std::to_string(threads).c_str(), 1);
  setenv("LIBGL_ALWAYS_SOFTWARE", "1", 1);
  setenv("GALLIUM_DRIVER", "llvmpipe", 1);

  spanshade::raster::Mesh mesh;
  try {
    mesh = spanshade::raster::load_mesh_source(spanshade::raster::mesh_source_from_arg(mesh_arg));
  } catch (const spanshade::raster::Error& e) {
    die(2, e.what());
  }
  const spanshade::raster::Scene scene = spanshade::raster::make_scene(mesh, spanshade::raster::View{int(view)}, w, h);
  const spanshade::ShadingSetup setup = spanshade::cli::material_setup(material == "specular");

  EGLDisplay dpy = eglGetPlatformDisplay(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
  EGLint major = 0, minor = 0;
  if (dpy == EGL_NO_DISPLAY || !eglInitialize(dpy, &major, &minor))
    die(3, "no EGL surfaceless display (Mesa's libegl-mesa0)");
  if (!eglBindAPI(EGL_OPENGL_API)) die(3, "EGL cannot bind OpenGL");
  // Rendering goes to an FBO: no surface, so no config is needed (EGL_KHR_no_config_context) when none fits.
  const EGLint config_attrs[] = {EGL_SURFACE_TYPE, EGL_PBUFFER_BIT, EGL_RENDERABLE_TYPE, EGL_OPENGL_BIT, EGL_NONE};
  EGLConfig config = EGL_NO_CONFIG_KHR;
  EGLint n_configs = 0;
  if (!eglChooseConfig(dpy, config_attrs, &config, 1, &n_configs) || n_configs < 1) config = EGL_NO_CONFIG_KHR;
  const EGLint ctx_attrs[] = {
      EGL_CONTEXT_MAJOR_VERSION,           4,       EGL_CONTEXT_MINOR_VERSION, 5, EGL_CONTEXT_OPENGL_PROFILE_MASK,
      EGL_CONTEXT_OPENGL_CORE_PROFILE_BIT, EGL_NONE};
  EGLContext ctx = eglCreateContext(dpy, config, EGL_NO_CONTEXT, ctx_attrs);
  if (ctx == EGL_NO_CONTEXT || !eglMakeCurrent(dpy, EGL_NO_SURFACE, EGL_NO_SURFACE, ctx))
    die(3, "no OpenGL 4.5 core context");
  const std::string renderer = reinterpret_cast<const char*>(glGetString(GL_RENDERER));
  const std::string version = reinterpret_cast<const char*>(glGetString(GL_VERSION));
  if (renderer.find("llvmpipe") == std::string::npos) die(3, "the renderer is '" + renderer + "', not llvmpipe");

  GLuint fbo, colour_rb, depth_rb;
  glGenFramebuffers(1, &fbo);
  glBindFramebuffer(GL_FRAMEBUFFER, fbo);
  glGenRenderbuffers(1, &colour_rb);
  glBindRenderbuffer(GL_RENDERBUFFER, colour_rb);
  glRenderbufferStorage(GL_RENDERBUFFER, GL_RGBA8, w, h);
  glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, colour_rb);
  glGenRenderbuffers(1, &depth_rb);
  glBindRenderbuffer(GL_RENDERBUFFER, depth_rb);
  glRenderbufferStorage(GL_RENDERBUFFER, GL_DEPTH_COMPONENT24, w, h);
  glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, depth_rb);
  if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE) die(3, "incomplete framebuffer");
  glViewport(0, 0, w, h);

  GLuint vao, vbo[2], ibo;
  glGenVertexArrays(1, &vao);
  glBindVertexArray(vao);
  glGenBuffers(2, vbo);
  glBindBuffer(GL_ARRAY_BUFFER, vbo[0]);
  glBufferData(GL_ARRAY_BUFFER, GLsizeiptr(mesh.positions.size() * sizeof(glm::vec3)), mesh.positions.data(),
               GL_STATIC_DRAW);
  glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, 0, nullptr);
  glEnableVertexAttribArray(0);
  glBindBuffer(GL_ARRAY_BUFFER, vbo[1]);
  glBufferData(GL_ARRAY_BUFFER, GLsizeiptr(mesh.normals.size() * sizeof(glm::vec3)), mesh.normals.data(),
               GL_STATIC_DRAW);
  glVertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, 0, nullptr);
  glEnableVertexAttribArray(1);
  glGenBuffers(1, &ibo);
  glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, ibo);
  glBufferData(GL_ELEMENT_ARRAY_BUFFER, GLsizeiptr(mesh.triangles.size() * sizeof(glm::uvec3)), mesh.triangles.data(),
               GL_STATIC_DRAW);
  const GLsizei index_count = static_cast<GLsizei>(mesh.triangles.size() * 3);

  glEnable(GL_DEPTH_TEST);
  glDepthFunc(GL_LESS);
  if (scene.cull_back_faces) {
    glEnable(GL_CULL_FACE);
    glCullFace(GL_BACK);
  }
  const std::uint32_t bg = spanshade::raster::kBackground;
  glClearColor(float(bg & 0xff) / 255.0f, float(bg >> 8 & 0xff) / 255.0f, float(bg >> 16 & 0xff) / 255.0f, 1.0f);

  const glm::mat4 clip_from_world(scene.camera.projection * scene.camera.view);
  const glm::mat3 view_from_world(glm::mat4(scene.camera.view));
  const glm::vec3 l = glm::normalize(
      glm::vec3(setup.lights[0].direction[0], setup.lights[0].direction[1], setup.lights[0].direction[2]));
  const glm::vec3 v(setup.viewer.direction[0], setup.viewer.direction[1], setup.viewer.direction[2]);
  const glm::vec3 hv = glm::normalize(l + glm::normalize(v));
  const float* colour = setup.material.colour;
  auto common_uniforms = [&](GLuint p) {
    glUseProgram(p);
    glUniformMatrix4fv(glGetUniformLocation(p, "clip_from_world"), 1, GL_FALSE, glm::value_ptr(clip_from_world));
    glUniformMatrix3fv(glGetUniformLocation(p, "view_from_world"), 1, GL_FALSE, glm::value_ptr(view_from_world));
    glUniform3fv(glGetUniformLocation(p, "colour"), 1, colour);
  };

  const GLuint constant = program(kConstant);
  common_uniforms(constant);
  const Timing t_const = time_frames(static_cast<int>(rounds), index_count);
  const std::uint64_t px_const = covered(read_image(w, h));

  const GLuint phong = program(kPhong);
  common_uniforms(phong);
  glUniform3fv(glGetUniformLocation(phong, "light_dir"), 1, glm::value_ptr(l));
  glUniform3fv(glGetUniformLocation(phong, "half_dir"), 1, glm::value_ptr(hv));
  glUniform1f(glGetUniformLocation(phong, "ambient"), setup.material.ambient);
  glUniform1f(glGetUniformLocation(phong, "kd"), setup.material.diffuse * setup.lights[0].intensity);
  glUniform1f(glGetUniformLocation(phong, "ks"), setup.material.specular * setup.lights[0].intensity);
  glUniform1f(glGetUniformLocation(phong, "exponent"), setup.material.exponent);
  const Timing t_phong = time_frames(static_cast<int>(rounds), index_count);
  const Image gl_image = read_image(w, h);
  const std::uint64_t px_phong = covered(gl_image);
  if (glGetError() != GL_NO_ERROR) die(3, "an OpenGL call failed");

  // spanshade's frame of the same scene, for the comparison.
  spanshade::ShadingSetup exact = setup;
  exact.method = spanshade::Method::exact;
  spanshade::Shader shader;
  if (spanshade::prepare(exact, &shader) != spanshade::Status::ok) die(2, "cannot prepare the shader");
  spanshade::raster::FrameContext frame;
  frame.render(scene, w, h, shader);
  const Image ours = frame.image();
  std::uint64_t only_gl = 0, only_ours = 0, both = 0, over1 = 0, over2 = 0;
  int max_diff = 0;
  double sum_diff = 0.0;
  for (std::size_t i = 0; i < ours.rgba.size(); ++i) {
    const bool a = gl_image.rgba[i] != bg, b = ours.rgba[i] != bg;
    only_gl += a && !b;
    only_ours += b && !a;
    if (!(a && b)) continue;
    ++both;
    int d = 0;
    for (int c = 0; c < 3; ++c) {
      d = std::max(d, std::abs(int(gl_image.rgba[i] >> (8 * c) & 0xff) - int(ours.rgba[i] >> (8 * c) & 0xff)));
    }
    max_diff = std::max(max_diff, d);
    sum_diff += d;
    over1 += d > 1;
    over2 += d > 2;
  }
  if (!png_path.empty()) spanshade::raster::write_png(png_path, gl_image);

  std::FILE* out = json_path.empty() ? stdout : std::fopen(json_path.c_str(), "w");
  if (out == nullptr) die(2, "cannot write " + json_path);
  std::fprintf(out, "{\n  \"schema\": \"spanshade-llvmpipe/1\",\n");
  std::fprintf(out, "  \"renderer\": \"%s\",\n  \"gl_version\": \"%s\",\n", renderer.c_str(), version.c_str());
  std::fprintf(out, "  \"lp_num_threads\": %lld,\n  \"mesh\": \"%s\",\n  \"triangles\": %zu,\n  \"view\": %lld,\n",
               threads, spanshade::raster::mesh_source_from_arg(mesh_arg).name.c_str(), mesh.triangles.size(), view);
  std::fprintf(out, "  \"width\": %d,\n  \"height\": %d,\n  \"material\": \"%s\",\n  \"cull_back_faces\": %s,\n", w, h,
               material.c_str(), scene.cull_back_faces ? "true" : "false");
  std::fprintf(out, "  \"normals\": \"perspective\",\n  \"rounds\": %lld,\n", rounds);
  json_timing(out, "constant", t_const, px_const, true);
  json_timing(out, "phong", t_phong, px_phong, true);
  std::fprintf(
      out,
      "  \"compare\": {\"spanshade_covered\": %llu, \"both\": %llu, \"only_llvmpipe\": %llu, \"only_spanshade\": %llu, "
      "\"max_channel_diff\": %d, \"mean_channel_diff\": %.4g, \"pixels_diff_over_1\": %llu, \"pixels_diff_over_2\": "
      "%llu}\n}\n",
      static_cast<unsigned long long>(frame.stats().covered_pixels), static_cast<unsigned long long>(both),
      static_cast<unsigned long long>(only_gl), static_cast<unsigned long long>(only_ours), max_diff,
      both ? sum_diff / double(both) : 0.0, static_cast<unsigned long long>(over1),
      static_cast<unsigned long long>(over2));
  if (out != stdout) std::fclose(out);
  eglMakeCurrent(dpy, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
  eglDestroyContext(dpy, ctx);
  eglTerminate(dpy);
  return 0;
}
