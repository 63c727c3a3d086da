// Instruction counts of the span kernels under callgrind, for tools/report/loop_instructions.py (which runs
// this program under `valgrind --tool=callgrind --collect-atstart=no` and reads the dumps it asks for):
//   loop/<kernel>/<method>/<isa>/<material>/lights:<n>/out:<output>/len:<L>   kernel: lib (shade_spans) or ref
//       (the reference design of bench/lean_loop.hpp), 16 spans of L pixels, 4 calls;
//   call/<method>/<isa>/<material>/lights:1/out:<output>/len:<L>   16 calls of shade_span(), one span each.
// Each configuration runs once uncounted, then counted, then is dumped under its name. Instructions per vector
// of a pixel loop are the difference between two lengths divided by the vectors added, so the per-span work
// (setup, plumbing) cancels; what is left over is the per-span cost. ISAs the CPU (as valgrind presents it:
// no AVX-512) lacks are skipped. Without valgrind the program runs and counts nothing.
#include <spanshade/spanshade.h>
#include <valgrind/callgrind.h>

#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "lean_loop.hpp"
#include "span_pool.hpp"

namespace spanshade::bench {
namespace {

constexpr int kSpans = 16;  // one setup batch
constexpr int kCalls = 4;
constexpr int kLoopLengths[] = {64, 128};  // multiples of every ISA's width: full vectors only
constexpr int kCallLengths[] = {1, 4, 8, 16};

const char* output_name(lean::Output o) {
  return o == lean::Output::intensity ? "float" : o == lean::Output::rgba ? "rgba" : "both";
}

struct Buffers {
  std::vector<SpanJob> jobs;
  std::vector<float> intensity;
  std::vector<std::uint32_t> rgba;
};
Buffers buffers_for(int length, lean::Output out) {
  Buffers b;
  const std::vector<Span> spans =
      make_unit_end_pool(length, length, 20.0, kSpans * length, 0x10c0u + static_cast<std::uint32_t>(length));
  b.intensity.assign(spans.size() * length, 0.0f);
  b.rgba.assign(spans.size() * length, 0u);
  for (std::size_t k = 0; k < spans.size(); ++k) {
    SpanJob j;
    j.span = spans[k];
    j.intensity = out != lean::Output::rgba ? b.intensity.data() + k * length : nullptr;
    j.rgba = out != lean::Output::intensity ? b.rgba.data() + k * length : nullptr;
    b.jobs.push_back(j);
  }
  return b;
}

// Runs body once uncounted, then `calls` times counted, and dumps the count under name.
std::string g_only;
template <class Body>
void count(const std::string& name, int calls, Body&& body) {
  if (!g_only.empty() && name.find(g_only) == std::string::npos) return;
  body();
  CALLGRIND_TOGGLE_COLLECT;
  for (int k = 0; k < calls; ++k) body();
  CALLGRIND_TOGGLE_COLLECT;
  CALLGRIND_DUMP_STATS_AT(name.c_str());
}

}  // namespace
}  // namespace spanshade::bench

int main(int argc, char** argv) {
  using namespace spanshade;
  using namespace spanshade::bench;
  if (argc > 1) g_only = argv[1];  // count only the configurations whose name contains this
  int configs = 0;
  for (int ii = 0; ii < kIsaCount; ++ii) {
    const Isa isa = static_cast<Isa>(ii);
    if (!isa_supported(isa) ||
        lean::kernel_for(isa, lean::Kind::exact, false, true, lean::Output::intensity) == nullptr) {
      std::printf("skipped %s (not supported here, or no reference design for it)\n", isa_name(isa));
      continue;
    }
    for (Method method : {Method::exact, Method::floor}) {
      for (bool specular : {false, true}) {
        for (int lights : {1, 4}) {
          ShadingSetup setup = lean::comparison_setup(specular, lights);
          setup.method = method;
          setup.isa = isa;
          Shader shader;
          lean::Scene scene;
          if (prepare(setup, &shader) != Status::ok || !lean::scene_of(setup, &scene)) return 1;
          const std::string tail = std::string("/") + method_name(method) + "/" + isa_name(isa) + "/" +
                                   (specular ? "specular" : "diffuse") + "/lights:" + std::to_string(lights);
          for (int o = 0; o < lean::kOutputs; ++o) {
            const auto out = static_cast<lean::Output>(o);
            const lean::Kernel ref = lean::kernel_for(
                isa, method == Method::floor ? lean::Kind::floor : lean::Kind::exact, specular, lights == 1, out);
            for (int len : kLoopLengths) {
              Buffers b = buffers_for(len, out);
              const auto n = static_cast<std::int32_t>(b.jobs.size());
              const std::string suffix = tail + "/out:" + output_name(out) + "/len:" + std::to_string(len);
              count("loop/lib" + suffix, kCalls, [&] { shade_spans(shader, b.jobs.data(), n); });
              if (ref) count("loop/ref" + suffix, kCalls, [&] { ref(scene, b.jobs.data(), n); });
              configs += 2;
            }
            if (lights != 1) continue;
            for (int len : kCallLengths) {
              Buffers b = buffers_for(len, out);
              const std::string suffix = tail + "/out:" + output_name(out) + "/len:" + std::to_string(len);
              count("call" + suffix, 1, [&] {
                for (const SpanJob& j : b.jobs) shade_span(shader, j.span, j.intensity, j.rgba);
              });
              count("callref" + suffix, 1,
                    [&] { ref(scene, b.jobs.data(), static_cast<std::int32_t>(b.jobs.size())); });
              configs += 2;
            }
          }
        }
      }
    }
  }
  std::printf("%d configurations, %d spans each, %d counted calls per loop configuration\n", configs, kSpans, kCalls);
  return 0;
}
