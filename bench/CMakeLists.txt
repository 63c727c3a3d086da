# Micro-benchmarks of the span kernels (Google Benchmark). See bench_span.cpp for what is measured and
# tools/report/micro_table.py for the table made from its JSON output.
find_package(benchmark REQUIRED)
find_package(xsimd 8.1 REQUIRED)
include(${PROJECT_SOURCE_DIR}/tools/bench/build_info.cmake)

# The lean reference design (lean_loop.hpp), one translation unit per ISA the library has, with the
# library's flags for it; scalar as one lane (not auto-vectorized), like the library's scalar kernels.
add_library(spanshade_lean_loop OBJECT lean_loop.cpp lean_loop_scalar.cpp span_pool.cpp)
target_include_directories(spanshade_lean_loop PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_include_directories(spanshade_lean_loop SYSTEM PRIVATE $<TARGET_PROPERTY:xsimd,INTERFACE_INCLUDE_DIRECTORIES>)
target_link_libraries(spanshade_lean_loop PUBLIC spanshade glm::glm PRIVATE spanshade_warnings)
set_source_files_properties(lean_loop_scalar.cpp PROPERTIES COMPILE_OPTIONS
  "$<$<CXX_COMPILER_ID:GNU>:-fno-tree-vectorize>;$<$<CXX_COMPILER_ID:Clang>:-fno-vectorize>;$<$<CXX_COMPILER_ID:Clang>:-fno-slp-vectorize>")
foreach(isa IN LISTS SPANSHADE_ISAS)
  if(NOT EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/lean_loop_${isa}.cpp)
    continue()  # neon: no reference design written for it (its rows are left out)
  endif()
  target_sources(spanshade_lean_loop PRIVATE lean_loop_${isa}.cpp)
  set_source_files_properties(lean_loop_${isa}.cpp PROPERTIES COMPILE_OPTIONS "${SPANSHADE_ISA_FLAGS_${isa}}")
  string(TOUPPER ${isa} _upper)
  target_compile_definitions(spanshade_lean_loop PRIVATE SPANSHADE_LEAN_${_upper}=1)
endforeach()

# The tools' support library: pinning, the TSC and order statistics (bench_support.hpp) and the CLI's
# materials (common.hpp), so the micro-benchmarks time the same materials as `spanshade bench`.
add_executable(spanshade_bench_micro bench_span.cpp bench_lean.cpp bench_outputs.cpp bench_single.cpp)
target_include_directories(spanshade_bench_micro PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(spanshade_bench_micro PRIVATE
  spanshade spanshade_lean_loop spanshade_tool_support spanshade_reference benchmark::benchmark spanshade_warnings)
spanshade_bench_build_info(spanshade_bench_micro)

# Instruction counts under callgrind (tools/report/loop_instructions.py runs it); needs valgrind's client
# request header.
find_file(SPANSHADE_CALLGRIND_H valgrind/callgrind.h)
if(SPANSHADE_CALLGRIND_H)
  add_executable(spanshade_loop_count loop_count.cpp)
  target_link_libraries(spanshade_loop_count PRIVATE spanshade spanshade_lean_loop spanshade_warnings)
endif()
