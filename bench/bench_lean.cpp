// The library against the lean reference design (lean_loop.hpp), each claim a ratio from one run:
//   lean/<method>/<isa>/<material>/lights:<n>/len:<L>/out:<output>
//       shade_spans() over a pool of ~4096 pixels against the reference kernel over the same jobs;
//   lean-call/<method>/<isa>/<material>/lights:<n>/len:<L>/out:<output>
//       shade_span() called once per span (a rasterizer's per-span hook) against the same reference kernel,
//       batched over the pool (its per-span cost).
// method: exact or floor (timed against the reference's exact or floor loop); output: float (intensity only),
// rgba or both. Spans: make_unit_end_pool ( unit ends 20 deg apart, bisector within 40 deg of +z),
// len:1-40 uniform lengths. Lights: L = normalize(1, 1, 2) (and three more for lights:4), H = normalize(L + V)
// given as half vectors; ambient 0.1, diffuse 0.6, specular 0 (diffuse) or 0.3 with n = 32.
//
// Each iteration is one round: both kernels once, in alternating order, each timed by the TSC. Counters (per
// repetition; add --benchmark_repetitions for median, min and max over repetitions): ns_per_pixel (library,
// median over rounds), ref_ns_per_pixel, speedup (median over rounds of reference time / library time: above
// 1, the library is faster), rounds, and before timing max_err_lsb (library against float64 Phong) and
// ref_diff_lsb (largest difference between the two kernels' intensities, in LSB; their RGBA8 words must agree
// within one code per channel, else the case is not timed).
#include <benchmark/benchmark.h>
#include <spanshade/spanshade.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <memory>
#include <string>
#include <tuple>
#include <vector>

#include "bench_lean.hpp"
#include "bench_support.hpp"
#include "lean_loop.hpp"
#include "reference.hpp"
#include "span_pool.hpp"

