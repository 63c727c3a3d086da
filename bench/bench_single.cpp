// What a per-span hook pays: one shade_span() call per span, the way a host's drawSpan(x, y, x2) calls it,
// for `exact` and `adaptive` (0.5 LSB) at 1-64 px, so that "adaptive never costs more than exact through any
// entry" is measured where the decision costs the most (spanshade.h; kernels.hpp's cost model).
//   single/<isa>/<scene>/<material>/<method>/len:<n>
// scene: dir (one directional light, infinite viewer) or point (one point light near the surface, local
// viewer); psi 10 deg across each span; the packed RGBA output. Each is checked against float64 before it is
// timed (within its method's contract), and its timed output against the checked one.
#include "bench_single.hpp"

#include <benchmark/benchmark.h>
#include <spanshade/spanshade.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "bench_support.hpp"
#include "common.hpp"
#include "reference.hpp"
#include "span_pool.hpp"

namespace spanshade::bench {
namespace {

constexpr int kSingleLengths[] = {1, 2, 4, 8, 16, 32, 64};
constexpr double kPsiDeg = 10.0;
constexpr float kTolerance = 0.5f;

ShadingSetup single_setup(bool point, bool specular, Method method, Isa isa) {
  ShadingSetup s = cli::material_setup(specular);
  s.method = method;
  s.isa = isa;
  s.tolerance_lsb = kTolerance;
  if (point) {
    s.lights[0].kind = LightKind::point;
    s.lights[0].position[0] = 0.4f, s.lights[0].position[1] = 2.0f, s.lights[0].position[2] = 0.6f;
    s.viewer.kind = ViewerKind::local;
  }
  return s;
}

// The span pool of one length: make_span_pool's normals; for the point scene, surface positions on a plane
// 3 units in front of the eye, one pixel = 1/512 unit (the light 2-4 units away).
const std::vector<Span>& pool_of(int length, bool point) {
  static std::vector<Span>* pools[2][sizeof kSingleLengths / sizeof kSingleLengths[0]] = {};
  const int slot = int(std::find(std::begin(kSingleLengths), std::end(kSingleLengths), length) - kSingleLengths);
  std::vector<Span>*& pool = pools[point ? 1 : 0][slot];
  if (pool == nullptr) {
    pool = new std::vector<Span>(make_span_pool(length, kPsiDeg, std::clamp(16384 / length, 256, 4096), 91));
    if (point) {
      for (std::size_t k = 0; k < pool->size(); ++k) {
        Span& sp = (*pool)[k];
        sp.p0[0] = -1.0f + 2.0f * float(k % 97) / 97.0f, sp.p0[1] = -1.0f + 2.0f * float(k % 89) / 89.0f;
        sp.p0[2] = -3.0f, sp.p0[3] = 1.0f;
        sp.dp[0] = 1.0f / 512.0f, sp.dp[1] = 0.0f, sp.dp[2] = 0.0f, sp.dp[3] = 0.0f;
      }
    }
  }
  return *pool;
}

void run_single(benchmark::State& state, bool point, bool specular, Method method, Isa isa, int length) {
  const ShadingSetup setup = single_setup(point, specular, method, isa);
  Shader shader;
  if (const Status st = prepare(setup, &shader); st != Status::ok) {
    state.SkipWithError(status_message(st));
    return;
  }
  const std::vector<Span>& spans = pool_of(length, point);
  std::vector<float> intensity(spans.size() * std::size_t(length));
  std::vector<std::uint32_t> rgba(intensity.size(), 0u);
  // Checked: the float output of the same calls against float64 standard Phong.
  const reference::Lighting lit = reference::lighting_from(setup);
  double worst = 0.0;
  for (std::size_t k = 0; k < spans.size(); ++k) {
    float* out = intensity.data() + k * std::size_t(length);
    if (shade_span(shader, spans[k], out, nullptr) != Status::ok) {
      state.SkipWithError("shade_span failed");
      return;
    }
    for (int i = 0; i < length; ++i)
      worst = std::max(worst, 255.0 * std::fabs(out[i] - reference::phong_pixel(lit, spans[k], i)));
  }
  const double bound = method == Method::adaptive ? double(kTolerance) : 0.01;
  if (!(worst <= bound)) {
    state.SkipWithError(("off float64 by " + std::to_string(worst) + " LSB").c_str());
    return;
  }
  for (std::size_t k = 0; k < spans.size(); ++k)
    shade_span(shader, spans[k], nullptr, rgba.data() + k * std::size_t(length));
  const std::vector<std::uint32_t> checked = rgba;
  for (auto _ : state) {
    for (std::size_t k = 0; k < spans.size(); ++k) {
      shade_span(shader, spans[k], nullptr, rgba.data() + k * std::size_t(length));
    }
    benchmark::ClobberMemory();
  }
  if (rgba != checked) {
    state.SkipWithError("timed output differs from the checked output");
    return;
  }
  const double pixels = double(rgba.size());
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(rgba.size()));
  using benchmark::Counter;
  state.counters["ns_per_pixel"] = Counter(pixels * 1e-9, Counter::kIsIterationInvariantRate | Counter::kInvert);
  state.counters["max_err_lsb"] = Counter(worst);
}

}  // namespace

void register_single() {
  for (int ii = 0; ii < kIsaCount; ++ii) {
    const Isa isa = static_cast<Isa>(ii);
    if (!isa_supported(isa)) continue;
    for (const bool point : {false, true}) {
      for (const bool specular : {false, true}) {
        for (const Method method : {Method::exact, Method::adaptive}) {
          for (const int length : kSingleLengths) {
            const std::string name = std::string("single/") + isa_name(isa) + (point ? "/point/" : "/dir/") +
                                     (specular ? "specular/" : "diffuse/") + method_name(method) +
                                     "/len:" + std::to_string(length);
            benchmark::RegisterBenchmark(
                name.c_str(), [=](benchmark::State& s) { run_single(s, point, specular, method, isa, length); })
                ->ComputeStatistics("min",
                                    [](const std::vector<double>& v) { return *std::min_element(v.begin(), v.end()); })
                ->ComputeStatistics("max",
                                    [](const std::vector<double>& v) { return *std::max_element(v.begin(), v.end()); });
          }
        }
      }
    }
  }
}

}  // namespace spanshade::bench
