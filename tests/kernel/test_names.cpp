// Method and ISA names: one spelling each, round-tripping through the API (the CLI and JSON use them).
#include <gtest/gtest.h>
#include <spanshade/spanshade.h>

#include <set>
#include <string>

using spanshade::Isa;
using spanshade::Method;

TEST(Names, MethodsRoundTrip) {
  const char* expected[] = {"exact-naive", "exact",     "exact-ieee", "gouraud", "lyon",
                            "angular",     "bisection", "adaptive",   "floor"};
  for (int i = 0; i < spanshade::kMethodCount; ++i) {
    const auto m = static_cast<Method>(i);
    EXPECT_STREQ(spanshade::method_name(m), expected[i]);
    Method back{};
    ASSERT_TRUE(spanshade::method_from_name(expected[i], &back));
    EXPECT_EQ(back, m);
  }
  Method out{};
  EXPECT_FALSE(spanshade::method_from_name("phong", &out));
  EXPECT_FALSE(spanshade::method_from_name(nullptr, &out));
}

TEST(Names, IsasRoundTrip) {
  const char* expected[] = {"scalar", "sse41", "avx2", "avx512", "neon"};
  for (int i = 0; i < spanshade::kIsaCount; ++i) {
    Isa back{};
    ASSERT_TRUE(spanshade::isa_from_name(expected[i], &back));
    EXPECT_EQ(static_cast<int>(back), i);
    EXPECT_STREQ(spanshade::isa_name(back), expected[i]);
  }
  Isa out{};
  EXPECT_FALSE(spanshade::isa_from_name("avx", &out));
  EXPECT_FALSE(spanshade::isa_from_name("", &out));
}

TEST(Names, OnlyAdaptiveTakesATolerance) {
  for (int i = 0; i < spanshade::kMethodCount; ++i) {
    const auto m = static_cast<Method>(i);
    EXPECT_EQ(spanshade::method_uses_tolerance(m), m == Method::adaptive) << spanshade::method_name(m);
  }
}
