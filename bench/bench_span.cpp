// Micro-benchmarks of the span kernels: one Google Benchmark per method x ISA x material x span length x
// angle between the span's end normals, named span/<method>/<isa>/<material>/len:<n>/psi:<deg>.
//
// Each benchmark forces its ISA through ShadingSetup::isa, shades a seeded pool of spans with
// shade_spans() and, before any timing, checks the output against the float64 reference (standard
// Phong; slerp too for the bisection-based methods). adaptive beyond its tolerance, or an exact method
// beyond 0.01 LSB, is reported as an error instead of a time; within_contract says whether the header's
// stated bound (exact family 2e-6, adaptive its tolerance) held. After timing, the timed output is
// checked to be the verified output.
//
// Output is in pixels/s (SetItemsProcessed) with counters ns_per_pixel, tsc_per_pixel (TSC ticks, see
// bench_support.hpp), max_err_lsb and, where it applies, max_err_lsb_slerp. Add statistics over
// repetitions with --benchmark_repetitions=N; median, min and max are computed.
//
//   spanshade_bench_micro [--quick] [--pin-cpu=N] [Google Benchmark flags]
//   --quick      CI mode: --benchmark_min_time=0.01 and a small filter (len 16 and 256, psi 10), unless
//                those flags are given too.
//   --pin-cpu=N  pin to CPU N (default: the CPU the process starts on).
#include <benchmark/benchmark.h>
#include <spanshade/spanshade.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <map>
#include <memory>
#include <string>
#include <tuple>
#include <vector>

#include "bench_lean.hpp"
#include "bench_outputs.hpp"
#include "bench_single.hpp"
#include "bench_support.hpp"
#include "common.hpp"
#include "reference.hpp"
#include "span_pool.hpp"

