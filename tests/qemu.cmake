# Reruns the test binary under qemu-user CPU models that lack the host's higher ISAs (STYLE.md pitfall 6):
#   -cpu Nehalem: SSE4.1, no AVX: dispatch must pick sse41;   -cpu Haswell: AVX2+FMA, no AVX-512: avx2.
# A higher instruction leaking into a lower path (for example a COMDAT the linker took from the AVX2 or AVX-512
# object in a Debug build) is SIGILL there. Works in any build type (the binary is whatever was built).
# SPANSHADE_TEST_QUICK shrinks the random sweeps (a Release run takes ~30 s; a Debug one at -O0 4-5 minutes,
# hence the timeout);
# SPANSHADE_TEST_LAUNCHER lets the dispatch tests run their child processes under the same CPU model.
# x86 builds only: an AArch64 build has no x86 ISA to check (its own emulated run is scripts/cross-aarch64.sh).
find_program(SPANSHADE_QEMU_X86_64 qemu-x86_64)
if(NOT CMAKE_SYSTEM_PROCESSOR MATCHES "^(x86_64|AMD64|amd64)$")
  message(STATUS "not an x86-64 build: the qemu-x86_64 Nehalem/Haswell CPU-model tests are not registered")
elseif(SPANSHADE_QEMU_X86_64)
  # Nehalem: every kernel suite on scalar and sse41 (the higher ISAs skip) and the dispatch checks: an AVX, AVX2
  # or AVX-512 instruction in the code those paths run is SIGILL there. Haswell adds only what Nehalem cannot
  # see, an AVX-512 instruction in the avx2 paths: the avx2 instances of the suites and the dispatch checks.
  set(_qemu_filter_Nehalem "Dispatch*:AllIsas/*:Names.*")
  set(_qemu_filter_Haswell "Dispatch*:AllIsas/*/avx2:Names.*")
  foreach(model_isa IN ITEMS "Nehalem:sse41" "Haswell:avx2")
    string(REPLACE ":" ";" _pair ${model_isa})
    list(GET _pair 0 _model)
    list(GET _pair 1 _isa)
    if(NOT _isa IN_LIST SPANSHADE_ISAS)
      continue()  # e.g. a scalar-only build: dispatch cannot pick what was not compiled
    endif()
    add_test(NAME qemu_${_model}
             COMMAND ${SPANSHADE_QEMU_X86_64} -cpu ${_model} $<TARGET_FILE:spanshade_kernel_tests>
                     --gtest_filter=${_qemu_filter_${_model}})
    set_tests_properties(qemu_${_model} PROPERTIES
      TIMEOUT 900
      ENVIRONMENT "SPANSHADE_EXPECT_ISA=${_isa};SPANSHADE_TEST_QUICK=1;SPANSHADE_TEST_LAUNCHER=${SPANSHADE_QEMU_X86_64} -cpu ${_model}")
  endforeach()
else()
  message(STATUS "qemu-x86_64 not found: the Nehalem/Haswell CPU-model tests are not registered")
endif()
