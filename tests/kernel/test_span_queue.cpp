// SpanQueue (span_queue.h): a per-span hook's spans, queued and shaded in batches, must give shade_span()'s
// output bit for bit on every ISA and method, write only when flushed (full, flush(), destruction), in push
// order, and refuse bad spans without queuing or writing them. Threads.SpanQueue* (one queue per thread,
// one shared Shader) also runs under ThreadSanitizer in CI (.ci/run, job tsan).
#include <gtest/gtest.h>
#include <spanshade/span_queue.h>

#include <cstring>
#include <limits>
#include <random>
#include <thread>
#include <vector>

#include "support.hpp"

namespace spanshade::test {
namespace {

// Spans of 0..150 pixels (many short ones, as a depth-tested run gives), normals turning up to ~90 deg.
std::vector<Span> random_spans(std::mt19937& rng, int n) {
  std::uniform_real_distribution<float> unit(-1.0f, 1.0f);
  std::uniform_int_distribution<int> short_count(0, 12), long_count(0, 150);
  std::vector<Span> spans(static_cast<std::size_t>(n));
  for (Span& s : spans) {
    const float na[3] = {unit(rng), unit(rng), 1.0f + 0.5f * unit(rng)};
    const float nb[3] = {unit(rng), unit(rng), 1.0f + 0.5f * unit(rng)};
    s = span_between(unit(rng) < 0.0f ? short_count(rng) : long_count(rng), na, nb);
  }
  return spans;
}

ShadingSetup queue_setup(Method method, Isa isa, bool specular) {
  ShadingSetup s;
  s.method = method;
  s.isa = isa;
  s.material.diffuse = specular ? 0.55f : 0.85f;
  s.material.specular = specular ? 0.35f : 0.0f;
  s.material.exponent = 24.0f;
  s.material.colour[1] = 0.7f;
  s.light_count = 2;
  s.lights[1].direction[0] = -1.0f;
  s.lights[1].intensity = 0.4f;
  s.tolerance_lsb = 0.5f;
  return s;
}

// Pixel offsets of each span in one packed output (span k's pixels at offset[k]).
std::vector<std::size_t> offsets_of(const std::vector<Span>& spans) {
  std::vector<std::size_t> offset(spans.size() + 1, 0);
  for (std::size_t k = 0; k < spans.size(); ++k) offset[k + 1] = offset[k] + static_cast<std::size_t>(spans[k].count);
  return offset;
}

struct Image {
  std::vector<float> intensity;
  std::vector<std::uint32_t> rgba;
  explicit Image(std::size_t n) : intensity(n, -1.0f), rgba(n, 0xDEADBEEFu) {}
  bool operator==(const Image& o) const {
    return intensity.size() == o.intensity.size() &&
           std::memcmp(intensity.data(), o.intensity.data(), intensity.size() * sizeof(float)) == 0 && rgba == o.rgba;
  }
};

class SpanQueueTest : public IsaTest {};

TEST_P(SpanQueueTest, SameAsShadeSpanOnEveryMethod) {
  std::mt19937 rng(1606);
  // More than two queues' worth, so the queue flushes itself when full and again at the end.
  const std::vector<Span> spans = random_spans(rng, 2 * SpanQueue::kCapacity + 37);
  const std::vector<std::size_t> offset = offsets_of(spans);
  for (Method method : kAllMethods) {
    for (bool specular : {false, true}) {
      const Shader shader = must_prepare(queue_setup(method, isa(), specular));
      Image alone(offset.back()), queued(offset.back());
      for (std::size_t k = 0; k < spans.size(); ++k) {
        ASSERT_EQ(shade_span(shader, spans[k], &alone.intensity[offset[k]], &alone.rgba[offset[k]]), Status::ok);
      }
      {
        SpanQueue queue(shader);
        for (std::size_t k = 0; k < spans.size(); ++k) {
          ASSERT_EQ(queue.push(spans[k], &queued.intensity[offset[k]], &queued.rgba[offset[k]]), Status::ok);
          ASSERT_LT(queue.size(), SpanQueue::kCapacity);
        }
        ASSERT_EQ(queue.flush(), Status::ok);
        EXPECT_EQ(queue.size(), 0);
      }
      EXPECT_TRUE(queued == alone) << label_of(isa(), method, specular ? "specular" : "diffuse");
    }
  }
}

// Pixels are written at the flush, not by push(); the destructor flushes what is left; null outputs are
// allowed; overlapping spans end with the last pushed one, as immediate calls would.
TEST_P(SpanQueueTest, WritesOnFlushInPushOrder) {
  const Shader shader = must_prepare(queue_setup(Method::adaptive, isa(), true));
  const float na[3] = {-0.6f, 0.1f, 0.8f}, nb[3] = {0.5f, -0.2f, 0.9f};
  const Span wide = span_between(40, na, nb), narrow = span_between(10, nb, na);
  Guarded out(40, 3);
  std::vector<float> expect(40);
  std::vector<std::uint32_t> expect_rgba(40);
  ASSERT_EQ(shade_span(shader, wide, expect.data(), expect_rgba.data()), Status::ok);
  ASSERT_EQ(shade_span(shader, narrow, expect.data() + 5, expect_rgba.data() + 5), Status::ok);
  {
    SpanQueue queue(shader);
    ASSERT_EQ(queue.push(wide, out.intensity(), out.rgba()), Status::ok);
    ASSERT_EQ(queue.push(narrow, out.intensity() + 5, out.rgba() + 5), Status::ok);
    ASSERT_EQ(queue.push(narrow, nullptr, nullptr), Status::ok);  // shades, writes nothing
    EXPECT_EQ(queue.size(), 3);
    EXPECT_TRUE(out.untouched()) << "push() wrote pixels before the flush";
  }  // destruction flushes
  std::string where;
  EXPECT_TRUE(out.intact(&where)) << where;
  EXPECT_EQ(std::memcmp(out.intensity(), expect.data(), 40 * sizeof(float)), 0);
  EXPECT_EQ(std::memcmp(out.rgba(), expect_rgba.data(), 40 * sizeof(std::uint32_t)), 0);
}

TEST_P(SpanQueueTest, RefusedSpansAreNotQueued) {
  const Shader shader = must_prepare(queue_setup(Method::exact, isa(), false));
  const float na[3] = {0.0f, 0.0f, 1.0f};
  const Span good = span_between(8, na, na);
  Span bad = good;
  Guarded bad_out(8, 0), good_out(8, 0);
  SpanQueue queue(shader);
  ASSERT_EQ(queue.push(good, good_out.intensity(), good_out.rgba()), Status::ok);
  for (std::int32_t count : {-1, kMaxSpanPixels + 1, std::numeric_limits<std::int32_t>::min()}) {
    bad.count = count;
    EXPECT_EQ(queue.push(bad, bad_out.intensity(), bad_out.rgba()), Status::bad_count) << count;
  }
  bad.count = 0;
  EXPECT_EQ(queue.push(bad, bad_out.intensity(), bad_out.rgba()), Status::ok);
  EXPECT_EQ(queue.size(), 1);
  EXPECT_EQ(queue.flush(), Status::ok);
  EXPECT_TRUE(bad_out.untouched());
  EXPECT_FALSE(good_out.untouched());
  EXPECT_EQ(queue.flush(), Status::ok);  // an empty flush
}

TEST(SpanQueue, UnpreparedShaderRefusesEveryPush) {
  Shader unprepared;
  Shader failed;
  ShadingSetup bad;
  bad.material.exponent = -1.0f;
  ASSERT_NE(prepare(bad, &failed), Status::ok);
  for (const Shader* shader : {&unprepared, &failed}) {
    Guarded out(4, 0);
    SpanQueue queue(*shader);
    const float n[3] = {0.0f, 0.0f, 1.0f};
    EXPECT_EQ(queue.push(span_between(4, n, n), out.intensity(), out.rgba()), Status::bad_shader);
    EXPECT_EQ(queue.size(), 0);
    EXPECT_EQ(queue.flush(), Status::bad_shader);
    EXPECT_TRUE(out.untouched());
  }
}

INSTANTIATE_TEST_SUITE_P(AllIsas, SpanQueueTest, ::testing::ValuesIn(kAllIsas), IsaParamName{});

}  // namespace
}  // namespace spanshade::test

