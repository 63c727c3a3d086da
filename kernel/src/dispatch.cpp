// Which ISAs this CPU and OS support, the process default ISA, and the kernel table for each ISA.
// x86: CPU detection is done here with cpuid and xgetbv, not by xsimd 8.1 (its detection is wrong on this
// kind of machine and never checks XCR0: STYLE.md, xsimd pitfall 1). AArch64: Advanced SIMD (neon) is part of
// the base architecture the Linux ABI requires (the compiler already uses its registers for scalar float).
#include "dispatch.hpp"

#if defined(__x86_64__) || defined(__i386__)
#define SPANSHADE_X86 1
#include <cpuid.h>
#endif

#include <initializer_list>

#include <cstdint>
#include <cstdlib>
#include <cstring>

namespace spanshade::detail {
namespace {

struct CpuFeatures {
  bool sse41 = false, avx2 = false, avx512 = false, neon = false;
};

#if SPANSHADE_X86
std::uint64_t read_xcr0() noexcept {
  std::uint32_t lo = 0, hi = 0;
  __asm__ volatile("xgetbv" : "=a"(lo), "=d"(hi) : "c"(0));
  return (static_cast<std::uint64_t>(hi) << 32) | lo;
}

CpuFeatures detect() noexcept {
  CpuFeatures f;
  unsigned a = 0, b = 0, c = 0, d = 0;
  if (!__get_cpuid(1, &a, &b, &c, &d)) return f;
  f.sse41 = (c & bit_SSE4_1) != 0;
  const bool osxsave = (c & bit_OSXSAVE) != 0;
  const bool avx = (c & bit_AVX) != 0;
  const bool fma = (c & bit_FMA) != 0;
  if (!osxsave) return f;  // the OS does not save the wider registers: nothing beyond SSE
  const std::uint64_t xcr0 = read_xcr0();
  const bool os_avx = (xcr0 & 0x6) == 0x6;       // XMM and YMM state
  const bool os_avx512 = (xcr0 & 0xE6) == 0xE6;  // + opmask, ZMM_Hi256, Hi16_ZMM
  unsigned a7 = 0, b7 = 0, c7 = 0, d7 = 0;
  if (!__get_cpuid_count(7, 0, &a7, &b7, &c7, &d7)) return f;
  f.avx2 = avx && fma && os_avx && (b7 & bit_AVX2) != 0;
  const unsigned need512 = bit_AVX512F | bit_AVX512CD | bit_AVX512DQ | bit_AVX512BW | bit_AVX512VL;
  f.avx512 = f.avx2 && os_avx512 && (b7 & need512) == need512;
  return f;
}
#else
CpuFeatures detect() noexcept {
  CpuFeatures f;
#if defined(__aarch64__)
  f.neon = true;
#endif
  return f;
}
#endif

struct DefaultIsa {
  Isa isa = Isa::scalar;
  Status status = Status::ok;
};

DefaultIsa choose_default() noexcept {
  DefaultIsa r;
  for (Isa i : {Isa::avx512, Isa::avx2, Isa::sse41, Isa::neon, Isa::scalar}) {
    if (isa_supported(i)) {
      r.isa = i;
      break;
    }
  }
  const char* env = std::getenv("SPANSHADE_ISA");
  if (env == nullptr || *env == '\0') return r;
  Isa forced;
  if (!isa_from_name(env, &forced) || forced == Isa::best) {
    r.status = Status::bad_env_isa;
  } else if (!isa_compiled(forced)) {
    r.status = Status::isa_not_compiled;
  } else if (!isa_supported(forced)) {
    r.status = Status::env_isa_not_supported;
  } else {
    r.isa = forced;
  }
  return r;
}

const DefaultIsa& default_choice() noexcept {
  static const DefaultIsa choice = choose_default();  // once per process, thread-safe
  return choice;
}

}  // namespace

const KernelTable* table_for(Isa isa) noexcept {
  switch (isa) {
    case Isa::scalar: return &kScalarTable;
#if SPANSHADE_HAVE_SSE41
    case Isa::sse41: return &kSse41Table;
#endif
#if SPANSHADE_HAVE_AVX2
    case Isa::avx2: return &kAvx2Table;
#endif
#if SPANSHADE_HAVE_AVX512
    case Isa::avx512: return &kAvx512Table;
#endif
#if SPANSHADE_HAVE_NEON
    case Isa::neon: return &kNeonTable;
#endif
    default: return nullptr;
  }
}

bool cpu_supports(Isa isa) noexcept {
  static const CpuFeatures f = detect();
  switch (isa) {
    case Isa::scalar: return true;
    case Isa::sse41: return f.sse41;
    case Isa::avx2: return f.avx2;
    case Isa::avx512: return f.avx512;
    case Isa::neon: return f.neon;
    default: return false;
  }
}

}  // namespace spanshade::detail

namespace spanshade {

bool isa_compiled(Isa isa) noexcept { return detail::table_for(isa) != nullptr; }
bool isa_supported(Isa isa) noexcept { return isa_compiled(isa) && detail::cpu_supports(isa); }
Isa default_isa() noexcept { return detail::default_choice().isa; }
Status default_isa_status() noexcept { return detail::default_choice().status; }

}  // namespace spanshade
