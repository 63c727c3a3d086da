// The floating-point control state a caller may set around shade_span(): x86's MXCSR (FTZ and DAZ) or
// AArch64's FPCR (FZ flushes denormal inputs and results alike, x86's FTZ and DAZ together).
#pragma once

#include <cstdint>

#if defined(__x86_64__) || defined(__i386__)
#include <xmmintrin.h>
#endif

namespace spanshade::test {

#if defined(__x86_64__) || defined(__i386__)
// MXCSR bits 0-5 are sticky exception flags that any inexact or denormal operation sets (the caller's own
// arithmetic included); the state a caller sets, and that must come back unchanged, is the control bits.
inline constexpr std::uint64_t kFlushDenormals = 0x8040u;  // FTZ (bit 15) | DAZ (bit 6)
inline std::uint64_t fp_control() { return _mm_getcsr() & 0xFFC0u; }
inline void set_fp_control(std::uint64_t control) { _mm_setcsr(static_cast<unsigned>(control)); }
#elif defined(__aarch64__)
inline constexpr std::uint64_t kFlushDenormals = std::uint64_t{1} << 24;  // FPCR.FZ (flags live in FPSR)
inline std::uint64_t fp_control() {
  std::uint64_t v;
  __asm__ volatile("mrs %0, fpcr" : "=r"(v) : : "memory");
  return v;
}
inline void set_fp_control(std::uint64_t control) { __asm__ volatile("msr fpcr, %0" : : "r"(control) : "memory"); }
#else
#error "tests/support/fp_control.hpp: no floating-point control register known for this architecture"
#endif

// Returns body() run with the denormals flushed (x86: FTZ and DAZ; AArch64: FZ) when `flush` is true, else as
// the caller's control register stands; the register is restored on the way out of body by any return.
template <class Body>
auto with_denormals_flushed(bool flush, Body&& body) -> decltype(body()) {
  struct Restore {
    std::uint64_t saved;
    ~Restore() { set_fp_control(saved); }
  } const restore{fp_control()};
  if (flush) set_fp_control(restore.saved | kFlushDenormals);
  return body();
}

}  // namespace spanshade::test
