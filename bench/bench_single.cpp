// What a per-span hook pays: one shade_span() call per span, the way a host's drawSpan(x, y, x2) calls it,
// for `exact` and `adaptive` (0.5 LSB) at 1-64 px, so that "adaptive never costs more than exact through any
// entry" is measured where the decision costs the most (spanshade.h; kernels.hpp's cost model).
//   single/<isa>/<scene>/<material>/len:<n>: exact and adaptive timed in pairs (run_single_pair), counters
//   exact_ns_per_pixel, adaptive_ns_per_pixel, ratio (exact / adaptive, median of the pairs), ratio_p10/_p90
// scene: dir (one directional light, infinite viewer) or point (one point light near the surface, local
// viewer); psi 10 deg across each span; the packed RGBA output. Each is checked against float64 before it is
// timed (within its method's contract), and its timed output against the checked one.
#include "bench_single.hpp"

#include <benchmark/benchmark.h>
#include <spanshade/spanshade.h>

#include <algorithm>
#include <chrono>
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

// One method's shader over the pool, checked: its float output against float64 standard Phong (within its
// method's contract), then its packed output, kept to compare the timed passes with. Empty `error` when usable.
struct CheckedShader {
  Shader shader;
  std::vector<std::uint32_t> rgba, checked;
  double worst = 0.0;
  std::string error;
};

CheckedShader checked_shader(bool point, bool specular, Method method, Isa isa, int length,
                             const std::vector<Span>& spans) {
  CheckedShader c;
  const ShadingSetup setup = single_setup(point, specular, method, isa);
  if (const Status st = prepare(setup, &c.shader); st != Status::ok) {
    c.error = status_message(st);
    return c;
  }
  std::vector<float> intensity(spans.size() * std::size_t(length));
  const reference::Lighting lit = reference::lighting_from(setup);
  for (std::size_t k = 0; k < spans.size(); ++k) {
    float* out = intensity.data() + k * std::size_t(length);
    if (shade_span(c.shader, spans[k], out, nullptr) != Status::ok) {
      c.error = "shade_span failed";
      return c;
    }
    for (int i = 0; i < length; ++i)
      c.worst = std::max(c.worst, 255.0 * std::fabs(out[i] - reference::phong_pixel(lit, spans[k], i)));
  }
  const double bound = method == Method::adaptive ? double(kTolerance) : 0.01;
  if (!(c.worst <= bound)) {
    c.error = std::string(method_name(method)) + " off float64 by " + std::to_string(c.worst) + " LSB";
    return c;
  }
  c.rgba.assign(intensity.size(), 0u);
  for (std::size_t k = 0; k < spans.size(); ++k)
    shade_span(c.shader, spans[k], nullptr, c.rgba.data() + k * std::size_t(length));
  c.checked = c.rgba;
  return c;
}

// Seconds for one pass of shade_span() calls over the pool.
double time_pass(CheckedShader& c, const std::vector<Span>& spans, int length) {
  const auto start = std::chrono::steady_clock::now();
  for (std::size_t k = 0; k < spans.size(); ++k)
    shade_span(c.shader, spans[k], nullptr, c.rgba.data() + k * std::size_t(length));
  benchmark::ClobberMemory();
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

double quantile(std::vector<double> v, double q) {
  std::sort(v.begin(), v.end());
  return v[std::size_t(q * double(v.size() - 1) + 0.5)];
}

// Each iteration times one pass of exact and one of adaptive back to back, in alternating order: the pair sees
// the same machine load, so the median of the per-pair ratios holds steady where separate benchmarks of the two
// drift apart by more than the difference measured (a shared VM; docs/EXPERIMENTS.md 20).
void run_single_pair(benchmark::State& state, bool point, bool specular, Isa isa, int length) {
  const std::vector<Span>& spans = pool_of(length, point);
  CheckedShader exact = checked_shader(point, specular, Method::exact, isa, length, spans);
  CheckedShader adaptive = checked_shader(point, specular, Method::adaptive, isa, length, spans);
  for (const CheckedShader* c : {&exact, &adaptive}) {
    if (!c->error.empty()) {
      state.SkipWithError(c->error.c_str());
      return;
    }
  }
  std::vector<double> exact_s, adaptive_s, ratio;
  bool exact_first = true;
  for (auto _ : state) {
    double e, a;
    if (exact_first) {
      e = time_pass(exact, spans, length);
      a = time_pass(adaptive, spans, length);
    } else {
      a = time_pass(adaptive, spans, length);
      e = time_pass(exact, spans, length);
    }
    exact_first = !exact_first;
    exact_s.push_back(e);
    adaptive_s.push_back(a);
    ratio.push_back(e / a);
  }
  if (exact.rgba != exact.checked || adaptive.rgba != adaptive.checked) {
    state.SkipWithError("timed output differs from the checked output");
    return;
  }
  const double pixels = double(spans.size()) * double(length);
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(2 * pixels));
  state.counters["exact_ns_per_pixel"] = quantile(exact_s, 0.5) * 1e9 / pixels;
  state.counters["adaptive_ns_per_pixel"] = quantile(adaptive_s, 0.5) * 1e9 / pixels;
  state.counters["ratio"] = quantile(ratio, 0.5);
  state.counters["ratio_p10"] = quantile(ratio, 0.1);
  state.counters["ratio_p90"] = quantile(ratio, 0.9);
  state.counters["pairs"] = double(ratio.size());
  state.counters["exact_max_err_lsb"] = exact.worst;
  state.counters["adaptive_max_err_lsb"] = adaptive.worst;
}

}  // namespace

void register_single() {
  for (int ii = 0; ii < kIsaCount; ++ii) {
    const Isa isa = static_cast<Isa>(ii);
    if (!isa_supported(isa)) continue;
    for (const bool point : {false, true}) {
      for (const bool specular : {false, true}) {
        for (const int length : kSingleLengths) {
          const std::string name = std::string("single/") + isa_name(isa) + (point ? "/point/" : "/dir/") +
                                   (specular ? "specular" : "diffuse") + "/len:" + std::to_string(length);
          benchmark::RegisterBenchmark(name.c_str(),
                                       [=](benchmark::State& s) { run_single_pair(s, point, specular, isa, length); });
        }
      }
    }
  }
}

}  // namespace spanshade::bench