namespace spanshade::bench {
namespace {

constexpr int kLengths[] = {1, 4, 16, 64, 256, 2048};
constexpr int kAnglesDeg[] = {2, 10, 30, 60};
constexpr float kAdaptiveTolerance = 0.5f;  // LSB; the library default
constexpr int kPoolPixels = 65536;          // pixels per pool (at least 64 spans); 256 KB of RGBA output

struct Case {
  Method method;
  Isa isa;
  bool specular;
  int length;
  int psi_deg;
};

const char* material_name(bool specular) { return specular ? "specular" : "diffuse"; }

bool slerp_based(Method m) { return m == Method::angular || m == Method::bisection || m == Method::adaptive; }

// The bound the public header states for a method, in LSB (exact family: 2e-6 + 1e-7 n for specular
// exponent n, 0 for diffuse only); negative where it gives no single figure.
double contract_lsb(Method m, float tolerance, double exponent) {
  switch (m) {
    case Method::exact_naive:
    case Method::exact:
    case Method::exact_ieee: return (2e-6 + 1e-7 * exponent) * 255.0;
    case Method::adaptive: return tolerance;
    default: return -1.0;
  }
}
// Beyond this the output is wrong, not merely rounded, and is not timed: a real defect shows as errors of
// a sizeable fraction of an LSB. adaptive's tolerance is its own contract and is enforced as stated.
double refuse_lsb(Method m, float tolerance) {
  const double c = contract_lsb(m, tolerance, 0.0);
  return m == Method::adaptive ? c : (c >= 0.0 ? 0.01 : -1.0);
}

int pool_spans(int length) { return std::clamp(kPoolPixels / length, 64, 512); }

// Pools and their float64 references are shared by every benchmark with the same length and angle
// (and material), built on first use.
struct Pool {
  std::vector<Span> spans;
  std::vector<std::size_t> offsets;  // first pixel of each span in the output buffer
  std::size_t pixels = 0;
};
const Pool& pool_for(int length, int psi_deg) {
  static std::map<std::pair<int, int>, Pool> pools;
  auto [it, fresh] = pools.try_emplace({length, psi_deg});
  if (fresh) {
    const std::uint32_t seed = 0x5eed0000u + static_cast<std::uint32_t>(length * 131 + psi_deg);
    it->second.spans = make_span_pool(length, psi_deg, pool_spans(length), seed);
    for (const Span& s : it->second.spans) {
      it->second.offsets.push_back(it->second.pixels);
      it->second.pixels += static_cast<std::size_t>(s.count);
    }
  }
  return it->second;
}

struct Reference {
  std::vector<double> phong, slerp;
};
const Reference& reference_for(int length, int psi_deg, bool specular) {
  static std::map<std::tuple<int, int, bool>, Reference> refs;
  auto [it, fresh] = refs.try_emplace({length, psi_deg, specular});
  if (fresh) {
    const Pool& pool = pool_for(length, psi_deg);
    const reference::Lighting lit = reference::lighting_from(cli::material_setup(specular));
    it->second.phong.resize(pool.pixels);
    it->second.slerp.resize(pool.pixels);
    for (std::size_t k = 0; k < pool.spans.size(); ++k) {
      reference::phong_span(lit, pool.spans[k], it->second.phong.data() + pool.offsets[k]);
      reference::slerp_span(lit, pool.spans[k], it->second.slerp.data() + pool.offsets[k]);
    }
  }
  return it->second;
}

std::vector<SpanJob> jobs_for(const Pool& pool, float* intensity, std::uint32_t* rgba) {
  std::vector<SpanJob> jobs(pool.spans.size());
  for (std::size_t k = 0; k < jobs.size(); ++k) {
    jobs[k].span = pool.spans[k];
    jobs[k].intensity = intensity != nullptr ? intensity + pool.offsets[k] : nullptr;
    jobs[k].rgba = rgba != nullptr ? rgba + pool.offsets[k] : nullptr;
  }
  return jobs;
}

std::uint64_t fnv1a(const std::vector<std::uint32_t>& v) {
  std::uint64_t h = 1469598103934665603ull;
  for (std::uint32_t x : v) h = (h ^ x) * 1099511628211ull;
  return h;
}

// The verified output of one benchmark, computed on its first run (Google Benchmark calls the function
// several times: iteration-count estimation and each repetition).
struct Verified {
  bool done = false;
  std::string error;  // non-empty: do not time
  double max_err = 0.0, max_err_slerp = 0.0;
  bool within_contract = true;  // max_err within the header's bound (where it states one)
  std::uint64_t rgba_hash = 0;
};

void verify(const Shader& shader, const Case& c, Verified* v) {
  const Pool& pool = pool_for(c.length, c.psi_deg);
  const Reference& ref = reference_for(c.length, c.psi_deg, c.specular);
  std::vector<float> intensity(pool.pixels, NAN);
  std::vector<std::uint32_t> rgba(pool.pixels, 0);
  const std::vector<SpanJob> jobs = jobs_for(pool, intensity.data(), rgba.data());
  const Status st = shade_spans(shader, jobs.data(), static_cast<std::int32_t>(jobs.size()));
  if (st != Status::ok) {
    v->error = std::string("shade_spans: ") + status_message(st);
    return;
  }
  for (std::size_t i = 0; i < pool.pixels; ++i) {
    if (!(intensity[i] >= 0.0f && intensity[i] <= 1.0f)) {
      v->error = "intensity outside [0, 1] at pixel " + std::to_string(i);
      return;
    }
    v->max_err = std::max(v->max_err, error_lsb(intensity[i], ref.phong[i]));
    v->max_err_slerp = std::max(v->max_err_slerp, error_lsb(intensity[i], ref.slerp[i]));
  }
  const double exponent = c.specular ? double(cli::material_setup(true).material.exponent) : 0.0;
  const double bound = contract_lsb(c.method, kAdaptiveTolerance, exponent);
  v->within_contract = bound < 0.0 || v->max_err <= bound;
  const double refuse = refuse_lsb(c.method, kAdaptiveTolerance);
  if (refuse >= 0.0 && v->max_err > refuse) {
    char msg[160];
    std::snprintf(msg, sizeof msg, "max error %.4g LSB against float64 Phong exceeds %.4g LSB: not timed", v->max_err,
                  refuse);
    v->error = msg;
    return;
  }
  v->rgba_hash = fnv1a(rgba);
}

// A line on stderr every 10 s, so a long run shows it is alive (the JSON goes to stdout).
void progress_tick() {
  using Clock = std::chrono::steady_clock;
  static const Clock::time_point start = Clock::now();
  static Clock::time_point last = start;
  static long runs = 0;
  ++runs;
  const Clock::time_point now = Clock::now();
  if (now - last < std::chrono::seconds(10)) return;
  last = now;
  std::fprintf(stderr, "spanshade_bench_micro: %ld benchmark runs, %.0f s\n", runs,
               std::chrono::duration<double>(now - start).count());
}

void run_case(benchmark::State& state, const Case& c, Verified* verified) {
  progress_tick();
  ShadingSetup setup = cli::material_setup(c.specular);
  setup.method = c.method;
  setup.isa = c.isa;
  setup.tolerance_lsb = kAdaptiveTolerance;
  Shader shader;
  const Status st = prepare(setup, &shader);
  if (st != Status::ok) {
    state.SkipWithError(status_message(st));
    return;
  }
  if (!verified->done) {
    verify(shader, c, verified);
    verified->done = true;
  }
  if (!verified->error.empty()) {
    state.SkipWithError(verified->error.c_str());
    return;
  }

  // Timed: what a rasterizer writes, the packed pixels only.
  const Pool& pool = pool_for(c.length, c.psi_deg);
  std::vector<std::uint32_t> rgba(pool.pixels, 0);
  const std::vector<SpanJob> jobs = jobs_for(pool, nullptr, rgba.data());
  const auto n = static_cast<std::int32_t>(jobs.size());
  const std::uint64_t t0 = tsc_now();
  for (auto _ : state) {
    shade_spans(shader, jobs.data(), n);
    benchmark::ClobberMemory();
  }
  const std::uint64_t t1 = tsc_now();
  if (fnv1a(rgba) != verified->rgba_hash) {
    state.SkipWithError("timed output differs from the verified output");
    return;
  }

  const double pixels = static_cast<double>(pool.pixels);
  const double iters = static_cast<double>(state.iterations());
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(pool.pixels));
  using benchmark::Counter;
  // pixels * 1e-9 per iteration as an inverted rate = CPU-time nanoseconds per pixel.
  state.counters["ns_per_pixel"] = Counter(pixels * 1e-9, Counter::kIsIterationInvariantRate | Counter::kInvert);
  state.counters["tsc_per_pixel"] = Counter(double(t1 - t0) / (iters * pixels));
  state.counters["max_err_lsb"] = Counter(verified->max_err);
  state.counters["within_contract"] = Counter(verified->within_contract ? 1.0 : 0.0);
  if (slerp_based(c.method)) state.counters["max_err_lsb_slerp"] = Counter(verified->max_err_slerp);
  if (method_uses_tolerance(c.method)) state.counters["tolerance_lsb"] = Counter(kAdaptiveTolerance);
  state.counters["spans"] = Counter(static_cast<double>(pool.spans.size()));
}

double stat_min(const std::vector<double>& v) { return v.empty() ? 0.0 : *std::min_element(v.begin(), v.end()); }
double stat_max(const std::vector<double>& v) { return v.empty() ? 0.0 : *std::max_element(v.begin(), v.end()); }

void register_all() {
  for (int mi = 0; mi < kMethodCount; ++mi) {
    for (int ii = 0; ii < kIsaCount; ++ii) {
      // Only the ISAs this build has and this CPU runs (no neon on x86-64, no avx512 on Zen 3): an entry that
      // can only fail would read as a broken kernel in the JSON checks.
      if (!isa_supported(static_cast<Isa>(ii))) continue;
      for (bool specular : {false, true}) {
        for (int length : kLengths) {
          for (int psi : kAnglesDeg) {
            const Case c{static_cast<Method>(mi), static_cast<Isa>(ii), specular, length, psi};
            const std::string name = std::string("span/") + method_name(c.method) + "/" + isa_name(c.isa) + "/" +
                                     material_name(specular) + "/len:" + std::to_string(length) +
                                     "/psi:" + std::to_string(psi);
            auto verified = std::make_shared<Verified>();
            benchmark::RegisterBenchmark(name.c_str(),
                                         [c, verified](benchmark::State& s) { run_case(s, c, verified.get()); })
                ->ComputeStatistics("min", stat_min)
                ->ComputeStatistics("max", stat_max);
          }
        }
      }
    }
  }
}

bool starts_with(const char* s, const char* prefix) { return std::strncmp(s, prefix, std::strlen(prefix)) == 0; }

}  // namespace
}  // namespace spanshade::bench