namespace {

// One queue per thread, one shared Shader, rows of an image interleaved between threads (as an OpenMP
// `schedule(static, 1)` loop over rows would): the image must equal the single-threaded one bit for bit.
TEST(Threads, SpanQueuePerThread) {
  using namespace spanshade;
  constexpr int kThreads = 4, kRows = 96, kSpansPerRow = 9;
  std::mt19937 rng(4242);
  std::vector<std::vector<Span>> rows;
  for (int y = 0; y < kRows; ++y) rows.push_back(test::random_spans(rng, kSpansPerRow));
  std::vector<std::vector<std::size_t>> offsets;
  std::size_t total = 0;
  std::vector<std::size_t> row_start;
  for (const auto& r : rows) {
    offsets.push_back(test::offsets_of(r));
    row_start.push_back(total);
    total += offsets.back().back();
  }
  for (Method method : {Method::exact, Method::adaptive}) {
    Shader shader;
    ASSERT_EQ(prepare(test::queue_setup(method, Isa::best, true), &shader), default_isa_status());
    if (default_isa_status() != Status::ok) return;
    test::Image alone(total), threaded(total);
    for (int y = 0; y < kRows; ++y) {
      for (std::size_t k = 0; k < rows[y].size(); ++k) {
        const std::size_t at = row_start[y] + offsets[y][k];
        ASSERT_EQ(shade_span(shader, rows[y][k], &alone.intensity[at], &alone.rgba[at]), Status::ok);
      }
    }
    std::vector<std::thread> threads;
    std::vector<Status> status(kThreads, Status::ok);
    for (int t = 0; t < kThreads; ++t) {
      threads.emplace_back([&, t] {
        SpanQueue queue(shader);
        for (int y = t; y < kRows; y += kThreads) {
          for (std::size_t k = 0; k < rows[y].size(); ++k) {
            const std::size_t at = row_start[y] + offsets[y][k];
            const Status s = queue.push(rows[y][k], &threaded.intensity[at], &threaded.rgba[at]);
            if (s != Status::ok) status[t] = s;
          }
        }
        if (queue.flush() != Status::ok) status[t] = Status::bad_shader;
      });
    }
    for (std::thread& th : threads) th.join();
    for (int t = 0; t < kThreads; ++t) EXPECT_EQ(status[t], Status::ok) << "thread " << t;
    EXPECT_TRUE(threaded == alone) << method_name(method);
  }
}

}  // namespace
