// Dispatch: forcing an ISA through ShadingSetup::isa, refusing ISAs the CPU or the build lacks, the process
// default following SPANSHADE_ISA (checked in a child process, since the default is read once per process),
// and the default matching /proc/cpuinfo (natively) or SPANSHADE_EXPECT_ISA (under qemu CPU models, where
// /proc/cpuinfo still shows the host: see tests/qemu.cmake).
#include <unistd.h>

#include <array>
#include <cstdio>
#include <fstream>
#include <set>
#include <sstream>

#include <shader_state.hpp>

#include "support.hpp"

namespace spanshade::test {
namespace {

const char* env(const char* name) {
  const char* v = std::getenv(name);
  return v != nullptr && *v != '\0' ? v : nullptr;
}

Isa isa_named(const std::string& name) {
  Isa isa = Isa::best;
  EXPECT_TRUE(isa_from_name(name.c_str(), &isa)) << name;
  return isa;
}

// The accessors say what prepare() chose, and an unprepared or failed Shader is recognisably so.
TEST(Dispatch, ShaderAccessors) {
  Shader blank;
  EXPECT_FALSE(shader_prepared(blank));
  EXPECT_EQ(shader_isa(blank), Isa::best);
  EXPECT_EQ(shader_method(blank), Method::exact);
  ShadingSetup setup;
  setup.method = Method::lyon;
  Shader shader;
  ASSERT_EQ(prepare(setup, &shader), Status::ok);
  EXPECT_TRUE(shader_prepared(shader));
  EXPECT_EQ(shader_method(shader), Method::lyon);
  EXPECT_EQ(shader_isa(shader), default_isa());
  const Shader copy = shader;  // copies as bytes
  EXPECT_TRUE(shader_prepared(copy));
  setup.material.exponent = -1.0f;
  EXPECT_EQ(prepare(setup, &shader), Status::bad_exponent);
  EXPECT_FALSE(shader_prepared(shader));
  EXPECT_EQ(shader_isa(shader), Isa::best);
}

TEST(Dispatch, ForcedIsaIsUsed) {
  std::set<detail::SpanFn> kernels;
  for (Isa isa : kAllIsas) {
    if (!isa_supported(isa)) continue;
    ShadingSetup setup;
    setup.isa = isa;
    Shader shader;
    ASSERT_EQ(prepare(setup, &shader), Status::ok) << isa_name(isa);
    EXPECT_EQ(shader_isa(shader), isa) << isa_name(isa);
    EXPECT_EQ(shader_method(shader), setup.method) << isa_name(isa);
    kernels.insert(detail::state_of(shader).fn);
  }
  // One distinct kernel per ISA: forcing really changes the code that runs.
  int supported = 0;
  for (Isa isa : kAllIsas) supported += isa_supported(isa) ? 1 : 0;
  EXPECT_EQ(int(kernels.size()), supported);
  EXPECT_TRUE(isa_supported(Isa::scalar));
}

TEST(Dispatch, IsaTheCpuOrBuildLacksIsRefused) {
  ShadingSetup setup;
  setup.isa = static_cast<Isa>(9);
  Shader shader;
  EXPECT_EQ(prepare(setup, &shader), Status::bad_isa);
  int lacking = 0;
  for (Isa isa : kAllIsas) {
    if (isa_supported(isa)) continue;
    ++lacking;
    setup.isa = isa;
    const Status want = isa_compiled(isa) ? Status::isa_not_supported : Status::isa_not_compiled;
    EXPECT_EQ(prepare(setup, &shader), want) << isa_name(isa);
    Span span;
    span.count = 4;
    Guarded g(0, 0);
    EXPECT_EQ(shade_span(shader, span, g.intensity(), g.rgba()), Status::bad_shader) << isa_name(isa);
  }
  if (lacking == 0) GTEST_SKIP() << "this CPU supports every compiled ISA (the qemu runs cover this test)";
}

// The other architecture's ISAs are never compiled (an AArch64 build has no cpuid code and no x86 kernels, an x86
// build no NEON kernels): forcing one is a clear error, not a fallback.
TEST(Dispatch, OtherArchitecturesIsasAreNotCompiled) {
#if defined(__aarch64__)
  const Isa foreign[] = {Isa::sse41, Isa::avx2, Isa::avx512};
#else
  const Isa foreign[] = {Isa::neon};
#endif
  for (Isa isa : foreign) {
    EXPECT_FALSE(isa_compiled(isa)) << isa_name(isa);
    EXPECT_FALSE(isa_supported(isa)) << isa_name(isa);
    ShadingSetup setup;
    setup.isa = isa;
    Shader shader;
    EXPECT_EQ(prepare(setup, &shader), Status::isa_not_compiled) << isa_name(isa);
  }
}

// The ISA the CPU flags say the best bundle is (STYLE.md: avx512 = F+CD+DQ+BW+VL, avx2 = AVX2+FMA, sse41).
// On AArch64 Advanced SIMD is part of the architecture: neon whenever it is compiled (under qemu-aarch64,
// /proc/cpuinfo shows the x86 host anyway).
Isa best_from_cpuinfo() {
#if defined(__aarch64__)
  return isa_compiled(Isa::neon) ? Isa::neon : Isa::scalar;
#else
  std::ifstream in("/proc/cpuinfo");
  std::string line;
  std::set<std::string> flags;
  while (std::getline(in, line)) {
    if (line.rfind("flags", 0) != 0) continue;
    std::istringstream words(line.substr(line.find(':') + 1));
    for (std::string w; words >> w;) flags.insert(w);
    break;
  }
  const auto has = [&](std::initializer_list<const char*> names) {
    for (const char* n : names) {
      if (!flags.count(n)) return false;
    }
    return true;
  };
  if (has({"avx512f", "avx512bw", "avx512dq", "avx512cd", "avx512vl"}) && isa_compiled(Isa::avx512)) return Isa::avx512;
  if (has({"avx2", "fma"}) && isa_compiled(Isa::avx2)) return Isa::avx2;
  if (has({"sse4_1"}) && isa_compiled(Isa::sse41)) return Isa::sse41;
  return Isa::scalar;
#endif
}

TEST(Dispatch, DefaultMatchesCpuinfo) {
  if (env("SPANSHADE_ISA")) GTEST_SKIP() << "SPANSHADE_ISA is set";
  if (env("SPANSHADE_EXPECT_ISA")) GTEST_SKIP() << "emulated CPU model: /proc/cpuinfo shows the host (see ExpectedIsa)";
  EXPECT_EQ(default_isa_status(), Status::ok);
  EXPECT_STREQ(isa_name(default_isa()), isa_name(best_from_cpuinfo()));
}

// Under qemu-x86_64 -cpu Nehalem / Haswell (tests/qemu.cmake) dispatch must pick sse41 / avx2, and nothing higher
// may count as supported.
TEST(Dispatch, ExpectedIsa) {
  const char* expected = env("SPANSHADE_EXPECT_ISA");
  if (!expected) GTEST_SKIP() << "SPANSHADE_EXPECT_ISA not set";
  const Isa want = isa_named(expected);
  EXPECT_EQ(default_isa_status(), Status::ok);
  EXPECT_STREQ(isa_name(default_isa()), expected);
  for (Isa isa : kAllIsas) {
    if (static_cast<int>(isa) > static_cast<int>(want)) {
      EXPECT_FALSE(isa_supported(isa)) << isa_name(isa);
    }
  }
}

// ---- SPANSHADE_ISA, in a child process ----------------------------------------------------------------------------
// The child is this binary, filtered to DispatchChild.Check, with SPANSHADE_CHILD_EXPECT saying what it must see:
// "isa:<name>" (default_isa() and prepare(Isa::best) use it) or "status:<number>" (both fail with that status).
TEST(DispatchChild, Check) {
  const char* expect = env("SPANSHADE_CHILD_EXPECT");
  if (!expect) GTEST_SKIP() << "helper for the SPANSHADE_ISA tests; runs only in their child process";
  const std::string e = expect;
  ShadingSetup setup;
  Shader shader;
  if (e.rfind("isa:", 0) == 0) {
    const Isa want = isa_named(e.substr(4));
    EXPECT_EQ(default_isa_status(), Status::ok);
    EXPECT_EQ(default_isa(), want);
    ASSERT_EQ(prepare(setup, &shader), Status::ok);
    EXPECT_EQ(shader_isa(shader), want);
  } else {
    const auto want = static_cast<Status>(std::stoi(e.substr(7)));
    EXPECT_EQ(default_isa_status(), want) << status_message(default_isa_status());
    EXPECT_EQ(prepare(setup, &shader), want);
    setup.isa = Isa::scalar;  // an explicitly forced ISA does not depend on the environment
    EXPECT_EQ(prepare(setup, &shader), Status::ok);
  }
}

// Runs the child with SPANSHADE_ISA=value; true if its one test ran and passed. Under an emulator the child must
// see the same CPU model: SPANSHADE_TEST_LAUNCHER (set by tests/qemu.cmake, e.g. "qemu-x86_64 -cpu Nehalem")
// is put in front of the command. The gtest shard variables are dropped: a sharded parent's (the ASan preset's
// SPANSHADE_TEST_SHARDS) would filter the child's one test away.
::testing::AssertionResult child_passes(const std::string& value, const std::string& expect) {
  std::array<char, 4096> exe{};
  const ssize_t len = readlink("/proc/self/exe", exe.data(), exe.size() - 1);
  if (len <= 0) return ::testing::AssertionFailure() << "cannot read /proc/self/exe";
  const char* launcher = env("SPANSHADE_TEST_LAUNCHER");
  const std::string cmd = "env -u GTEST_TOTAL_SHARDS -u GTEST_SHARD_INDEX -u GTEST_SHARD_STATUS_FILE SPANSHADE_ISA='" +
                          value + "' SPANSHADE_CHILD_EXPECT='" + expect + "' " +
                          (launcher ? std::string(launcher) + " '" : "'") + std::string(exe.data(), std::size_t(len)) +
                          "' --gtest_filter=DispatchChild.Check 2>&1";
  FILE* pipe = popen(cmd.c_str(), "r");
  if (!pipe) return ::testing::AssertionFailure() << "popen failed: " << cmd;
  std::string out;
  std::array<char, 512> buf{};
  while (std::fgets(buf.data(), int(buf.size()), pipe)) out += buf.data();
  const int rc = pclose(pipe);
  if (rc != 0 || out.find("[  PASSED  ] 1 test") == std::string::npos || out.find("SKIPPED") != std::string::npos) {
    return ::testing::AssertionFailure() << "SPANSHADE_ISA=" << value << " (expect " << expect << "), exit " << rc
                                         << ":\n"
                                         << out;
  }
  return ::testing::AssertionSuccess();
}

std::string status_expect(Status s) { return "status:" + std::to_string(static_cast<int>(s)); }

TEST(Dispatch, EnvIsaForcesTheDefault) {
  EXPECT_TRUE(child_passes("scalar", "isa:scalar"));
  for (Isa isa : {Isa::sse41, Isa::avx2, Isa::avx512, Isa::neon}) {
    if (isa_supported(isa)) {
      EXPECT_TRUE(child_passes(isa_name(isa), std::string("isa:") + isa_name(isa)));
    }
  }
}

TEST(Dispatch, BogusEnvIsaFailsPrepare) {
  EXPECT_TRUE(child_passes("bogus", status_expect(Status::bad_env_isa)));
  EXPECT_TRUE(child_passes("best", status_expect(Status::bad_env_isa)));
  EXPECT_TRUE(child_passes("SSE41", status_expect(Status::bad_env_isa)));
}

TEST(Dispatch, EnvIsaTheCpuLacksFailsPrepare) {
  int lacking = 0;
  for (Isa isa : kAllIsas) {
    if (isa_supported(isa) || !isa_compiled(isa)) continue;
    ++lacking;
    EXPECT_TRUE(child_passes(isa_name(isa), status_expect(Status::env_isa_not_supported)));
  }
  if (lacking == 0) GTEST_SKIP() << "this CPU supports every compiled ISA (the qemu runs cover this test)";
}

}  // namespace
}  // namespace spanshade::test
