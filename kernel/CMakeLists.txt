# The library: the public API, dispatch, and one translation unit of kernels per ISA.
include(GNUInstallDirs)
# The SIMD ISAs of the target architecture: x86-64 has sse41, avx2 and avx512 (chosen at run time by cpuid),
# AArch64 has neon (Advanced SIMD, always present there). The other architecture's ISAs are never compiled;
# any other processor gets scalar only.
if(CMAKE_SYSTEM_PROCESSOR MATCHES "^(aarch64|arm64|ARM64)$")
  set(_target_isas "neon")
elseif(CMAKE_SYSTEM_PROCESSOR MATCHES "^(x86_64|AMD64|amd64)$")
  set(_target_isas "sse41;avx2;avx512")
else()
  set(_target_isas "")
endif()
set(SPANSHADE_ISAS "${_target_isas}" CACHE STRING "SIMD ISAs compiled in (scalar is always built)")

add_library(spanshade
  src/names.cpp
  src/prepare.cpp
  src/setup_checks.cpp
  src/prepare_lights.cpp
  src/adaptive_budget.cpp
  src/prepare_passes.cpp
  src/isa_resolution.cpp
  src/kernel_select.cpp
  src/entry_points.cpp
  src/shade_passes.cpp
  src/dispatch.cpp
  src/c_api.cpp
  src/span_queue.cpp
  src/triangle_state.cpp
  src/isa_scalar.cpp)
add_library(spanshade::spanshade ALIAS spanshade)
# The kernel's internals for this project's own tests and tools, never installed or exported: what a Shader
# holds (shader_state.hpp, for the kernel's tests), the methods' facts (method_traits.hpp) and the recurrences'
# source (chebyshev.inl) for the tools. These three are all another directory may include from kernel/src
# (scripts/check_include_graph.py, ctest include_graph).
add_library(spanshade_internal INTERFACE)
target_include_directories(spanshade_internal INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(spanshade_internal INTERFACE spanshade)

set(_isa_flags_sse41 "-msse4.1")
set(_isa_flags_avx2 "-mavx2;-mfma")
set(_isa_flags_avx512 "-mavx512f;-mavx512cd;-mavx512dq;-mavx512bw;-mavx512vl;-mavx2;-mfma")
set(_isa_flags_neon "")  # Advanced SIMD is baseline AArch64
# The micro-benchmarks build their reference kernels with the same flags (bench/lean_loop_<isa>.cpp). Without
# optimization gcc 12's AVX-512BW blend macros reject xsimd 8.1's batch<int>: isa_avx512.cpp redefines them,
# the benchmark's avx512 unit takes -Og in Debug instead (no sanitizer or Debug job builds the benchmarks).
foreach(isa sse41 avx2 avx512 neon)
  set(SPANSHADE_ISA_FLAGS_${isa} "${_isa_flags_${isa}}" PARENT_SCOPE)
endforeach()
set(SPANSHADE_ISA_FLAGS_avx512 "${_isa_flags_avx512};$<$<CONFIG:Debug>:-Og>" PARENT_SCOPE)
# scalar means one lane: left to the auto-vectorizer, some kernels (the one-light floor) became SSE2 code and
# others did not, so the scalar rows compared different things.
set_source_files_properties(src/isa_scalar.cpp PROPERTIES COMPILE_OPTIONS
  "$<$<CXX_COMPILER_ID:GNU>:-fno-tree-vectorize>;$<$<CXX_COMPILER_ID:Clang>:-fno-vectorize>;$<$<CXX_COMPILER_ID:Clang>:-fno-slp-vectorize>")
foreach(isa IN LISTS SPANSHADE_ISAS)
  if(NOT isa IN_LIST _target_isas)
    string(REPLACE ";" ", " _expected "${_target_isas}")
    message(FATAL_ERROR "SPANSHADE_ISAS: '${isa}' is not an ISA of ${CMAKE_SYSTEM_PROCESSOR} (expected some of: ${_expected})")
  endif()
  target_sources(spanshade PRIVATE src/isa_${isa}.cpp)
  # -Wconversion only in the scalar unit (the same templates; the top-level CMakeLists.txt says why).
  set_source_files_properties(src/isa_${isa}.cpp PROPERTIES COMPILE_OPTIONS "${_isa_flags_${isa}};-Wno-conversion")
  string(TOUPPER ${isa} _upper)
  target_compile_definitions(spanshade PRIVATE SPANSHADE_HAVE_${_upper}=1)
endforeach()

target_include_directories(spanshade PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
# xsimd is build-only: its include directory, never its target (Debian's leaks -lxtl; STYLE.md pitfall 2).
find_package(xsimd 8.1 REQUIRED)
target_include_directories(spanshade SYSTEM PRIVATE $<TARGET_PROPERTY:xsimd,INTERFACE_INCLUDE_DIRECTORIES>)
# No FMA contraction anywhere: exact-ieee must round identically on every ISA (STYLE.md pitfall 4).
target_compile_options(spanshade PRIVATE -ffp-contract=off)
target_link_libraries(spanshade PRIVATE $<BUILD_INTERFACE:spanshade_warnings>)
set_target_properties(spanshade PROPERTIES
  CXX_VISIBILITY_PRESET hidden
  VISIBILITY_INLINES_HIDDEN ON
  POSITION_INDEPENDENT_CODE ON
  VERSION ${PROJECT_VERSION}
  SOVERSION ${PROJECT_VERSION_MAJOR})
target_compile_features(spanshade PUBLIC cxx_std_17)

if(SPANSHADE_INSTALL)
  include(cmake/install.cmake)
endif()
