cmake_minimum_required(VERSION 3.21...3.25)
project(spanshade VERSION 0.2.0 LANGUAGES C CXX
        DESCRIPTION "SIMD Phong shading of raster spans with adaptive normalization")

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(PROJECT_IS_TOP_LEVEL AND NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)  # never a parent's
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(SPANSHADE_BUILD_TESTS "Build the tests" ${PROJECT_IS_TOP_LEVEL})
option(SPANSHADE_BUILD_BENCH "Build the benchmarks" ${PROJECT_IS_TOP_LEVEL})
option(SPANSHADE_BUILD_TOOLS "Build the CLI and the rasterizer" ${PROJECT_IS_TOP_LEVEL})
option(SPANSHADE_WERROR "Treat warnings as errors" OFF)
option(SPANSHADE_SANITIZE "Build with ASan and UBSan" OFF)
option(SPANSHADE_TSAN "Build with ThreadSanitizer (not together with SPANSHADE_SANITIZE)" OFF)
option(SPANSHADE_INSTALL "Generate the install target" ${PROJECT_IS_TOP_LEVEL})
option(SPANSHADE_FUZZ "Build the libFuzzer harnesses in fuzz/ (clang; instruments the whole build)" OFF)
# Meshes from outside the repository, opt-in: the benchmarks' default mesh set and the mesh tests add every
# mesh file in this directory. Empty (the default): only the bundled meshes/ and the procedural ones.
set(SPANSHADE_EXTRA_MESH_DIR "" CACHE PATH "Directory of extra meshes for the default mesh set (empty: none)")

if(PROJECT_IS_TOP_LEVEL)
  set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
endif()

# Warnings for this project's own targets (never forced on a parent project). -Wconversion flags every
# implicit narrowing (double to float, 64- to 32-bit integers), so that a float32 kernel never rounds where
# nobody meant it to: every target compiles without one (gcc 12, every ISA unit including NEON; clang 14 for the
# fuzz build). Clang's -Wconversion also holds -Wsign-conversion, which gcc's C++ one does not: 56 int/size_t
# sign changes in raster/, tools/ and fuzz/ (none in the kernel), none a narrowing, so it stays off there.
# The option is for a compiler whose -Wconversion flags more than these two. The SIMD ISA units leave it out
# (kernel/CMakeLists.txt): it cost 10 % of a unit's compile time (isa_scalar.cpp 38.0 s against 34.4 s user,
# gcc 12, Zen 5), which every CI job pays per unit, and the kernel templates they instantiate are the scalar
# unit's, which keeps it.
option(SPANSHADE_WCONVERSION "Add -Wconversion to the project's warnings" ON)
add_library(spanshade_warnings INTERFACE)
target_compile_options(spanshade_warnings INTERFACE -Wall -Wextra -Wshadow
                       $<$<BOOL:${SPANSHADE_WCONVERSION}>:-Wconversion>
                       $<$<AND:$<BOOL:${SPANSHADE_WCONVERSION}>,$<CXX_COMPILER_ID:Clang>>:-Wno-sign-conversion>
                       $<$<BOOL:${SPANSHADE_WERROR}>:-Werror>)

if(SPANSHADE_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()
if(SPANSHADE_TSAN)
  add_compile_options(-fsanitize=thread -fno-omit-frame-pointer)
  add_link_options(-fsanitize=thread)
endif()
if(SPANSHADE_FUZZ)  # coverage for libFuzzer everywhere; only the harnesses link -fsanitize=fuzzer
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

add_subdirectory(kernel)
if(SPANSHADE_BUILD_TOOLS OR SPANSHADE_BUILD_TESTS OR SPANSHADE_BUILD_BENCH OR SPANSHADE_FUZZ)
  find_package(glm REQUIRED)
  add_subdirectory(kernel/reference)
endif()
if(SPANSHADE_BUILD_TOOLS)
  if(EXISTS ${PROJECT_SOURCE_DIR}/raster/CMakeLists.txt)
    add_subdirectory(raster)
  endif()
  add_subdirectory(tools)
endif()
if(SPANSHADE_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(SPANSHADE_BUILD_BENCH)
  add_subdirectory(bench)
endif()
if(SPANSHADE_FUZZ)
  add_subdirectory(fuzz)
endif()
