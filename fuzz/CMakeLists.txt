# libFuzzer harnesses (clang only; -DSPANSHADE_FUZZ=ON instruments the whole build with
# -fsanitize=fuzzer-no-link,address,undefined, see the top-level CMakeLists.txt). Run: scripts/fuzz.sh.
if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "SPANSHADE_FUZZ needs clang (libFuzzer): configure with CXX=clang++-14 CC=clang-14")
endif()

add_executable(fuzz_span fuzz_span.cpp)
target_link_libraries(fuzz_span PRIVATE spanshade spanshade_internal spanshade_reference spanshade_warnings)
target_link_options(fuzz_span PRIVATE -fsanitize=fuzzer)

# Mesh loading, when the rasterizer library (raster/, assimp) is part of the build.
if(TARGET spanshade_raster AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_mesh.cpp)
  add_executable(fuzz_mesh fuzz_mesh.cpp)
  target_link_libraries(fuzz_mesh PRIVATE spanshade_raster spanshade_warnings)
  target_link_options(fuzz_mesh PRIVATE -fsanitize=fuzzer)
endif()
