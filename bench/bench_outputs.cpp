// What each output costs beside the packed RGBA8 of one colour for every term (the setup every other benchmark
// times): output/<isa>/<output>/len:<n>, `exact`, specular, psi 10 deg, the same span pool per length:
//   rgba8        one colour for every term: rgba = I times the colour, one kernel call (the baseline)
//   bgra8        the same, bytes B, G, R, A
//   intensity    the float output alone;  both: the float output and rgba8
//   colours      a coloured material with a white specular colour (the colour model's default): one pass per
//                distinct channel, merged into the words (spanshade.h)
//   two-terms    the float output as two_terms' two factors (two passes)
// Each is checked against float64 before it is timed (per channel for rgba, per factor for two-terms), and its
// timed output against the checked one.
#include <benchmark/benchmark.h>
#include <spanshade/spanshade.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <memory>
#include <string>
#include <vector>

#include "bench_outputs.hpp"
#include "bench_support.hpp"
#include "common.hpp"
#include "reference.hpp"
#include "span_pool.hpp"

namespace spanshade::bench {
namespace {

constexpr int kOutputLengths[] = {4, 16, 64, 256};
constexpr int kPsiDeg = 10;

enum class Output { rgba8, bgra8, intensity, both, colours, two_terms };
constexpr Output kOutputs[] = {Output::rgba8, Output::bgra8,   Output::intensity,
                               Output::both,  Output::colours, Output::two_terms};
const char* output_name(Output o) {
  switch (o) {
    case Output::rgba8: return "rgba8";
    case Output::bgra8: return "bgra8";
    case Output::intensity: return "intensity";
    case Output::both: return "both";
    case Output::colours: return "colours";
    case Output::two_terms: return "two-terms";
  }
  return "?";
}

ShadingSetup output_setup(Output o, Isa isa) {
  ShadingSetup s = cli::material_setup(true);
  s.method = Method::exact;
  s.isa = isa;
  if (o == Output::bgra8) s.format = PixelFormat::bgra8;
  if (o == Output::colours) {
    for (float& c : s.material.specular_colour) c = 1.0f;
  }
  if (o == Output::two_terms) s.float_format = FloatFormat::two_terms;
  return s;
}

struct Buffers {
  std::vector<float> floats;
  std::vector<std::uint32_t> rgba;
  std::vector<SpanJob> jobs;
};

Buffers buffers_for(Output o, const std::vector<Span>& spans) {
  const bool floats = o == Output::intensity || o == Output::both || o == Output::two_terms;
  const bool packed = o != Output::intensity && o != Output::two_terms;
  const int per_pixel = o == Output::two_terms ? 2 : 1;
  std::size_t pixels = 0;
  for (const Span& s : spans) pixels += std::size_t(s.count);
  Buffers b;
  b.floats.assign(floats ? per_pixel * pixels : 0, NAN);
  b.rgba.assign(packed ? pixels : 0, 0u);
  std::size_t at = 0;
  for (const Span& s : spans) {
    b.jobs.push_back({s, floats ? b.floats.data() + per_pixel * at : nullptr, packed ? b.rgba.data() + at : nullptr});
    at += std::size_t(s.count);
  }
  return b;
}

// The largest error against float64, in LSB (rgba channels; floats in units of 1/255 too), or NaN if missing.
double checked_error(Output o, const ShadingSetup& setup, const std::vector<Span>& spans, const Buffers& b) {
  reference::Lighting diffuse = reference::lighting_from(setup), specular = diffuse;
  specular.ambient = 0.0;
  for (int l = 0; l < setup.light_count; ++l) diffuse.ks[l] = 0.0, specular.kd[l] = 0.0;
  const reference::Lighting grey = reference::lighting_from(setup);
  double worst = 0.0;
  std::size_t at = 0;
  for (const Span& s : spans) {
    for (int i = 0; i < s.count; ++i, ++at) {
      if (!b.rgba.empty()) {
        for (int c = 0; c < 3; ++c) {
          const int byte = setup.format == PixelFormat::bgra8 ? 2 - c : c;
          const double want =
              255.0 *
              std::clamp(reference::phong_pixel_unclamped(reference::channel_lighting(setup, c), s, i), 0.0, 1.0);
          worst = std::max(worst, std::fabs(double((b.rgba[at] >> (8 * byte)) & 0xFFu) - want) - 0.5);
        }
      }
    }
  }
  if (o == Output::two_terms) {
    for (std::size_t k = 0; k < spans.size(); ++k) {
      const Span& s = spans[k];
      const float* f = b.jobs[k].intensity;
      for (int i = 0; i < s.count; ++i) {
        worst = std::max(worst, 255.0 * std::fabs(f[i] - reference::phong_pixel_unclamped(diffuse, s, i)));
        worst = std::max(worst, 255.0 * std::fabs(f[s.count + i] - reference::phong_pixel_unclamped(specular, s, i)));
      }
    }
  } else if (!b.floats.empty()) {
    for (std::size_t k = 0; k < spans.size(); ++k) {
      for (int i = 0; i < spans[k].count; ++i) {
        worst = std::max(worst, 255.0 * std::fabs(b.jobs[k].intensity[i] - reference::phong_pixel(grey, spans[k], i)));
      }
    }
  }
  return worst;
}

void run_output(benchmark::State& state, Output o, Isa isa, int length) {
  const ShadingSetup setup = output_setup(o, isa);
  Shader shader;
  if (const Status st = prepare(setup, &shader); st != Status::ok) {
    state.SkipWithError(status_message(st));
    return;
  }
  static const std::vector<Span>* pools[sizeof kOutputLengths / sizeof kOutputLengths[0]] = {};
  const int slot = int(std::find(std::begin(kOutputLengths), std::end(kOutputLengths), length) - kOutputLengths);
  if (pools[slot] == nullptr) {
    pools[slot] = new std::vector<Span>(make_span_pool(length, kPsiDeg, std::clamp(65536 / length, 64, 512), 77));
  }
  const std::vector<Span>& spans = *pools[slot];
  Buffers b = buffers_for(o, spans);
  const auto n = static_cast<std::int32_t>(b.jobs.size());
  shade_spans(shader, b.jobs.data(), n);
  // Rounding of the 8-bit output aside (0.5 LSB), the exact kernel's float error is far below 0.01 LSB.
  const double err = checked_error(o, setup, spans, b);
  if (!(err <= 0.01)) {
    state.SkipWithError(("output off float64 by " + std::to_string(err) + " LSB").c_str());
    return;
  }
  const std::vector<float> floats = b.floats;
  const std::vector<std::uint32_t> rgba = b.rgba;
  for (auto _ : state) {
    shade_spans(shader, b.jobs.data(), n);
    benchmark::ClobberMemory();
  }
  if (std::memcmp(floats.data(), b.floats.data(), floats.size() * sizeof(float)) != 0 || rgba != b.rgba) {
    state.SkipWithError("timed output differs from the checked output");
    return;
  }
  std::size_t pixels = 0;
  for (const Span& s : spans) pixels += std::size_t(s.count);
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(pixels));
  using benchmark::Counter;
  state.counters["ns_per_pixel"] =
      Counter(double(pixels) * 1e-9, Counter::kIsIterationInvariantRate | Counter::kInvert);
  state.counters["max_err_lsb"] = Counter(err + (b.rgba.empty() ? 0.0 : 0.5));
}

}  // namespace

void register_outputs() {
  for (int ii = 0; ii < kIsaCount; ++ii) {
    const Isa isa = static_cast<Isa>(ii);
    if (!isa_supported(isa)) continue;
    for (Output o : kOutputs) {
      for (int length : kOutputLengths) {
        const std::string name =
            std::string("output/") + isa_name(isa) + "/" + output_name(o) + "/len:" + std::to_string(length);
        benchmark::RegisterBenchmark(name.c_str(), [o, isa, length](benchmark::State& s) {
          run_output(s, o, isa, length);
        })->ComputeStatistics("min", [](const std::vector<double>& v) {
            return *std::min_element(v.begin(), v.end());
          })->ComputeStatistics("max", [](const std::vector<double>& v) {
          return *std::max_element(v.begin(), v.end());
        });
      }
    }
  }
}

}  // namespace spanshade::bench
