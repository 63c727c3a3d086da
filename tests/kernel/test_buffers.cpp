// Output hygiene, per ISA and method: nothing is written outside [0, count) at any start offset, count 0 and
// a negative count write nothing, and a pixel's value does not depend on where the output starts or, for the
// methods whose pixel value is a function of (n0, dn, index) alone, on the span's length.
#include "support.hpp"

namespace spanshade::test {
namespace {

class Buffers : public IsaTest {
 protected:
  // Diffuse, integer and non-integer specular kernels (the three variants prepare() picks from).
  static ShadingSetup setup_for(std::mt19937& rng, const Span& span, int variant, Method m, Isa isa) {
    const double exponent = variant == 0 ? -1.0 : variant == 1 ? 32.0 : 2.5;
    return random_setup(rng, span, exponent, m, isa);
  }
};

// Every length 0..3*64+1 at every start offset 0..15 (all tail shapes of every vector width), both outputs.
TEST_P(Buffers, NothingWrittenPastCountAtAnyOffset) {
  std::mt19937 rng(2001);
  for (Method m : kAllMethods) {
    for (int variant = 0; variant < 3; ++variant) {
      for (int count = 0; count <= 3 * 64 + 1; count += quick_mode() ? 7 : 1) {
        const SpanCase c = make_span(rng, count, 30.0, 1.0, 0.9);
        const ShadingSetup setup = setup_for(rng, c.span, variant, m, isa());
        const Shader shader = must_prepare(setup);
        for (int offset = 0; offset < 16; ++offset) {
          Guarded g(count, offset);
          ASSERT_EQ(shade_span(shader, c.span, g.intensity(), g.rgba()), Status::ok);
          std::string where;
          ASSERT_TRUE(g.intact(&where)) << label_of(isa(), m, "count " + std::to_string(count)) << ": wrote at "
                                        << where;
          // Each output alone (the other null) writes the same values.
          Guarded only_f(count, offset), only_u(count, offset);
          ASSERT_EQ(shade_span(shader, c.span, only_f.intensity(), nullptr), Status::ok);
          ASSERT_EQ(shade_span(shader, c.span, nullptr, only_u.rgba()), Status::ok);
          ASSERT_TRUE(only_f.intact(&where)) << where;
          ASSERT_TRUE(only_u.intact(&where)) << where;
          for (int i = 0; i < count; ++i) {
            ASSERT_EQ(std::memcmp(&only_f.intensity()[i], &g.intensity()[i], sizeof(float)), 0)
                << label_of(isa(), m, "pixel " + std::to_string(i));
            ASSERT_EQ(only_u.rgba()[i], g.rgba()[i]) << label_of(isa(), m, "pixel " + std::to_string(i));
          }
        }
      }
    }
  }
}

TEST_P(Buffers, ZeroAndNegativeCountWriteNothing) {
  std::mt19937 rng(2002);
  for (Method m : kAllMethods) {
    ShadingSetup setup;
    setup.method = m;
    setup.isa = isa();
    const Shader shader = must_prepare(setup);
    for (int count : {0, -1, -16, -(1 << 30), kMaxSpanPixels + 1}) {
      Span span = make_span(rng, 8, 20.0, 1.0, 1.0).span;
      span.count = count;
      Guarded g(0, 5);
      const Status want = count == 0 ? Status::ok : Status::bad_count;
      EXPECT_EQ(shade_span(shader, span, g.intensity(), g.rgba()), want)
          << label_of(isa(), m, "count " + std::to_string(count));
      EXPECT_TRUE(g.untouched()) << label_of(isa(), m, "count " + std::to_string(count)) << " wrote something";
      SpanJob job{span, g.intensity(), g.rgba()};
      EXPECT_EQ(shade_spans(shader, &job, 1), want)
          << label_of(isa(), m, "shade_spans, count " + std::to_string(count));
      EXPECT_TRUE(g.untouched()) << label_of(isa(), m, "shade_spans, count " + std::to_string(count));
    }
  }
}

// A Shader that prepare() did not fill is refused, and nothing is written.
TEST_P(Buffers, UnpreparedShaderWritesNothing) {
  Shader blank;
  Span span;
  span.count = 4;
  Guarded g(0, 3);
  EXPECT_EQ(shade_span(blank, span, g.intensity(), g.rgba()), Status::bad_shader);
  EXPECT_TRUE(g.untouched());
}

// Output offset (alignment) never changes a value, for every method.
TEST_P(Buffers, ValuesDoNotDependOnOutputOffset) {
  std::mt19937 rng(2003);
  for (Method m : kAllMethods) {
    for (int variant = 0; variant < 3; ++variant) {
      for (int k = 0; k < scaled(8); ++k) {
        const SpanCase c = random_span(rng, 300);
        const Shader shader = must_prepare(setup_for(rng, c.span, variant, m, isa()));
        const Shaded base = shade_checked(shader, c.span, 0, label_of(isa(), m));
        for (int offset = 1; offset < 16; ++offset) {
          const Shaded moved = shade_checked(shader, c.span, offset, label_of(isa(), m));
          for (int i = 0; i < c.span.count; ++i) {
            ASSERT_EQ(std::memcmp(&moved.intensity[std::size_t(i)], &base.intensity[std::size_t(i)], sizeof(float)), 0)
                << label_of(isa(), m, "offset " + std::to_string(offset) + ", pixel " + std::to_string(i)) << ": "
                << moved.intensity[std::size_t(i)] << " vs " << base.intensity[std::size_t(i)];
            ASSERT_EQ(moved.rgba[std::size_t(i)], base.rgba[std::size_t(i)]);
          }
        }
      }
    }
  }
}

// For exact, exact-ieee, exact-naive and floor a pixel's value is a function of n0, dn and its index only, so a
// prefix of a span (same n0 and dn, smaller count) shades its pixels bit-identically. (lyon is not in the list:
// it scales the span by (|P(0)| |P(m)|)^-1/2, which depends on the last pixel; see method_direct.inl.)
// Exception by design: exact and exact-ieee take the vector form on spans whose |P|^2 dips below 1/16 of its
// larger end (ends > ~150 deg apart; see shade_exact), so a prefix on the other side of that line may differ
// in the last bit. Such pairs are left out here.
namespace {
bool careful_path(const Span& s) {
  const auto q = [&](double i) {
    double sum = 0.0;
    for (int c = 0; c < 3; ++c) sum += (s.n0[c] + i * s.dn[c]) * (s.n0[c] + i * s.dn[c]);
    return sum;
  };
  const int m = s.count > 0 ? s.count - 1 : 0;
  double lo = std::min(q(0), q(m)), hi = std::max(q(0), q(m));
  for (int i = 0; i <= m; ++i) lo = std::min(lo, q(i));
  return lo < hi / 12.0;  // a margin around the kernel's 1/16 for float rounding
}
}  // namespace

TEST_P(Buffers, PrefixOfASpanShadesIdentically) {
  std::mt19937 rng(2004);
  for (Method m : {Method::exact, Method::exact_ieee, Method::exact_naive, Method::floor}) {
    for (int variant = 0; variant < 3; ++variant) {
      for (int k = 0; k < scaled(12); ++k) {
        const SpanCase c = random_span(rng, 1024);
        const Shader shader = must_prepare(setup_for(rng, c.span, variant, m, isa()));
        const Shaded full = shade_checked(shader, c.span, 0, label_of(isa(), m));
        std::uniform_int_distribution<int> len(0, c.span.count);
        for (int trial = 0; trial < 6; ++trial) {
          Span prefix = c.span;
          prefix.count = trial == 0 ? std::min(1, c.span.count) : len(rng);
          // exact-naive too: it takes the careful path there, recentred on the span's own shortest pixel.
          if (m != Method::floor && (careful_path(c.span) || careful_path(prefix))) continue;
          const Shaded part = shade_checked(shader, prefix, trial, label_of(isa(), m));
          for (int i = 0; i < prefix.count; ++i) {
            ASSERT_EQ(std::memcmp(&part.intensity[std::size_t(i)], &full.intensity[std::size_t(i)], sizeof(float)), 0)
                << label_of(isa(), m,
                            "prefix " + std::to_string(prefix.count) + " of " + std::to_string(c.span.count) +
                                ", pixel " + std::to_string(i))
                << ": " << part.intensity[std::size_t(i)] << " vs " << full.intensity[std::size_t(i)];
            ASSERT_EQ(part.rgba[std::size_t(i)], full.rgba[std::size_t(i)]);
          }
        }
      }
    }
  }
}

// shade_spans() gives the same bits as one shade_span() per job, and a bad job anywhere shades no job.
TEST_P(Buffers, BatchEqualsSingleCalls) {
  std::mt19937 rng(2005);
  for (Method m : kAllMethods) {
    const SpanCase first = random_span(rng, 200);
    const Shader shader = must_prepare(setup_for(rng, first.span, 1, m, isa()));
    std::vector<SpanCase> spans;
    for (int k = 0; k < 37; ++k) spans.push_back(random_span(rng, 200));
    std::vector<Guarded> batch_out, single_out;
    std::vector<SpanJob> jobs;
    for (const SpanCase& c : spans) {
      batch_out.emplace_back(c.span.count, int(jobs.size() % 16));
      single_out.emplace_back(c.span.count, int(jobs.size() % 16));
      jobs.push_back(SpanJob{c.span, nullptr, nullptr});
    }
    for (std::size_t k = 0; k < jobs.size(); ++k) {
      jobs[k].intensity = batch_out[k].intensity();
      jobs[k].rgba = batch_out[k].rgba();
      ASSERT_EQ(shade_span(shader, spans[k].span, single_out[k].intensity(), single_out[k].rgba()), Status::ok);
    }
    ASSERT_EQ(shade_spans(shader, jobs.data(), std::int32_t(jobs.size())), Status::ok);
    for (std::size_t k = 0; k < jobs.size(); ++k) {
      std::string where;
      ASSERT_TRUE(batch_out[k].intact(&where)) << label_of(isa(), m, "job " + std::to_string(k)) << ": " << where;
      const int count = spans[k].span.count;
      EXPECT_EQ(std::memcmp(batch_out[k].intensity(), single_out[k].intensity(), sizeof(float) * std::size_t(count)), 0)
          << label_of(isa(), m, "job " + std::to_string(k));
      EXPECT_EQ(std::memcmp(batch_out[k].rgba(), single_out[k].rgba(), sizeof(std::uint32_t) * std::size_t(count)), 0)
          << label_of(isa(), m, "job " + std::to_string(k));
    }
    // A bad count anywhere (first, middle, last; negative or too large): every job untouched.
    for (const auto& [at, bad] : {std::pair{0, -1}, std::pair{2, -3}, std::pair{4, kMaxSpanPixels + 1}}) {
      std::vector<Guarded> out2;
      std::vector<SpanJob> jobs2;
      for (std::size_t k = 0; k < 5; ++k) out2.emplace_back(spans[k].span.count, int(k));
      for (std::size_t k = 0; k < 5; ++k) jobs2.push_back(SpanJob{spans[k].span, out2[k].intensity(), out2[k].rgba()});
      jobs2[std::size_t(at)].span.count = bad;
      const std::string label = label_of(isa(), m, "count " + std::to_string(bad) + " at job " + std::to_string(at));
      EXPECT_EQ(shade_spans(shader, jobs2.data(), 5), Status::bad_count) << label;
      for (std::size_t k = 0; k < 5; ++k) EXPECT_TRUE(out2[k].untouched()) << label << ": job " << k << " written";
    }
  }
}

INSTANTIATE_TEST_SUITE_P(AllIsas, Buffers, ::testing::ValuesIn(kAllIsas), IsaParamName{});

}  // namespace
}  // namespace spanshade::test
