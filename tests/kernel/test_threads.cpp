// Threads: one prepared Shader shared by several threads must give every thread the single-threaded
// output, bit for bit, and prepare() must be safe to race with itself (the process default ISA is chosen
// once under a thread-safe static). CI also runs this file under ThreadSanitizer (.ci/run, job tsan).
#include <gtest/gtest.h>
#include <spanshade/spanshade.h>

#include <cstdint>
#include <random>
#include <thread>
#include <vector>

namespace {

using spanshade::Isa;
using spanshade::Method;

constexpr int kThreads = 4;
constexpr int kSpans = 48;

struct Output {
  std::vector<float> intensity;
  std::vector<std::uint32_t> rgba;
  bool operator==(const Output& o) const { return intensity == o.intensity && rgba == o.rgba; }
};

// Seeded spans of 1..160 pixels with normals that turn through up to about 90 degrees.
std::vector<spanshade::Span> make_spans() {
  std::mt19937 rng(20261212);
  std::uniform_real_distribution<float> unit(-1.0f, 1.0f);
  std::uniform_int_distribution<int> count(1, 160);
  std::vector<spanshade::Span> spans(kSpans);
  for (spanshade::Span& s : spans) {
    const float na[3] = {unit(rng), unit(rng), 1.0f + 0.5f * unit(rng)};
    const float nb[3] = {unit(rng), unit(rng), 1.0f + 0.5f * unit(rng)};
    s = spanshade::span_between(count(rng), na, nb);
  }
  return spans;
}

// Shades every span, starting at `first` and wrapping, so that threads work on different spans at once.
Output shade_all(const spanshade::Shader& shader, const std::vector<spanshade::Span>& spans, int first) {
  std::vector<int> offset(spans.size() + 1, 0);
  for (std::size_t k = 0; k < spans.size(); ++k) offset[k + 1] = offset[k] + spans[k].count;
  Output out{std::vector<float>(offset.back()), std::vector<std::uint32_t>(offset.back())};
  for (std::size_t n = 0; n < spans.size(); ++n) {
    const std::size_t k = (n + static_cast<std::size_t>(first)) % spans.size();
    if (spanshade::shade_span(shader, spans[k], &out.intensity[offset[k]], &out.rgba[offset[k]]) !=
        spanshade::Status::ok) {
      out.intensity.clear();  // reported as a mismatch
      return out;
    }
  }
  return out;
}

spanshade::ShadingSetup setup_for(Method method, Isa isa, bool specular) {
  spanshade::ShadingSetup setup;
  setup.method = method;
  setup.isa = isa;
  setup.material.diffuse = specular ? 0.6f : 0.9f;
  setup.material.specular = specular ? 0.3f : 0.0f;
  setup.light_count = 2;
  setup.lights[1].direction[0] = -1.0f;
  setup.lights[1].intensity = 0.4f;
  return setup;
}

// First in this file on purpose: under a test filter it is the first caller of the default-ISA choice.
TEST(Threads, ConcurrentPrepareAgrees) {
  spanshade::Shader shaders[kThreads];
  spanshade::Status status[kThreads];
  const spanshade::ShadingSetup setup = setup_for(Method::adaptive, Isa::best, true);
  std::vector<std::thread> threads;
  for (int t = 0; t < kThreads; ++t) {
    threads.emplace_back([&, t] { status[t] = spanshade::prepare(setup, &shaders[t]); });
  }
  for (std::thread& th : threads) th.join();
  const std::vector<spanshade::Span> spans = make_spans();
  const Output first = shade_all(shaders[0], spans, 0);
  for (int t = 0; t < kThreads; ++t) {
    ASSERT_EQ(status[t], spanshade::default_isa_status()) << "thread " << t;
    if (status[t] != spanshade::Status::ok) continue;
    EXPECT_EQ(shader_isa(shaders[t]), spanshade::default_isa()) << "thread " << t;
    EXPECT_TRUE(shade_all(shaders[t], spans, 0) == first) << "shader prepared on thread " << t;
  }
}

TEST(Threads, SharedShaderMatchesOneThread) {
  const std::vector<spanshade::Span> spans = make_spans();
  int checked = 0;
  for (int i = 0; i < spanshade::kIsaCount; ++i) {
    const auto isa = static_cast<Isa>(i);
    if (!spanshade::isa_supported(isa)) continue;
    for (int m = 0; m < spanshade::kMethodCount; ++m) {
      for (bool specular : {false, true}) {
        const auto method = static_cast<Method>(m);
        spanshade::Shader shader;
        ASSERT_EQ(spanshade::prepare(setup_for(method, isa, specular), &shader), spanshade::Status::ok);
        const Output alone = shade_all(shader, spans, 0);
        ASSERT_FALSE(alone.intensity.empty());
        Output results[kThreads];
        std::vector<std::thread> threads;
        for (int t = 0; t < kThreads; ++t) {
          threads.emplace_back([&, t] { results[t] = shade_all(shader, spans, t * kSpans / kThreads); });
        }
        for (std::thread& th : threads) th.join();
        for (int t = 0; t < kThreads; ++t) {
          EXPECT_TRUE(results[t] == alone) << spanshade::isa_name(isa) << " " << spanshade::method_name(method)
                                           << (specular ? " specular" : " diffuse") << ": thread " << t;
        }
        ++checked;
      }
    }
  }
  EXPECT_GE(checked, 2 * spanshade::kMethodCount);  // at least the scalar ISA
}

}  // namespace