namespace spanshade::bench {
namespace {

constexpr int kPoolPixels = 4096;
constexpr int kLeanLengths[] = {1, 2, 4, 8, 16, 32, 64, 128, 256, 512, 1024, 2048};
constexpr int kCallLengths[] = {1, 4, 8, 16};
constexpr int kMixed = 0;  // len:1-40
constexpr double kPsiDeg = 20.0;

const char* output_name(lean::Output o) {
  return o == lean::Output::intensity ? "float" : o == lean::Output::rgba ? "rgba" : "both";
}
std::string length_name(int len) { return len == kMixed ? std::string("1-40") : std::to_string(len); }

struct LeanCase {
  Method method;
  Isa isa;
  bool specular;
  int lights;
  int length;  // kMixed: uniform 1-40
  lean::Output out;
  bool per_call;  // shade_span() per span instead of shade_spans()
};

struct Pool {
  std::vector<Span> spans;
  std::vector<std::size_t> offsets;
  std::size_t pixels = 0;
};
const Pool& pool_for(int length) {
  static std::map<int, Pool> pools;
  auto [it, fresh] = pools.try_emplace(length);
  if (fresh) {
    const int lo = length == kMixed ? 1 : length, hi = length == kMixed ? 40 : length;
    it->second.spans =
        make_unit_end_pool(lo, hi, kPsiDeg, kPoolPixels, 0x1ea40000u + static_cast<std::uint32_t>(length));
    for (const Span& s : it->second.spans) {
      it->second.offsets.push_back(it->second.pixels);
      it->second.pixels += static_cast<std::size_t>(s.count);
    }
  }
  return it->second;
}

std::vector<SpanJob> jobs_for(const Pool& pool, float* intensity, std::uint32_t* rgba) {
  std::vector<SpanJob> jobs(pool.spans.size());
  for (std::size_t k = 0; k < jobs.size(); ++k) {
    jobs[k].span = pool.spans[k];
    jobs[k].intensity = intensity ? intensity + pool.offsets[k] : nullptr;
    jobs[k].rgba = rgba ? rgba + pool.offsets[k] : nullptr;
  }
  return jobs;
}

double tsc_ns_per_tick() {
  static const double ns = 1e9 / calibrate_tsc_hz(0.05);
  return ns;
}

double median_of(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

struct Checked {
  bool done = false;
  std::string error;
  double max_err = 0.0, ref_diff = 0.0;
};

// The library against float64 Phong, and the reference against the library on one pool (both outputs: the
// intensities within 0.01 LSB, the packed channels within one code).
void check(const Shader& shader, const lean::Scene& scene, lean::Kernel ref_both, const LeanCase& c, const Pool& pool,
           Checked* out) {
  std::vector<float> ours(pool.pixels, NAN), theirs(pool.pixels, NAN);
  std::vector<std::uint32_t> ours_rgba(pool.pixels, 0u), theirs_rgba(pool.pixels, 0u);
  const std::vector<SpanJob> a = jobs_for(pool, ours.data(), ours_rgba.data());
  const std::vector<SpanJob> b = jobs_for(pool, theirs.data(), theirs_rgba.data());
  if (shade_spans(shader, a.data(), static_cast<std::int32_t>(a.size())) != Status::ok) {
    out->error = "shade_spans failed";
    return;
  }
  ref_both(scene, b.data(), static_cast<std::int32_t>(b.size()));
  const reference::Lighting lit = reference::lighting_from(lean::comparison_setup(c.specular, c.lights));
  std::vector<double> phong(pool.pixels);
  for (std::size_t k = 0; k < pool.spans.size(); ++k)
    reference::phong_span(lit, pool.spans[k], phong.data() + pool.offsets[k]);
  int worst_code = 0;
  for (std::size_t i = 0; i < pool.pixels; ++i) {
    out->max_err = std::max(out->max_err, error_lsb(ours[i], phong[i]));
    out->ref_diff = std::max(out->ref_diff, error_lsb(theirs[i], double(ours[i])));
    for (int ch = 0; ch < 4; ++ch) {
      const int x = int((ours_rgba[i] >> (8 * ch)) & 0xFFu), y = int((theirs_rgba[i] >> (8 * ch)) & 0xFFu);
      worst_code = std::max(worst_code, std::abs(x - y));
    }
  }
  // exact against float64 within 0.01 LSB (the micro-benchmarks' threshold); the floor has no bound, but both
  // kernels compute the same unnormalized formula.
  if (c.method == Method::exact && out->max_err > 0.01) out->error = "exact beyond 0.01 LSB against float64 Phong";
  if (out->ref_diff > 0.01) out->error = "the reference kernel's intensity differs from the library's by > 0.01 LSB";
  if (worst_code > 1) out->error = "the reference kernel's RGBA8 differs from the library's by more than one code";
}

void run_lean(benchmark::State& state, const LeanCase& c, Checked* checked) {
  ShadingSetup setup = lean::comparison_setup(c.specular, c.lights);
  setup.method = c.method;
  setup.isa = c.isa;
  Shader shader;
  if (const Status st = prepare(setup, &shader); st != Status::ok) {
    state.SkipWithError(status_message(st));
    return;
  }
  lean::Scene scene;
  const lean::Kind kind = c.method == Method::floor ? lean::Kind::floor : lean::Kind::exact;
  const lean::Kernel ref = lean::kernel_for(c.isa, kind, c.specular, c.lights == 1, c.out);
  const lean::Kernel ref_both = lean::kernel_for(c.isa, kind, c.specular, c.lights == 1, lean::Output::both);
  if (!lean::scene_of(setup, &scene) || ref == nullptr || ref_both == nullptr) {
    state.SkipWithError("no reference kernel for this case");
    return;
  }
  const Pool& pool = pool_for(c.length);
  if (!checked->done) {
    check(shader, scene, ref_both, c, pool, checked);
    checked->done = true;
  }
  if (!checked->error.empty()) {
    state.SkipWithError(checked->error.c_str());
    return;
  }
  // Both kernels write the same buffers (the same cache state for both).
  std::vector<float> intensity(pool.pixels, 0.0f);
  std::vector<std::uint32_t> rgba(pool.pixels, 0u);
  const std::vector<SpanJob> jobs = jobs_for(pool, c.out != lean::Output::rgba ? intensity.data() : nullptr,
                                             c.out != lean::Output::intensity ? rgba.data() : nullptr);
  const auto n = static_cast<std::int32_t>(jobs.size());
  const auto ours = [&] {
    if (c.per_call) {
      for (const SpanJob& j : jobs) shade_span(shader, j.span, j.intensity, j.rgba);
    } else {
      shade_spans(shader, jobs.data(), n);
    }
  };
  const auto theirs = [&] { ref(scene, jobs.data(), n); };
  std::vector<double> t_ours, t_ref, ratio;
  bool ours_first = true;
  for (auto _ : state) {
    std::uint64_t a = 0, b = 0;
    if (ours_first) {
      const std::uint64_t t0 = tsc_now();
      ours();
      const std::uint64_t t1 = tsc_now();
      theirs();
      const std::uint64_t t2 = tsc_now();
      a = t1 - t0;
      b = t2 - t1;
    } else {
      const std::uint64_t t0 = tsc_now();
      theirs();
      const std::uint64_t t1 = tsc_now();
      ours();
      const std::uint64_t t2 = tsc_now();
      b = t1 - t0;
      a = t2 - t1;
    }
    benchmark::ClobberMemory();
    ours_first = !ours_first;
    t_ours.push_back(double(a));
    t_ref.push_back(double(b));
    ratio.push_back(double(b) / double(a > 0 ? a : 1));
  }
  const double pixels = double(pool.pixels), spans = double(pool.spans.size()), tick = tsc_ns_per_tick();
  using benchmark::Counter;
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(pool.pixels));
  state.counters["ns_per_pixel"] = Counter(median_of(t_ours) * tick / pixels);
  state.counters["ref_ns_per_pixel"] = Counter(median_of(t_ref) * tick / pixels);
  state.counters["ns_per_span"] = Counter(median_of(t_ours) * tick / spans);
  state.counters["ref_ns_per_span"] = Counter(median_of(t_ref) * tick / spans);
  state.counters["speedup"] = Counter(median_of(ratio));
  state.counters["rounds"] = Counter(double(ratio.size()));
  state.counters["max_err_lsb"] = Counter(checked->max_err);
  state.counters["ref_diff_lsb"] = Counter(checked->ref_diff);
  state.counters["spans"] = Counter(spans);
}

double stat_min(const std::vector<double>& v) { return v.empty() ? 0.0 : *std::min_element(v.begin(), v.end()); }
double stat_max(const std::vector<double>& v) { return v.empty() ? 0.0 : *std::max_element(v.begin(), v.end()); }

void add(const LeanCase& c) {
  const std::string name = std::string(c.per_call ? "lean-call/" : "lean/") + method_name(c.method) + "/" +
                           isa_name(c.isa) + "/" + (c.specular ? "specular" : "diffuse") +
                           "/lights:" + std::to_string(c.lights) + "/len:" + length_name(c.length) +
                           "/out:" + output_name(c.out);
  auto checked = std::make_shared<Checked>();
  benchmark::RegisterBenchmark(name.c_str(), [c, checked](benchmark::State& s) { run_lean(s, c, checked.get()); })
      ->ComputeStatistics("min", stat_min)
      ->ComputeStatistics("max", stat_max);
}

}  // namespace

void register_lean() {
  for (Method m : {Method::exact, Method::floor}) {
    for (int ii = 0; ii < kIsaCount; ++ii) {
      const Isa isa = static_cast<Isa>(ii);
      // The ISAs this build has, this CPU runs and the reference design is written for (not neon).
      if (!isa_supported(isa) ||
          lean::kernel_for(isa, lean::Kind::exact, false, true, lean::Output::intensity) == nullptr)
        continue;
      for (bool specular : {false, true}) {
        for (int lights : {1, 4}) {
          for (int o = 0; o < lean::kOutputs; ++o) {
            const auto out = static_cast<lean::Output>(o);
            for (int len : kLeanLengths) add({m, isa, specular, lights, len, out, false});
            add({m, isa, specular, lights, kMixed, out, false});
            for (int len : kCallLengths) add({m, isa, specular, lights, len, out, true});
          }
        }
      }
    }
  }
}

}  // namespace spanshade::bench