int main(int argc, char** argv) {
  namespace sb = spanshade::bench;
  // Our own flags are taken out before Google Benchmark sees the rest.
  bool quick = false, have_min_time = false, have_filter = false;
  int pin_cpu = -1;
  std::vector<char*> args{argv[0]};
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "--quick") == 0) {
      quick = true;
      continue;
    }
    if (sb::starts_with(argv[i], "--pin-cpu=")) {
      pin_cpu = std::atoi(argv[i] + std::strlen("--pin-cpu="));
      continue;
    }
    have_min_time = have_min_time || sb::starts_with(argv[i], "--benchmark_min_time");
    have_filter = have_filter || sb::starts_with(argv[i], "--benchmark_filter");
    args.push_back(argv[i]);
  }
  static char quick_time[] = "--benchmark_min_time=0.01";
  static char quick_filter[] = "--benchmark_filter=^span/[^/]+/[^/]+/[^/]+/len:(16|256)/psi:10$";
  if (quick && !have_min_time) args.push_back(quick_time);
  if (quick && !have_filter) args.push_back(quick_filter);
  int n = static_cast<int>(args.size());
  args.push_back(nullptr);

  std::string error;
  const int cpu = sb::pin_to_cpu(pin_cpu, &error);
  if (cpu < 0) {
    std::fprintf(stderr, "spanshade_bench_micro: %s\n", error.c_str());
    return 2;
  }
  benchmark::Initialize(&n, args.data());
  if (benchmark::ReportUnrecognizedArguments(n, args.data())) return 2;

  char buf[64];
  benchmark::AddCustomContext("spanshade.cpu_model", sb::cpu_model());
  benchmark::AddCustomContext("spanshade.pinned_cpu", std::to_string(cpu));
  std::snprintf(buf, sizeof buf, "%.3f", sb::calibrate_tsc_hz(0.2) * 1e-6);
  benchmark::AddCustomContext("spanshade.tsc_mhz_calibrated", buf);
  std::snprintf(buf, sizeof buf, "%.3f", sb::cpuinfo_mhz_hz() * 1e-6);
  benchmark::AddCustomContext("spanshade.tsc_mhz_cpuinfo", buf);
  benchmark::AddCustomContext("spanshade.compiler", sb::compiler_id());
  benchmark::AddCustomContext("spanshade.flags", sb::build_flags());
  benchmark::AddCustomContext("spanshade.commit", sb::source_commit());
  benchmark::AddCustomContext("spanshade.default_isa", spanshade::isa_name(spanshade::default_isa()));
  std::snprintf(buf, sizeof buf, "%g", static_cast<double>(sb::kAdaptiveTolerance));
  benchmark::AddCustomContext("spanshade.adaptive_tolerance_lsb", buf);

  sb::register_all();
  sb::register_lean();
  sb::register_outputs();
  sb::register_single();
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
