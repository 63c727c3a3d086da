# Micro-benchmarks of the span kernels (Google Benchmark). See bench_span.cpp for what is measured and
# tools/report/micro_table.py for the table made from its JSON output.
find_package(benchmark REQUIRED)
include(${PROJECT_SOURCE_DIR}/tools/bench/build_info.cmake)

add_executable(spanshade_bench_micro
  bench_span.cpp
  span_pool.cpp
  ${PROJECT_SOURCE_DIR}/tools/bench/bench_support.cpp
  ${PROJECT_SOURCE_DIR}/tools/cli/common.cpp)  # material_setup(): the same materials as the CLI
target_include_directories(spanshade_bench_micro PRIVATE
  ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/tools/bench ${PROJECT_SOURCE_DIR}/tools/cli)
target_link_libraries(spanshade_bench_micro PRIVATE
  spanshade spanshade_reference benchmark::benchmark spanshade_warnings)
spanshade_bench_build_info(spanshade_bench_micro)
